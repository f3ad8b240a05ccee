"""The TRSP folder-name grammar (docs/model.md §13)."""

import pytest

from anmrehab.data.trsp.names import (
    TaskName,
    normalise_compensation,
    normalise_movement,
    normalise_side,
    normalise_subject,
    parse_subject,
    parse_task,
)
from anmrehab.errors import OptionError


@pytest.mark.parametrize("name", ["H01", "H1", "h1", "h01", " H001 "])
def test_subject_spellings_are_one_subject(name):
    s = parse_subject(name)
    assert s is not None and s.code == "H01" and s.group == "healthy"


def test_patient_subject():
    s = parse_subject("p9")
    assert s.code == "P09" and s.group == "patient"
    assert parse_subject("P10").code == "P10"


@pytest.mark.parametrize("name", ["H", "H0", "X01", "H1a", "Healthy1", "", "P-1"])
def test_bad_subjects_do_not_parse(name):
    assert parse_subject(name) is None


@pytest.mark.parametrize(
    ("name", "expected"),
    [
        ("Rch_Fwr_Bck_L", TaskName("Fwr_Bck", "L")),
        ("Rch_Fwr_Bck_R", TaskName("Fwr_Bck", "R")),
        ("Rch_Sd2Sd_Bck_L", TaskName("Sd2Sd_Bck", "L")),
        ("Rch_Fwr_Bck_L_1", TaskName("Fwr_Bck", "L", None, 1)),
        ("Rch_Sd2Sd_Bck_R_2", TaskName("Sd2Sd_Bck", "R", None, 2)),
        ("Rch_Fwr_Bck_LnFwr_L", TaskName("Fwr_Bck", "L", "LnFwr")),
        ("Rch_Fwr_Bck_LnFwr_R", TaskName("Fwr_Bck", "R", "LnFwr")),
        ("Rch_Sd2Sd_Bck_TrRot_R", TaskName("Sd2Sd_Bck", "R", "TrRot")),
        ("Rch_Sd2Sd_Bck_ShElev_L", TaskName("Sd2Sd_Bck", "L", "ShElev")),
        ("rch_fwr_bck_lnfwr_l", TaskName("Fwr_Bck", "L", "LnFwr")),
    ],
)
def test_task_names(name, expected):
    assert parse_task(name) == expected


def test_lnfwr_is_not_the_left_side():
    # a substring test for "L" would call Rch_Fwr_Bck_LnFwr_R a left-arm task
    t = parse_task("Rch_Fwr_Bck_LnFwr_R")
    assert t.side == "R" and t.compensation == "LnFwr"


@pytest.mark.parametrize(
    "name",
    [
        "Rch_Fwr_Bck",
        "Rch_Fwr_L",
        "Fwr_Bck_L",
        "Rch_Fwr_Bck_X",
        "Rch_Fwr_Bck_LnFwr",
        "Rch_Fwr_Bck_L_R",
        "Rch_Fwr_Bck_L_0",
        "Rch_Fwr_Bck_Lean_L",
        "Rch_Fwr_Bck_LnFwrL",
        "notes",
    ],
)
def test_bad_tasks_do_not_parse(name):
    assert parse_task(name) is None


def test_folder_round_trip():
    for t in [TaskName("Fwr_Bck", "L"), TaskName("Sd2Sd_Bck", "R", "TrRot"),
              TaskName("Fwr_Bck", "R", None, 2)]:  # fmt: skip
        assert parse_task(t.folder) == t
    assert TaskName("Fwr_Bck", "L", "LnFwr").folder == "Rch_Fwr_Bck_LnFwr_L"


def test_normalisers():
    assert normalise_subject("h4") == "H04"
    assert normalise_movement("fwr_bck") == "Fwr_Bck"
    assert normalise_movement("Rch_Sd2Sd_Bck") == "Sd2Sd_Bck"
    assert normalise_side("left") == "L"
    assert normalise_compensation("none") is None
    assert normalise_compensation("lnfwr") == "LnFwr"
    with pytest.raises(OptionError, match="did you mean 'Fwr_Bck'"):
        normalise_movement("Fwr_Bk")
    with pytest.raises(OptionError):
        normalise_side("X")
    with pytest.raises(OptionError):
        normalise_subject("Z1")
