"""A stage made ready for the robot: inside the range, retimed, checked; or refused."""

import numpy as np

from anmrehab.arm import joints
from anmrehab.arm.kinematics import fingertip_batch
from anmrehab.plan.request.limits import default_limits
from anmrehab.plan.robot.replay import replay
from anmrehab.plan.robot.stage import make_robot_stage


def _reach(elbow_from=60.0, elbow_to=110.0, n=30):
    """A forward reach of our own arm: up-lift and elbow move together."""
    t = np.linspace(0, 1, n)[:, None]
    q = np.tile(np.asarray(joints.REST_DEG, float), (n, 1))
    q[:, 3] = (10 + 30 * np.sin(np.pi * t)).ravel()
    q[:, 4] = (elbow_from + (elbow_to - elbow_from) * np.sin(np.pi * t / 2) ** 2).ravel()
    return fingertip_batch(q)


def test_a_stage_inside_the_limits_is_retimed_and_every_sample_passes():
    lim = default_limits()
    rs = make_robot_stage(_reach(), 0.08, lim)
    assert rs.accepted and rs.refusal is None and not rs.violations
    r = rs.retimed
    # the range of motion less its margin, on every sample
    assert np.all(r.positions >= lim.inner_rom_deg[:, 0] - 1e-9)
    assert np.all(r.positions <= lim.inner_rom_deg[:, 1] + 1e-9)
    assert np.all(np.abs(r.velocities) <= lim.max_speed + 1e-9)
    assert np.all(np.abs(r.accelerations) <= lim.max_acceleration * (1 + 1e-6))
    assert np.all(np.abs(r.jerks) <= lim.max_jerk * (1 + 1e-6))
    assert np.all(r.peak_jerk <= lim.max_jerk * (1 + 1e-6))
    # at rest with zero acceleration at both ends
    assert np.all(r.velocities[[0, -1]] == 0) and np.all(r.accelerations[[0, -1]] == 0)
    assert np.all(rs.fingertip >= lim.workspace[0]) and np.all(rs.fingertip <= lim.workspace[1])
    assert r.duration > r.original_duration  # 2.3 s as learned is too fast for 30 °/s
    check = rs.check()
    assert check["accepted"] and check["retimed_duration_s"] == r.duration
    rp = replay(r)
    assert rp.max_error_cm < 1.0 and rp.mean_error_cm < rp.max_error_cm
    moved = r.peak_speed[:5] > 1.0
    assert np.allclose(rp.peak_speed[:5][moved], r.peak_speed[:5][moved], rtol=0.1, atol=1.0)


def test_a_stage_outside_the_patients_range_is_refused_naming_joint_place_and_amount():
    lim = default_limits().with_values({"joints": {"elbow": {"range": [0, 80]}}})
    rs = make_robot_stage(_reach(elbow_to=125.0), 0.08, lim)
    assert not rs.accepted and rs.retimed is None
    v = rs.violations[0]
    assert v.kind == "range_of_motion" and v.what == "elbow" and v.unit == "deg"
    assert v.excess > 1.0 and v.limit == 75.0 and v.point is not None  # 80° less the 5° margin
    msg = rs.refusal
    assert "elbow" in msg and "beyond 5° to 75°, the patient's range 0° to 80° less" in msg
    assert f"point {v.point} of 30" in msg and "t = " in msg and "misses the path by" in msg
    # the worst place first
    assert all(v.excess >= w.excess for w in rs.violations)


def test_redundancy_finds_a_posture_inside_a_narrower_range():
    # the unconstrained posture uses the shrug; the range forbids it, the other joints manage
    pts = _reach()
    free = make_robot_stage(pts, 0.08, default_limits()).ik_free
    lim = default_limits().with_values({"joints": {"shrug": {"range": [-10, 2]}}})
    rs = make_robot_stage(pts, 0.08, lim)
    assert rs.accepted, rs.refusal
    assert rs.ik.angles[:, 0].max() <= 2 + 1e-9
    assert rs.ik.max_residual < 1e-5 and free.max_residual < 1e-5


def test_the_workspace_refuses_with_the_axis_and_distance():
    lim = default_limits()
    ws = np.array(lim.workspace)
    tip = _reach()
    ws[1, 2] = tip[:, 2].max() - 0.03  # the path rises 3 cm above the box
    rs = make_robot_stage(tip, 0.08, lim.with_values({"workspace": {"z": ws[:, 2].tolist()}}))
    assert not rs.accepted
    v = next(v for v in rs.violations if v.kind == "workspace")
    assert v.what == "z" and 0.02 < v.excess < 0.04
    assert "beyond the workspace's upper z" in v.message and "cm" in v.message


def test_a_joint_held_at_rest_outside_its_range_is_refused():
    lim = default_limits().with_values({"joints": {"wrist": {"range": [10, 40]}}})
    rs = make_robot_stage(_reach(), 0.08, lim)
    assert not rs.accepted and "wrist is held at its rest 0°" in rs.refusal
