"""The synthetic TRSP stand-in: layout, determinism, gaps, realistic magnitudes."""

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from anmrehab.data.trsp import JOINTS, TaskName, load_dataset
from anmrehab.data.trsp.constants import JOINT_INDEX
from anmrehab.data.trsp.synth import (
    SynthParams,
    plan,
    synth_params_markdown,
    synth_trial,
    write_synthetic,
)
from anmrehab.errors import DatasetError, OptionError

START = "<!-- synth-params:start -->\n"
END = "<!-- synth-params:end -->"


def _files(root):
    return {p.relative_to(root): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


def test_layout_and_marker(tmp_path):
    target = write_synthetic(tmp_path, seed=3, profile="tiny")  # its speed: BENCHMARKS.md
    assert target == tmp_path / "data_new"
    marker = json.loads((tmp_path / "SYNTHETIC.json").read_text())
    assert marker["synthetic"] is True and marker["seed"] == 3 and marker["profile"] == "tiny"
    assert "not a recording of any person" in marker["statement"]
    assert "generator_version" in marker
    assert (tmp_path / "demographics.csv").is_file()
    assert not (target / "demographics.csv").exists()
    trial = target / "H01" / "Rch_Fwr_Bck_LnFwr_L"
    assert {p.name for p in trial.iterdir()} == {"Joint_Positions.csv", "Labels.csv"}
    first = (trial / "Joint_Positions.csv").read_text().splitlines()[0]
    assert len(first.split(",")) == 3
    assert not list(tmp_path.glob(".data_new*"))  # no staging folder left behind


def test_same_seed_same_bytes_other_seed_differs(tmp_path):
    write_synthetic(tmp_path / "a", seed=7, profile="tiny")
    write_synthetic(tmp_path / "b", seed=7, profile="tiny")
    write_synthetic(tmp_path / "c", seed=8, profile="tiny")
    a, b, c = (_files(tmp_path / x) for x in "abc")
    assert a == b
    assert a.keys() == c.keys()
    key = next(k for k in a if k.name == "Joint_Positions.csv")
    assert a[key] != c[key]


def test_trial_depends_only_on_its_identity():
    t = TaskName("Fwr_Bck", "L")
    one = synth_trial(5, "H03", t)
    two = synth_trial(5, "H03", t)
    assert np.array_equal(one.positions, two.positions)
    assert one.boundaries == two.boundaries


def test_gaps_like_the_real_data():
    full = plan("full")
    names = {(s, t.folder) for s, t in full}
    assert ("H02", "Rch_Fwr_Bck_R") not in names and ("H02", "Rch_Sd2Sd_Bck_R") not in names
    assert ("H02", "Rch_Fwr_Bck_L") in names
    assert {s for s, _ in full} == {f"H{i:02d}" for i in range(1, 11)} | {
        f"P{i:02d}" for i in range(1, 10)
    }
    for h in (f"H{i:02d}" for i in range(1, 11)):  # LnFwr both movements, both arms
        for folder in ("Rch_Fwr_Bck_LnFwr_L", "Rch_Fwr_Bck_LnFwr_R", "Rch_Sd2Sd_Bck_LnFwr_L",
                       "Rch_Sd2Sd_Bck_LnFwr_R"):  # fmt: skip
            assert (h, folder) in names
    assert any(t.compensation == "TrRot" for _, t in full)
    assert any(t.compensation == "ShElev" for _, t in full)
    patient_normal = {(s, t.movement, t.side) for s, t in full if s[0] == "P"}
    assert len(patient_normal) < 9 * 4  # some patient trials are missing
    assert any(t.repeat == 2 for _, t in full)
    assert ("P04", "Rch_Fwr_Bck_L") in names  # the paper's example patient is complete


def test_tiny_gaps_on_disk(tmp_path):
    write_synthetic(tmp_path, seed=0, profile="tiny")
    ds = load_dataset(tmp_path)
    assert ds.synthetic
    assert ds.subjects("healthy") == ["H01", "H02", "H03", "H04"]
    assert ds.subjects("patient") == ["P01", "P04"]
    assert not ds.find(subject="H02", side="R", compensation=None)
    assert ds.find(subject="H02", side="R", compensation="LnFwr")


def test_realistic_magnitudes():
    t = synth_trial(0, "H01", TaskName("Fwr_Bck", "L", "LnFwr"))
    P = t.positions
    assert P.shape[1:] == (len(JOINTS), 3)
    assert 300 <= P.shape[0] <= 600  # ~400 frames of 5 repetitions at 30 Hz
    assert 2.0 < np.median(P[:, JOINT_INDEX["SpineBase"], 2]) < 3.0  # camera 2–3 m away
    assert len(t.boundaries) == 5
    reps = [(b - a) / 30 for a, b in t.boundaries]
    assert all(1.5 < r < 4.5 for r in reps)
    # the upper trunk leans forward (toward the camera: z decreases) 8–20 cm
    ss = P[:, JOINT_INDEX["SpineShoulder"], 2]
    lean = np.percentile(ss, 95) - np.percentile(ss, 5)
    assert 0.06 < lean < 0.25
    assert set(np.unique(t.labels)) == {1, 4}  # labels say lean forward, and only that
    normal = synth_trial(0, "H01", TaskName("Fwr_Bck", "L"))
    assert set(np.unique(normal.labels)) == {1}
    hand = normal.positions[:, JOINT_INDEX["HandLeft"], 2]
    reach = np.percentile(hand, 98) - np.percentile(hand, 2)
    assert 0.15 < reach < 0.45
    patient = synth_trial(0, "P04", TaskName("Fwr_Bck", "L"))  # P04's affected side is L
    prep = [(b - a) / 30 for a, b in patient.boundaries]
    assert np.mean(prep) > np.mean(reps) and all(2.5 < r < 9 for r in prep)


def test_bad_arguments(tmp_path):
    with pytest.raises(OptionError, match="profile"):
        write_synthetic(tmp_path, seed=0, profile="huge")
    with pytest.raises(OptionError, match="seed"):
        write_synthetic(tmp_path, seed=-1)
    write_synthetic(tmp_path, seed=0, profile="tiny")
    with pytest.raises(DatasetError, match="--force"):
        write_synthetic(tmp_path, seed=0, profile="tiny")
    write_synthetic(tmp_path, seed=1, profile="tiny", force=True)
    assert json.loads((tmp_path / "SYNTHETIC.json").read_text())["seed"] == 1
    real = tmp_path / "real"
    (real / "data_new" / "H01").mkdir(parents=True)
    with pytest.raises(DatasetError, match="not marked synthetic"):
        write_synthetic(real, seed=0, profile="tiny", force=True)
    assert (real / "data_new" / "H01").is_dir()


def test_docs_hold_the_generated_parameter_table():
    doc = (Path(__file__).parents[2] / "docs" / "trsp.md").read_text(encoding="utf-8")
    start = doc.index(START) + len(START)
    end = doc.index(END)
    assert doc[start:end] == synth_params_markdown(), (
        "docs/trsp.md's SynthParams table is stale: run `python scripts/write_parameters_doc.py`"
    )
    for f in dataclasses.fields(SynthParams):
        assert f"| `{f.name}` |" in doc[start:end]


def test_the_generator_reads_its_constants_from_synth_params():
    """Another body size range changes every trial: the generator reads the field (a number
    kept in the code instead would leave the trial unchanged)."""
    task = TaskName("Fwr_Bck", "L")
    a = synth_trial(0, "H01", task, profile="tiny")
    b = synth_trial(0, "H01", task, profile="tiny", params=SynthParams(upper_arm=0.33))
    c = synth_trial(0, "H01", task, profile="tiny", params=SynthParams(hand_tip=0.09))
    assert not np.array_equal(a.positions, b.positions)
    moved = np.flatnonzero(np.abs(a.positions - c.positions).max(axis=(0, 2)))
    assert moved.tolist() == sorted(JOINT_INDEX[j] for j in ("HandTipLeft", "HandTipRight"))
