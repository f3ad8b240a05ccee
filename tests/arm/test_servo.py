"""Servo mode: MuJoCo position actuators follow the kinematic Artificial World paths."""

import numpy as np
import pytest

from anmrehab.arm import movements
from anmrehab.arm.mjcf import ServoSettings
from anmrehab.arm.servo import run_servo, servo_world_dataset
from anmrehab.errors import OptionError

#: Measured with the default settings: worst 1.36 mm (shrug+swing+side-lift+up-lift);
#: see docs/arm.md. The bound leaves a little room, not an order of magnitude.
MAX_DEVIATION_M = 1.5e-3


@pytest.fixture(scope="module")
def servo_world():
    return servo_world_dataset()


def test_servo_follows_the_kinematic_paths_within_1_5_mm(servo_world):
    assert list(servo_world) == [movements.combination_name(c) for c in movements.combinations()]
    worst = max(r.deviation.max() for r in servo_world.values())
    assert worst < MAX_DEVIATION_M
    for name, r in servo_world.items():
        np.testing.assert_array_equal(r.commanded.points, movements.world_trajectory(name).points)
        assert r.points.shape == (50, 3) and r.commanded.n_clipped == 0


def test_servo_reaches_the_presets(servo_world):
    r = servo_world["shrug+swing+side-lift+up-lift"]
    peak = r.joint_angles[24, :4]
    np.testing.assert_allclose(peak, [25, 45, 80, 90], atol=0.1)
    np.testing.assert_allclose(r.joint_angles[-1, :4], 0.0, atol=0.01)  # back at rest


def test_without_feedforward_the_servo_lags_centimetres():
    # why feedforward is the default: a plain PD servo trails a moving reference
    a = movements.angle_profiles("up-lift")
    lagging = run_servo(a, settings=ServoSettings(feedforward=False)).deviation.max()
    assert lagging > 10 * run_servo(a).deviation.max()
    assert lagging > 0.005


def test_gravity_on_sags_the_arm():
    a = movements.angle_profiles("side-lift")
    sag = run_servo(a, settings=ServoSettings(gravity=True)).deviation.max()
    assert sag > 0.02  # why gravity is off by default: the sag is set by our gain, not the paper


def test_servo_clips_and_reports_like_the_kinematics():
    a = np.zeros((5, 4))
    a[2, 3] = 170.0  # beyond up-lift's upper limit
    r = run_servo(a)
    assert r.commanded.n_clipped == 1 and r.commanded.clipped_joints() == ("up-lift",)


def test_dt_must_be_a_whole_number_of_physics_steps():
    with pytest.raises(OptionError, match="whole number"):
        run_servo(np.zeros((3, 4)), dt=0.3001)


def test_servo_accepts_all_seven_joints():
    q = np.tile([0, 0, 0, 0, 20, 0, 0], (4, 1)).astype(float)
    q[:, 6] = [0, 30, 60, 30]  # grasp: the fingertip moves a little
    r = run_servo(q)
    assert r.joint_angles.shape == (4, 7)
    assert 0.01 < np.linalg.norm(r.points[2] - r.points[0]) < 0.1
    trajectory = r.trajectory("grasp")
    assert trajectory.name == "grasp" and trajectory.dt == 0.3
