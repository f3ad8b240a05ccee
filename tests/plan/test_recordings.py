"""Plans from a clinic's own recordings: trajectory CSVs and C3D files the test writes itself,
matched as TRSP patients are; bad files are one line, exit 2, nothing written."""

import json

import ezc3d
import numpy as np
import pytest

from anmrehab.data.trajectory import Trajectory, write_csv
from anmrehab.errors import DatasetError
from anmrehab.plan.request.settings import RecordingsSource
from anmrehab.plan.source.recordings import prepare_recordings, read_recording
from tests.plan.conftest import run_cli

N = 60


def _reach(forward: float, lean: float = 0.0) -> np.ndarray:
    """A forward–back reach of ``forward`` m from the shoulder, with a trunk lean (m)."""
    s = np.sin(np.linspace(0, np.pi, N))[:, None]
    start = np.array([0.25, -0.05, -0.35])
    return start + s * np.array([forward, 0.0, 0.05 + lean])


def _csv(path, pts):
    write_csv(Trajectory(pts, dt=0.05, name=path.stem), path)
    return str(path)


def _c3d(path, pts, marker="RFIN", units="mm"):
    c = ezc3d.c3d()
    c["parameters"]["POINT"]["RATE"]["value"] = [20.0]
    c["parameters"]["POINT"]["LABELS"]["value"] = (marker, "LSHO")
    c["parameters"]["POINT"]["UNITS"]["value"] = [units]
    data = np.ones((4, 2, pts.shape[0]))
    data[:3, 0, :] = pts.T * (1000.0 if units == "mm" else 1.0)
    c["data"]["points"] = data
    c.write(str(path))
    return str(path)


@pytest.fixture
def recordings(tmp_path):
    """A patient with a lean and two healthy participants (compensatory with a lean, normal)."""
    patient = _csv(tmp_path / "patient.csv", _reach(0.16, lean=0.06))
    healthy = [
        f"H1={_csv(tmp_path / 'h1_comp.csv', _reach(0.18, 0.07))},"
        f"{_csv(tmp_path / 'h1_normal.csv', _reach(0.22))}",
        f"H2={_csv(tmp_path / 'h2_comp.csv', _reach(0.30, 0.0))},"
        f"{_csv(tmp_path / 'h2_normal.csv', _reach(0.30))}",
    ]
    return patient, healthy


def test_csv_recordings_are_matched_like_trsp(recordings):
    patient, healthy = recordings
    src = prepare_recordings(RecordingsSource(patient=patient, healthy=tuple(healthy), side="R"))
    assert src.healthy == "H1" and [h for h, _ in src.ranking] == ["H1", "H2"]
    assert src.patient_movement.n == 30 and src.healthy_normal.n == 30
    assert src.kind == "recordings" and not src.frame.mirrored


def test_a_c3d_recording_in_millimetres_reads_as_metres(tmp_path):
    pts = _reach(0.2)
    traj = read_recording(_c3d(tmp_path / "p.c3d", pts), marker="RFIN")
    assert traj.n == 30
    assert np.allclose(traj.points[0], pts[0], atol=1e-6)
    assert np.ptp(traj.points[:, 0]) == pytest.approx(0.2, abs=0.01)


def test_a_plan_from_c3d_recordings(tmp_path, capsys):
    p = _c3d(tmp_path / "patient.c3d", _reach(0.16, lean=0.06))
    comp = _c3d(tmp_path / "h1c.c3d", _reach(0.18, 0.07))
    h = f"H1={comp},{_c3d(tmp_path / 'h1n.c3d', _reach(0.22))}"
    out = tmp_path / "plan"
    code, stdout, err = run_cli(
        ["plan", "--patient-file", p, "--healthy", h, "--marker", "RFIN", "--side", "L",
         "--scale", "smoke", "--learner", "random", "--evals", "16", "--no-plot",
         "--out", str(out)], capsys)  # fmt: skip
    assert code in (0, 3), err
    summary = json.loads((out / "plan.json").read_text())
    assert summary["match"]["healthy"] == "H1" and summary["synthetic"] is False
    assert summary["request"]["source"]["kind"] == "recordings"
    assert summary["request"]["source"]["marker"] == "RFIN"
    assert (out / "stage1_path1_learned.csv").is_file() and (out / "joint_limits.yaml").is_file()
    assert "will make the recorded movement with the left arm" in stdout


@pytest.mark.parametrize(
    ("make", "message"),
    [
        ("no_marker", "no marker 'RFIN'; markers in the file: WRIST, LSHO"),
        ("short_csv", "has 1 point(s); at least 2 are needed"),
        ("not_c3d", "cannot read it as C3D"),
        ("no_healthy", "--patient-file needs the healthy recordings"),
        ("bad_pair", "give NAME=COMPENSATORY,NORMAL"),
    ],
)
def test_bad_recordings_are_one_line_and_nothing_is_written(tmp_path, capsys, make, message):
    good = _csv(tmp_path / "good.csv", _reach(0.2))
    patient, healthy = good, [f"H1={good},{good}"]
    if make == "no_marker":
        patient = _c3d(tmp_path / "p.c3d", _reach(0.2), marker="WRIST")
    elif make == "short_csv":
        patient = str(tmp_path / "short.csv")
        (tmp_path / "short.csv").write_text("t,x,y,z\n0,0.1,0.2,0.3\n")
    elif make == "not_c3d":
        patient = str(tmp_path / "x.c3d")
        (tmp_path / "x.c3d").write_text("not a c3d file")
    elif make == "no_healthy":
        healthy = []
    elif make == "bad_pair":
        healthy = [good]
    argv = ["plan", "--patient-file", patient, "--side", "R", "--marker", "RFIN",
            "--scale", "smoke", "--out", str(tmp_path / "o")]  # fmt: skip
    for h in healthy:
        argv += ["--healthy", h]
    code, _, err = run_cli(argv, capsys)
    assert code == 2 and err.startswith("anmrehab: error:") and message in err, err
    assert err.count("\n") == 1 and not (tmp_path / "o").exists()


def test_an_empty_healthy_set_is_refused_by_the_library():
    with pytest.raises(Exception, match="at least 1"):
        RecordingsSource(patient="p.csv", healthy=(), side="L")
    with pytest.raises(DatasetError, match="C3D recording needs --marker"):
        read_recording("x.c3d")
