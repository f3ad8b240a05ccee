"""The plan for one patient: Kinect frame → arm frame, inverse kinematics, `anmrehab plan`."""

import dataclasses
import json
import re
import shutil
from pathlib import Path

import mujoco
import numpy as np
import pandas as pd
import pytest
import yaml
from PIL import Image

from anmrehab.arm import joints
from anmrehab.arm.kinematics import fingertip_batch
from anmrehab.data.trsp import load_dataset
from anmrehab.plan.make import make_plan
from anmrehab.plan.request.limits import default_limits
from anmrehab.plan.robot.ik import solve_ik
from anmrehab.plan.source.frame import (
    ROBOT_ARM_LENGTH,
    ROBOT_SHOULDER,
    BodyFrame,
    body_frame,
    joint_central,
)
from anmrehab.plan.write import index_link, write_plan
from tests.helpers import run_cli
from tests.plan.conftest import plan_with

LO, HI = joints.LIMITS_DEG[:5].T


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


def test_body_frame_from_trials(tiny_trsp):

    ds = load_dataset(tiny_trsp)
    trials = ds.find(subject="P04", movement="Fwr_Bck", side="L", compensation=None)
    fr = body_frame(trials, "L")
    R = fr.rotation
    assert np.allclose(R @ R.T, np.eye(3)) and np.linalg.det(R) == pytest.approx(1.0)
    assert R[0, 2] < -0.8 and R[1, 0] < -0.8 and R[2, 1] > 0.8  # fwd ≈ −z, left ≈ −x, up ≈ y
    assert 0.45 < fr.human_arm_length < 0.8
    sh = joint_central(trials, "ShoulderLeft")
    assert sh.shape == (30, 3) and np.all(np.isfinite(sh))


# ---------------------------------------------------------------------- the command
STAGES = ["path1", "path2", "normal"]


def test_plan_writes_every_file_of_every_stage(smoke_plan):
    out, _ = smoke_plan
    for j, name in enumerate(STAGES, start=1):
        stem = out / f"stage{j}_{name}"
        for suffix in (
            "_target.csv",
            "_learned.csv",
            "_angles.csv",
            "_angles.json",
            "_trajectory.json",
            "_trajectory.yaml",
            ".gif",
            "_joints.png",
        ):
            assert Path(f"{stem}{suffix}").is_file(), suffix
        first = (out / f"stage{j}_{name}_angles.csv").read_text().splitlines()[0]
        assert first.startswith("# SYNTHETIC DATA")
        ang = pd.read_csv(out / f"stage{j}_{name}_angles.csv", comment="#")
        assert len(ang) == 30 and {"t", "t_learned", "elbow_deg", "ik_residual_m"} <= set(ang)
        assert np.all(np.diff(ang["t"]) > 0)
        # retimed: never faster than learned
        assert np.all(np.diff(ang["t"]) >= np.diff(ang["t_learned"]) - 1e-9)
        learned = pd.read_csv(out / f"stage{j}_{name}_learned.csv", comment="#")
        assert list(learned.columns) == ["t", "x", "y", "z"] and len(learned) == 30
        js = json.loads((out / f"stage{j}_{name}_angles.json").read_text())
        assert js["synthetic"] is True and len(js["points"]) == 30
        assert {"t", "t_learned", "angles_deg", "reachable", "ik_residual_m"} <= set(
            js["points"][0]
        )
        ros = json.loads((out / f"stage{j}_{name}_trajectory.json").read_text())
        assert ros["joint_names"][3] == "up_lift" and len(ros["points"]) > 30
        ros_yaml = yaml.safe_load((out / f"stage{j}_{name}_trajectory.yaml").read_text())
        assert ros_yaml == ros
        with Image.open(out / f"stage{j}_{name}.gif") as gif:
            assert gif.size == (360, 270)
            # 10 frames a second, in real time: as many frames as the stage lasts
            assert gif.info["duration"] == 100
            duration = ros["points"][-1]["time_from_start"]["sec"]
            assert gif.n_frames >= 10 * duration
    # the robot's model loads where robotics labs load it
    jl = yaml.safe_load((out / "joint_limits.yaml").read_text())["joint_limits"]
    assert list(jl) == [n.replace("-", "_") for n in joints.JOINT_NAMES]
    keys = {"has_position_limits", "min_position", "max_position", "has_velocity_limits",
            "max_velocity", "has_acceleration_limits", "max_acceleration", "has_jerk_limits",
            "max_jerk"}  # fmt: skip
    assert all(keys <= set(v) for v in jl.values())
    assert jl["elbow"]["max_jerk"] == pytest.approx(np.radians(400.0))
    scene = mujoco.MjModel.from_xml_path(str(out / "arm_scene.xml"))
    ros = json.loads((out / "stage2_path2_trajectory.json").read_text())
    assert [scene.joint(i).name for i in range(scene.njnt)] == ros["joint_names"]
    lo, hi = scene.jnt_range.T
    for pt in ros["points"]:  # every exported sample lies inside the scene's joint ranges
        q = np.array(pt["positions"])
        assert np.all(q >= lo - 1e-9) and np.all(q <= hi + 1e-9)
    assert mujoco.MjModel.from_xml_path(str(out / "arm.urdf")).nq == joints.N_JOINTS
    for name in (
        "arm.urdf",
        "joint_limits.yaml",
        "arm_scene.xml",
        "plan.html",
        "plotly.min.js",
        "stages_3d.png",
        "stages_filmstrip.png",
        "match_heatmap.png",
        "dendrogram.png",
        "stages.csv",
    ):
        assert (out / name).stat().st_size > 500, name
    plan = json.loads((out / "plan.json").read_text())
    assert plan["synthetic"] is True and plan["patient"] == "P04" and plan["learner"] == "anm"
    assert plan["match"]["healthy"] and len(plan["stages"]) == 3
    assert all(s["carry_over_dtw"] is not None for s in plan["stages"])  # warm start
    assert plan["body_frame"]["mirrored_onto_right_arm"] is True
    assert plan["refused_stages"] == [] and plan["accepted_stages"] == [1, 2, 3]
    assert set(plan["limits"]["joints"]) == set(joints.JOINT_NAMES)
    # where it came from, in every view (as every report page)
    prov = plan["provenance"]
    assert prov["version"] == plan["anmrehab_version"] and prov["seeds"] == [smoke_plan[1].seed]
    assert prov["command"].startswith("anmrehab plan") and prov["machine"]["cores"] >= 1
    assert 'id="provenance"' in (out / "plan.html").read_text()
    assert f"seeds: {smoke_plan[1].seed}" in (out / "plan.md").read_text()
    assert {"learn_s", "robot_s", "replay_s", "export_s", "figures_s", "render_s", "html_s"} <= set(
        plan["timings_s"]
    )
    lim = plan["limits"]["joints"]
    for s in plan["stages"]:
        c = s["check"]
        assert c["accepted"] and c["retimed_duration_s"] >= c["original_duration_s"]
        for n, v in c["peak_speed_deg_s"].items():
            assert v <= lim[n]["max_speed"] + 1e-9
        for n, v in c["peak_acceleration_deg_s2"].items():
            assert v <= lim[n]["max_acceleration"] * (1 + 1e-6)
        assert c["replay"]["tracking_error_max_cm"] >= c["replay"]["tracking_error_mean_cm"] > 0
        # issue: the plan says how good its paths are, in units a therapist reads
        assert s["path_error_max_cm"] >= s["path_error_mean_cm"] > 0
        assert 0 < s["peak_speed_deg_s"] <= 30 + 1e-9 and s["peak_acceleration_deg_s2"] > 0
    md = (out / "plan.md").read_text()
    assert md.startswith("**SYNTHETIC DATA") and "IK residual worst (mm)" in md
    assert "path error mean (cm)" in md and "worst miss" not in md
    assert "replay error mean, gravity (cm)" in md and "Learner: **anm**" in md
    assert "## In plain words" in md and "within the 2 cm tolerance" in md
    # every exported stage: jerk-limited, at rest with zero acceleration at both ends,
    # checked for accuracy
    for s in plan["stages"]:
        c = s["check"]
        assert max(c["peak_jerk_deg_s3"].values()) <= 400 * (1 + 1e-6)
        assert set(c["time_at_95pct_of_limit"]) == {"speed", "acceleration", "jerk"}
        assert s["status"] in ("passed", "review") and s["tolerance_cm"] == 2.0
        assert s["within_tolerance"] == (s["path_error_mean_cm"] <= 2.0)
        assert c["replay_gravity"]["servo"]["gravity_compensation"] is True
    for j, name in enumerate(STAGES, start=1):
        ros = json.loads((out / f"stage{j}_{name}_trajectory.json").read_text())
        for k in (0, -1):
            assert not any(ros["points"][k]["velocities"])
            assert not any(ros["points"][k]["accelerations"])
    page = (out / "plan.html").read_text()
    assert "SYNTHETIC DATA" in page and 'src="plotly.min.js"' in page
    assert not re.search(r"""(src|href)=["']?(https?:)?//""", page)  # nothing from the network


def test_a_refused_stage_is_not_exported_the_rest_is(learned, tmp_path):
    # a workspace that only the farthest-reaching stage leaves (same seed, same learning)
    plan = plan_with(learned)
    reach = [float(ps.robot.fingertip[:, 0].max()) for ps in plan.stages]
    order = np.argsort(reach)
    far, second = int(order[-1]), int(order[-2])
    assert reach[far] - reach[second] > 0.002, reach
    x_hi = round((reach[far] + reach[second]) / 2, 4)
    lim = learned[1].limits.with_values({"workspace": {"x": [-0.1, x_hi]}})
    plan = plan_with(learned, limits=lim, replay=False)
    out = tmp_path / "plan"
    write_plan(plan, out, figure=False)
    j, name = far + 1, STAGES[far]
    assert plan.refused == [plan.stages[far]]
    assert "workspace:" in plan.stages[far].robot.refusal
    assert "beyond the workspace's upper x" in plan.stages[far].robot.refusal
    for k, other in enumerate(STAGES, start=1):
        robot_files = [
            out / f"stage{k}_{other}_{s}"
            for s in ("angles.csv", "angles.json", "trajectory.json", "trajectory.yaml")
        ]
        assert all(f.is_file() != (k == j) for f in robot_files), other
        assert (out / f"stage{k}_{other}_learned.csv").is_file()
    summary = json.loads((out / "plan.json").read_text())
    assert summary["refused_stages"] == [j]
    row = summary["stages"][far]
    assert row["accepted"] is False and row["check"]["violations"][0]["kind"] == "workspace"
    assert row["check"]["violations"][0]["limit"] == x_hi
    assert summary["limits"]["workspace"]["x"] == [-0.1, x_hi]
    assert summary["limits"]["sources"]["workspace"] == "command line"
    md = (out / "plan.md").read_text()
    assert f"**Stage {j} ({name}) refused:**" in md and "**1 of 3 stages refused**" in md


def test_the_command_exits_3_when_a_stage_is_refused(tiny_trsp, tmp_path, capsys):
    out = tmp_path / "plan"
    code, stdout, err = run_cli(
        ["plan", "--patient", "P04", "--movement", "Fwr_Bck", "--side", "L", "--scale", "smoke",
         "--trsp", str(tiny_trsp), "--learner", "random", "--evals", "8", "--workspace",
         "x=-0.1:0.0", "--no-plot", "--out", str(out)], capsys)  # fmt: skip
    assert code == 3, err  # documented: 3 = some stage refused, the rest written
    assert "anmrehab: refused: stage 1 (path1): " in err and "workspace:" in err
    assert "SYNTHETIC DATA" in stdout and "plan.md" in stdout
    assert (out / "plan.json").is_file() and (out / "stage1_path1_learned.csv").is_file()


def test_the_range_of_motion_margin_refuses_a_stage_that_needs_a_joint_at_its_limit(learned):
    lim = default_limits()  # a 5° margin
    plan = plan_with(learned, limits=lim, replay=False)
    first, *rest = plan.stages
    assert not first.accepted and all(ps.accepted for ps in rest)
    assert "less its 5° margin" in first.robot.refusal
    for ps in rest:  # every sample keeps the margin
        q = ps.robot.retimed.positions[:, :5]
        assert np.all(q >= lim.rom_deg[:5, 0] + 5 - 1e-9) and np.all(
            q <= lim.rom_deg[:5, 1] - 5 + 1e-9
        )
    assert plan.facts[0]["status"] == "refused"


def test_a_stage_outside_the_range_of_motion_is_refused(learned):
    lim = default_limits().with_values({"joints": {"elbow": {"range": [0, 40]}}})
    plan = plan_with(learned, limits=lim, replay=False)
    assert all(not ps.accepted for ps in plan.stages)
    v = plan.stages[0].robot.violations[0]
    assert v.kind == "range_of_motion" and v.what == "elbow" and v.excess > 0
    assert "the patient's range 0° to 40° less its 5° margin" in plan.stages[0].robot.refusal


@pytest.mark.parametrize("learner", ["ga", "cmaes", "random"])
def test_any_learner_of_the_registry_can_plan(learned, learner):
    source, request, *_ = learned
    req = dataclasses.replace(request, learner=learner, stage_evals=40, warm_cycles=5, replay=False)
    plan = make_plan(source, req)
    assert plan.learner == learner and plan.stage_evals == 40
    assert plan.warm["evaluations"] == 40 and plan.warm["unit"] == "evaluations"
    for ps in plan.stages:
        assert ps.result.cycles == 40 and ps.result.carry_over is not None
        assert ps.result.learned.shape == (30, 3)
    rows = plan.facts
    assert all(r["learner"] == learner and r["evaluations"] == 40 for r in rows)
    assert all(r["cycles"] is None for r in rows)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--patient", "P07"], "patients in the dataset: P01, P04"),
        (["--patient", "H01"], "healthy participant, not a patient"),
        (["--patient", "P01", "--movement", "Sd2Sd_Bck"], "P01 has no Sd2Sd_Bck trial"),
        (["--stages", "0"], "0 is not in the range 1<=x<=100"),
        (["--side", "up"], "unknown side"),
        (["--learner", "ik"], "'ik' is a bound (an oracle that reads the target), not a learner"),
        (["--learner", "cma"], "unknown learner 'cma'; did you mean 'cmaes'?"),
        (["--rom", "elbow=0:170"], "outside the arm's joint limits 0° to 145°"),
        (["--rom", "knee=0:90"], "unknown joint 'knee'"),
        (["--rom", "elbow"], "write NAME=LO:HI"),
        (["--max-speed", "-3"], "command line: max_speed must be in [0.1, 1000] deg/s, got '-3'"),
        (["--max-jerk", "0"], "command line: max_jerk must be in [1, 10^6] deg/s^3, got '0'"),
        (["--max-speed", "30 deg"], "is an angle, not a joint speed"),
        (["--rom-margin", "45"], "rom_margin 45° is wider than the range of motion"),
        (["--stages", "1.5"], "--stages"),
        (["--patient-file", "x.csv"], "leave out --patient"),
        (["--workspace", "w=0:1"], "the axis must be x, y or z"),
        (["--limits", "nowhere.toml"], "cannot read it"),
    ],
)
def test_plan_bad_input(tiny_trsp, tmp_path, capsys, args, message):
    base = {"--patient": "P04", "--movement": "Fwr_Bck", "--side": "L"}
    for k, v in zip(args[::2], args[1::2]):
        base[k] = v
    argv = ["plan", *[x for kv in base.items() for x in kv], "--scale", "smoke", "--trsp",
            str(tiny_trsp), "--out", str(tmp_path / "o")]  # fmt: skip
    code, _, err = run_cli(argv, capsys)
    assert code == 2 and err.startswith("anmrehab: error:") and message in err, err
    assert err.count("\n") == 1
    assert not (tmp_path / "o").exists()


def test_plan_limits_file_errors_are_one_line(tiny_trsp, tmp_path, capsys):
    bad = tmp_path / "limits.toml"
    bad.write_text('max_speed = "30 deg"\n')
    code, _, err = run_cli(["plan", "--patient", "P04", "--movement", "Fwr_Bck", "--side", "L",
                            "--scale", "smoke", "--trsp", str(tiny_trsp), "--limits", str(bad),
                            "--out", str(tmp_path / "o")], capsys)  # fmt: skip
    assert code == 2 and err.count("\n") == 1
    assert "limits.toml: max_speed: '30 deg' is an angle, not a joint speed" in err
    assert not (tmp_path / "o").exists()


def test_plan_without_compensatory_trials(tiny_trsp, tmp_path, capsys):
    data = tmp_path / "trsp"
    shutil.copytree(tiny_trsp, data)
    for folder in (data / "data_new").glob("H*/Rch_Fwr_Bck_LnFwr_L"):
        shutil.rmtree(folder)
    code, _, err = run_cli(["plan", "--patient", "P04", "--movement", "Fwr_Bck", "--side", "L",
                            "--scale", "smoke", "--trsp", str(data), "--out",
                            str(tmp_path / "o")], capsys)  # fmt: skip
    assert code == 2 and "Rch_Fwr_Bck_LnFwr_L" in err and "Fwr_Bck_LnFwr_R" in err


def test_a_plan_under_results_links_back_to_the_index(tmp_path):
    assert index_link(tmp_path / "results" / "plan_P04") == "../index.html"
    assert index_link(tmp_path / "results" / "plans" / "P04") == "../../index.html"
    assert index_link(tmp_path / "elsewhere") is None
