"""Forward kinematics: the numba kernels against the NumPy reference and against MuJoCo."""

import mujoco
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from anmrehab.arm import kinematics as kin
from anmrehab.arm.joints import LIMITS_DEG, MOTOR_RANGES, REST_DEG
from anmrehab.arm.mjcf import FINGERTIP_SITE, load_model
from anmrehab.errors import OptionError, ShapeError

from .conftest import uniform_joints, uniform_motors

N_MUJOCO = 2000  # configurations compared with MuJoCo (the brief asks for at least 1,000)


def mujoco_fingertips(q_deg):
    """Fingertip site positions from MuJoCo's own forward kinematics, one config at a time."""
    model = load_model()
    data = mujoco.MjData(model)
    site = model.site(FINGERTIP_SITE).id
    out = np.empty((len(q_deg), 3))
    for k, q in enumerate(q_deg):
        data.qpos[:] = np.deg2rad(q)
        mujoco.mj_kinematics(model, data)
        out[k] = data.site_xpos[site]
    return out


def test_numba_matches_mujoco_on_random_configurations(rng):
    q = uniform_joints(rng, N_MUJOCO)
    ours = kin.fingertip_batch(q)
    theirs = mujoco_fingertips(q)
    assert np.abs(ours - theirs).max() < 1e-9


def test_motor_kernel_matches_mujoco_with_joints_5_to_7_at_rest(rng):
    motors = uniform_motors(rng, 1000)
    out = np.empty((1000, 3))
    kin.fingertip_motors_nb(np.ascontiguousarray(motors.T), out)
    theirs = mujoco_fingertips(kin.motors_to_joints(motors))
    assert np.abs(out - theirs).max() < 1e-9


def test_reference_matches_numba(rng):
    q = uniform_joints(rng, 300)
    ref = np.array([kin.fingertip_reference(row) for row in q])
    np.testing.assert_allclose(kin.fingertip_batch(q), ref, rtol=0, atol=1e-12)
    motors = q[:, :4]
    out = np.empty((300, 3))
    kin.fingertip_motors_nb(np.ascontiguousarray(motors.T), out)
    ref_motors = np.array([kin.fingertip_reference(row) for row in kin.motors_to_joints(motors)])
    np.testing.assert_allclose(out, ref_motors, rtol=0, atol=1e-12)


def test_rest_pose_hangs_below_the_shoulder_with_the_elbow_bent():
    tip = kin.fingertip_reference(REST_DEG)
    pts = kin.chain_points_reference(REST_DEG)
    shoulder, elbow = pts[2], pts[5]
    np.testing.assert_allclose(shoulder, [0, -0.18, 0], atol=1e-15)
    np.testing.assert_allclose(elbow, [0, -0.18, -0.30], atol=1e-15)
    # forearm + hand (0.44 m) bent 20° forward at the elbow
    bend = np.deg2rad(20.0)
    np.testing.assert_allclose(
        tip, elbow + 0.44 * np.array([np.sin(bend), 0, -np.cos(bend)]), atol=1e-12
    )
    assert np.linalg.norm(np.diff(pts, axis=0), axis=1).sum() == pytest.approx(0.92)


def _tip_with(**motors):
    q = REST_DEG.copy()
    for i, name in enumerate(("shrug", "swing", "side_lift", "up_lift")):
        q[i] = motors.get(name, 0.0)
    return kin.fingertip_reference(q)


def test_positive_angles_move_in_the_named_direction():
    rest = kin.fingertip_reference(REST_DEG)
    assert _tip_with(shrug=20)[2] > rest[2]  # shrug: the shoulder (and hand) rise
    assert _tip_with(side_lift=60)[1] < rest[1] - 0.3  # side-lift: out to the right (-y) ...
    assert _tip_with(side_lift=60)[2] > rest[2] + 0.2  # ... and up
    assert _tip_with(up_lift=60)[0] > rest[0] + 0.3  # up-lift: forward ...
    assert _tip_with(up_lift=60)[2] > rest[2] + 0.2  # ... and up
    # swing: with the arm out to the side, positive swing brings it forward and inward
    side = _tip_with(side_lift=90)
    swung = _tip_with(side_lift=90, swing=45)
    assert swung[0] > side[0] + 0.3 and swung[1] > side[1] + 0.2


def test_forward_clips_and_reports():
    a = np.array([[0.0, 0.0, 0.0, 0.0], [50.0, -40.0, 80.0, 200.0]])
    res = kin.forward(a)
    assert res.n_clipped == 3
    assert res.clipped.tolist() == [[False] * 4, [True, True, False, True]]
    assert res.max_excess_deg == pytest.approx(200.0 - MOTOR_RANGES[3, 1])
    np.testing.assert_array_equal(
        res.angles[1], [MOTOR_RANGES[0, 1], MOTOR_RANGES[1, 0], 80.0, MOTOR_RANGES[3, 1]]
    )
    assert res.clipped_joints() == ("shrug", "swing", "up-lift")
    np.testing.assert_allclose(res.points[1], kin.forward(res.angles[1:]).points[0], atol=0)
    assert not res.points.flags.writeable


def test_forward_within_limits_clips_nothing(rng):
    res = kin.forward(uniform_joints(rng, 100))
    assert res.n_clipped == 0 and res.max_excess_deg == 0.0 and not res.clipped.any()


def test_forward_clips_joints_5_to_7_too():
    q = REST_DEG.copy()
    q[4] = -5.0  # the elbow does not hyperextend
    res = kin.forward(q[None, :])
    assert res.clipped_joints() == ("elbow",)
    assert res.angles[0, 4] == LIMITS_DEG[4, 0]
    assert res.max_excess_deg == pytest.approx(5.0)


@settings(max_examples=60, deadline=None)
@given(arrays(np.float64, (3, 4), elements=st.floats(-400, 400)))
def test_forward_equals_reference_of_the_clipped_angles(a):
    res = kin.forward(a)
    for row, used in zip(res.points, res.angles):
        ref = kin.fingertip_reference(np.concatenate([used, REST_DEG[4:]]))
        np.testing.assert_allclose(row, ref, rtol=0, atol=1e-12)
    assert (res.angles >= MOTOR_RANGES[:, 0]).all() and (res.angles <= MOTOR_RANGES[:, 1]).all()
    assert res.n_clipped == int(((a < MOTOR_RANGES[:, 0]) | (a > MOTOR_RANGES[:, 1])).sum())


@pytest.mark.parametrize("shape", [(4,), (7,), (3, 5), (2, 4, 1)])
def test_forward_rejects_wrong_shapes(shape):
    with pytest.raises(ShapeError, match=r"\(N, 4\)"):
        kin.forward(np.zeros(shape))


def test_forward_rejects_nan():
    a = np.zeros((3, 4))
    a[2, 1] = np.nan
    with pytest.raises(OptionError, match="row 2"):
        kin.forward(a)


def test_kernels_hold_todays_joint_table():
    # The disk cache of numba does not see edits to the table; import-time refresh does.
    assert not kin._refresh_stale_kernels()
    np.testing.assert_array_equal(kin._baked_table(), kin._TABLE_VECTOR)


def test_workspace_box_holds_every_reachable_fingertip_and_is_tight(rng):
    lo, hi = kin.workspace_bounds()
    pts = kin.forward(uniform_motors(rng, 200_000)).points
    assert (pts >= lo - 1e-10).all() and (pts <= hi + 1e-10).all()
    # random samples come within 3 cm of every face: the box is not padded
    assert (pts.min(axis=0) - lo < 0.03).all() and (hi - pts.max(axis=0) < 0.03).all()
    assert lo is kin.workspace_bounds()[0]  # computed once
