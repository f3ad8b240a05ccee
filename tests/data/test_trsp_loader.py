"""Loading TRSP folder trees: accepted shapes, warnings, malformed files."""

import shutil
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from anmrehab.data.trsp import TRSPWarning, load_dataset, locate
from anmrehab.errors import DatasetError


def _write_trial(folder, frames=4, labels=None, extra_rows=0, text=None):
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(0)
    rows = rng.normal(size=(frames * 25 + extra_rows, 3))
    body = text if text is not None else "".join(f"{x:.4f},{y:.4f},{z:.4f}\n" for x, y, z in rows)
    (folder / "Joint_Positions.csv").write_text(body)
    labs = [1] * frames if labels is None else labels
    (folder / "Labels.csv").write_text("".join(f"{v}\n" for v in labs))


@pytest.fixture(scope="module")
def tiny(tiny_trsp):
    return tiny_trsp


def test_three_folder_shapes(tiny, tmp_path):
    a = load_dataset(tiny)  # the folder holding data_new
    b = load_dataset(tiny / "data_new")  # data_new itself
    plain = tmp_path / "subjects"  # a folder of subject folders with another name
    shutil.copytree(tiny / "data_new", plain)
    c = load_dataset(plain)
    assert len(a) == len(b) == len(c) > 0
    assert [t.name for t in a] == [t.name for t in c]
    assert a.synthetic and b.synthetic
    assert not c.synthetic  # no SYNTHETIC.json beside the copied folder
    assert locate(tiny)[0] == tiny / "data_new"


def test_not_a_dataset(tmp_path):
    with pytest.raises(DatasetError, match="no such folder"):
        load_dataset(tmp_path / "absent")
    (tmp_path / "file.txt").write_text("x")
    with pytest.raises(DatasetError, match="is a file"):
        load_dataset(tmp_path / "file.txt")
    (tmp_path / "other").mkdir()
    with pytest.raises(DatasetError, match=r"expected the folder that holds data_new.*found"):
        load_dataset(tmp_path)
    (tmp_path / "data_new").mkdir()
    with pytest.raises(DatasetError, match="holds no subject folders"):
        load_dataset(tmp_path)


def test_subject_spellings_and_unparsed_names(tmp_path):
    _write_trial(tmp_path / "data_new" / "h1" / "Rch_Fwr_Bck_LnFwr_L")
    _write_trial(tmp_path / "data_new" / "H01" / "Rch_Fwr_Bck_R")
    _write_trial(tmp_path / "data_new" / "P4" / "Rch_Sd2Sd_Bck_L_2")
    _write_trial(tmp_path / "data_new" / "P4" / "Rch_Something_L")
    _write_trial(tmp_path / "data_new" / "Misc" / "Rch_Fwr_Bck_L")
    with pytest.warns(TRSPWarning) as rec:
        ds = load_dataset(tmp_path)
    msgs = " | ".join(str(w.message) for w in rec)
    assert "'Rch_Something_L' is not a task name" in msgs
    assert "'Misc' is not a subject name" in msgs
    assert "both name subject H01" in msgs  # H01 and h1 → one subject, the second skipped
    assert ds.subjects() == ["H01", "P04"]
    assert len(ds.warnings) == 3
    t = ds.get("P4", "Sd2Sd_Bck", "L", repeat=2)
    assert t.repeat == 2 and t.group == "patient"


def test_get_lists_what_is_available(tiny):
    ds = load_dataset(tiny)
    t = ds.get("h1", "fwr_bck", "L", "LnFwr")
    assert t.subject == "H01" and t.compensation == "LnFwr" and t.side == "L"
    assert t.positions.shape[1:] == (25, 3) and t.labels.shape == (t.n_frames,)
    assert t.dt == pytest.approx(1 / 30)
    with pytest.raises(DatasetError, match=r"H02 has no task Rch_Fwr_Bck_R.*Rch_Fwr_Bck_L"):
        ds.get("H02", "Fwr_Bck", "R")
    with pytest.raises(DatasetError, match=r"no subject H09.*H01"):
        ds.get("H09", "Fwr_Bck", "L")
    assert not t.positions.flags.writeable


def test_trimming_warnings(tmp_path):
    folder = tmp_path / "data_new" / "H01" / "Rch_Fwr_Bck_L"
    _write_trial(folder, frames=6, labels=[1] * 8, extra_rows=7)
    with pytest.warns(TRSPWarning) as rec:
        ds = load_dataset(tmp_path)
    msgs = [str(w.message) for w in rec]
    assert any("not a multiple of 25" in m and "dropped the last 7" in m for m in msgs)
    assert any("8 labels for 6 frames" in m for m in msgs)
    t = ds.get("H01", "Fwr_Bck", "L")
    assert t.n_frames == 6 and t.labels.shape == (6,)


def test_fewer_labels_than_frames_trims_frames(tmp_path):
    _write_trial(tmp_path / "data_new" / "H01" / "Rch_Fwr_Bck_L", frames=5, labels=[1, 4, 4])
    with pytest.warns(TRSPWarning, match="3 labels for 5 frames"):
        ds = load_dataset(tmp_path)
    assert ds.get("H01", "Fwr_Bck", "L").n_frames == 3


def test_missing_file(tmp_path):
    folder = tmp_path / "data_new" / "H01" / "Rch_Fwr_Bck_L"
    _write_trial(folder)
    (folder / "Labels.csv").unlink()
    with pytest.raises(DatasetError, match=r"Rch_Fwr_Bck_L: no Labels.csv"):
        load_dataset(tmp_path)
    with pytest.warns(TRSPWarning, match="skipped trial"):  # lenient: skipped, then nothing left
        with pytest.raises(DatasetError, match="no readable trial folders"):
            load_dataset(tmp_path, strict=False)


def test_non_number_names_file_and_line(tmp_path):
    folder = tmp_path / "data_new" / "H01" / "Rch_Fwr_Bck_L"
    lines = ["0.1,0.2,0.3\n"] * 25
    lines[3] = "0.1,abc,0.3\n"
    _write_trial(folder, frames=1, text="".join(lines))
    with pytest.raises(
        DatasetError, match=r"Joint_Positions.csv, line 4: column 2 is not a number"
    ):
        load_dataset(tmp_path)


def test_wrong_column_count(tmp_path):
    folder = tmp_path / "data_new" / "H01" / "Rch_Fwr_Bck_L"
    lines = ["0.1,0.2,0.3\n"] * 25
    lines[10] = "0.1,0.2\n"
    _write_trial(folder, frames=1, text="".join(lines))
    with pytest.raises(DatasetError, match=r"line 11: has 2 column\(s\)"):
        load_dataset(tmp_path)


def test_bad_label(tmp_path):
    _write_trial(tmp_path / "data_new" / "H01" / "Rch_Fwr_Bck_L", frames=2, labels=[1, 7])
    with pytest.raises(DatasetError, match=r"Labels.csv, line 2: label 7 is not a valid code"):
        load_dataset(tmp_path)


def test_missing_summary(tiny):
    ds = load_dataset(tiny)
    gaps = ds.missing()
    assert gaps["H02"] == ["Rch_Fwr_Bck_R", "Rch_Sd2Sd_Bck_R"]
    assert gaps["P01"] == ["Rch_Sd2Sd_Bck_L"]
    assert gaps["H01"] == []
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        load_dataset(tiny)  # the synthetic tree loads without any warning


_CELL = st.one_of(
    st.floats(-3, 3, allow_nan=False).map(lambda v: f"{v:.3f}"),
    st.sampled_from(["", "nan", "abc", "1e999", " 0.5 "]),
)
_ROW = st.lists(_CELL, min_size=1, max_size=4).map(",".join)


@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    rows=st.lists(_ROW, min_size=0, max_size=60),
    labels=st.lists(st.sampled_from(["1", "2", "4", "x", ""]), max_size=4),
)
def test_any_malformed_trial_loads_with_warnings_or_is_refused_by_name(
    tmp_path_factory, rows, labels
):
    # Whatever the files hold, loading either gives a dataset (trimmed, with TRSPWarnings) or
    # raises DatasetError naming the file; never another exception.
    root = tmp_path_factory.mktemp("fuzz")
    folder = root / "data_new" / "H01" / "Rch_Fwr_Bck_L"
    folder.mkdir(parents=True)
    (folder / "Joint_Positions.csv").write_text("\n".join(rows) + "\n")
    (folder / "Labels.csv").write_text("\n".join(labels) + "\n")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TRSPWarning)
        try:
            ds = load_dataset(root)
        except DatasetError as exc:
            assert (
                "Joint_Positions.csv" in str(exc)
                or "Labels.csv" in str(exc)
                or ("Rch_Fwr_Bck_L" in str(exc))
                or "no readable" in str(exc)
            )
            return
    trial = ds.get("H01", "Fwr_Bck", "L")
    assert trial.positions.shape[1:] == (25, 3)
    assert trial.labels.shape == (trial.n_frames,)
    assert np.isfinite(trial.positions).all()
