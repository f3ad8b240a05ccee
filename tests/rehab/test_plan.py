"""The plan for one patient: Kinect frame → arm frame, inverse kinematics, `anmrehab plan`."""

import json
import shutil

import numpy as np
import pandas as pd
import pytest

from anmrehab.arm import joints
from anmrehab.arm.kinematics import fingertip_batch
from anmrehab.cli import main
from anmrehab.rehab.arm_ik import (
    ROBOT_ARM_LENGTH,
    ROBOT_SHOULDER,
    BodyFrame,
    body_frame,
    joint_central,
    solve_ik,
)

LO, HI = joints.LIMITS_DEG[:5].T


def run(argv, capsys):
    try:
        main(argv)
        code = 0
    except SystemExit as exc:
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    root = tmp_path_factory.mktemp("trsp")
    from anmrehab.data.trsp.synth import write_synthetic

    write_synthetic(root, seed=0, profile="tiny")
    return root


# ---------------------------------------------------------------------- inverse kinematics
def test_ik_reaches_reachable_points():
    rng = np.random.default_rng(0)
    t = np.linspace(0, 1, 25)[:, None]
    qa, qb = rng.uniform(LO, HI), rng.uniform(LO, HI)
    Q = np.tile(joints.REST_DEG, (25, 1))
    Q[:, :5] = qa + (qb - qa) * t
    pts = fingertip_batch(Q)
    res = solve_ik(pts)
    assert res.n_unreachable == 0 and res.max_residual < 1e-6
    assert np.all(res.angles[:, :5] >= LO - 1e-9) and np.all(res.angles[:, :5] <= HI + 1e-9)
    assert np.array_equal(res.angles[:, 5:], np.tile(joints.REST_DEG[5:], (25, 1)))
    assert np.allclose(fingertip_batch(res.angles), pts, atol=1e-6)
    # warm starts keep the angles continuous along a smooth path
    assert np.abs(np.diff(res.angles, axis=0)).max() < 30


def test_ik_reports_unreachable_points_with_their_distance():
    far = ROBOT_SHOULDER + np.array([[1.5, 0.0, 0.0]])
    near = fingertip_batch(np.array([joints.REST_DEG]))
    res = solve_ik(np.vstack([near, far, near]))
    assert res.reachable.tolist() == [True, False, True]  # kept, flagged, never dropped
    assert res.residual.shape == (3,) and res.residual[1] > 1.5 - ROBOT_ARM_LENGTH - 0.2
    assert res.residual[1] == pytest.approx(np.linalg.norm(res.reached[1] - far[0]))


# ---------------------------------------------------------------------- frames
def _frame(side, scale=1.2):
    rng = np.random.default_rng(1)
    a, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    if np.linalg.det(a) < 0:
        a[:, 0] *= -1
    return BodyFrame(a, side, scale, ROBOT_ARM_LENGTH / scale)


@pytest.mark.parametrize("side", ["L", "R"])
def test_transform_round_trip(side):
    fr = _frame(side)
    rng = np.random.default_rng(2)
    hand, shoulder = rng.normal(size=(30, 3)), rng.normal(size=(30, 3))
    arm = fr.to_arm(hand, shoulder)
    assert np.allclose(fr.from_arm(arm, shoulder), hand, atol=1e-12)
    # a hand at the shoulder lands on our shoulder; distances scale by the length ratio
    assert np.allclose(fr.to_arm(shoulder, shoulder), ROBOT_SHOULDER)
    d = np.linalg.norm(arm - ROBOT_SHOULDER, axis=1)
    assert np.allclose(d, fr.scale * np.linalg.norm(hand - shoulder, axis=1))


def test_left_arm_is_mirrored_onto_our_right_arm():
    # camera axes: x = the person's right, y up, z depth (forward lowers z)
    R = np.array([[0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])  # rows: fwd, left, up
    cam = {"forward": [0, 0, -0.1], "out_left": [-0.1, 0, 0], "out_right": [0.1, 0, 0],
           "up": [0, 0.1, 0]}  # fmt: skip
    left, right = BodyFrame(R, "L", 1.0, 0.74), BodyFrame(R, "R", 1.0, 0.74)
    z = np.zeros(3)

    def move(fr, key):
        return fr.to_arm(np.array([cam[key]]), z)[0] - ROBOT_SHOULDER

    assert np.allclose(move(left, "forward"), [0.1, 0, 0])
    assert np.allclose(move(right, "forward"), [0.1, 0, 0])
    assert np.allclose(move(left, "up"), [0, 0, 0.1])
    # out to the side stays out to the side: for our right arm that is −y
    assert np.allclose(move(left, "out_left"), [0, -0.1, 0])
    assert np.allclose(move(right, "out_right"), [0, -0.1, 0])
    assert left.mirrored and not right.mirrored


def test_body_frame_from_trials(tiny):
    from anmrehab.data.trsp import load_dataset

    ds = load_dataset(tiny)
    trials = ds.find(subject="P04", movement="Fwr_Bck", side="L", compensation=None)
    fr = body_frame(trials, "L")
    R = fr.rotation
    assert np.allclose(R @ R.T, np.eye(3)) and np.linalg.det(R) == pytest.approx(1.0)
    assert R[0, 2] < -0.8 and R[1, 0] < -0.8 and R[2, 1] > 0.8  # fwd ≈ −z, left ≈ −x, up ≈ y
    assert 0.45 < fr.human_arm_length < 0.8
    sh = joint_central(trials, "ShoulderLeft")
    assert sh.shape == (30, 3) and np.all(np.isfinite(sh))


# ---------------------------------------------------------------------- the command
def test_plan_smoke_on_the_tiny_set(tiny, tmp_path, capsys):
    out = tmp_path / "plan"
    code, stdout, err = run(["plan", "--patient", "P04", "--movement", "Fwr_Bck", "--side", "L",
                             "--stages", "2", "--scale", "smoke", "--trsp", str(tiny),
                             "--seed", "0", "--out", str(out)], capsys)  # fmt: skip
    assert code == 0, err
    assert "SYNTHETIC DATA" in stdout and "plan.md" in stdout
    names = ["path1", "path2", "normal"]
    for j, name in enumerate(names, start=1):
        for suffix in ("target.csv", "learned.csv", "angles.csv", "angles.json"):
            assert (out / f"stage{j}_{name}_{suffix}").is_file()
        first = (out / f"stage{j}_{name}_angles.csv").read_text().splitlines()[0]
        assert first.startswith("# SYNTHETIC DATA")
        ang = pd.read_csv(out / f"stage{j}_{name}_angles.csv", comment="#")
        assert len(ang) == 30 and {"t", "elbow_deg", "residual_m", "reachable"} <= set(ang)
        assert np.all(np.diff(ang["t"]) > 0)
        learned = pd.read_csv(out / f"stage{j}_{name}_learned.csv", comment="#")
        assert list(learned.columns) == ["t", "x", "y", "z"] and len(learned) == 30
        js = json.loads((out / f"stage{j}_{name}_angles.json").read_text())
        assert js["synthetic"] is True and len(js["points"]) == 30
        assert {"t", "angles_deg", "reachable", "residual_m"} <= set(js["points"][0])
    plan = json.loads((out / "plan.json").read_text())
    assert plan["synthetic"] is True and plan["patient"] == "P04"
    assert plan["match"]["healthy"] and len(plan["stages"]) == 3
    assert plan["stages"][0]["carry_over_dtw"] is not None  # warm start from the match
    assert all(s["carry_over_dtw"] is not None for s in plan["stages"])
    assert plan["body_frame"]["mirrored_onto_right_arm"] is True
    md = (out / "plan.md").read_text()
    assert md.startswith("**SYNTHETIC DATA") and "out of reach" in md
    assert (out / "stages_3d.png").stat().st_size > 1000


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--patient", "P07"], "patients in the dataset: P01, P04"),
        (["--patient", "H01"], "healthy participant, not a patient"),
        (["--patient", "P01", "--movement", "Sd2Sd_Bck"], "P01 has no Sd2Sd_Bck trial"),
        (["--stages", "0"], "--stages 0"),
        (["--side", "up"], "unknown side"),
    ],
)
def test_plan_bad_input(tiny, tmp_path, capsys, args, message):
    base = {"--patient": "P04", "--movement": "Fwr_Bck", "--side": "L"}
    for k, v in zip(args[::2], args[1::2]):
        base[k] = v
    argv = ["plan", *[x for kv in base.items() for x in kv], "--scale", "smoke", "--trsp",
            str(tiny), "--out", str(tmp_path / "o")]  # fmt: skip
    code, _, err = run(argv, capsys)
    assert code == 2 and err.startswith("anmrehab: error:") and message in err
    assert err.count("\n") == 1


def test_plan_without_compensatory_trials(tiny, tmp_path, capsys):
    data = tmp_path / "trsp"
    shutil.copytree(tiny, data)
    for folder in (data / "data_new").glob("H*/Rch_Fwr_Bck_LnFwr_L"):
        shutil.rmtree(folder)
    code, _, err = run(["plan", "--patient", "P04", "--movement", "Fwr_Bck", "--side", "L",
                        "--scale", "smoke", "--trsp", str(data), "--out", str(tmp_path / "o")],
                       capsys)  # fmt: skip
    assert code == 2 and "Rch_Fwr_Bck_LnFwr_L" in err and "Fwr_Bck_LnFwr_R" in err
