"""Servo mode: drive the MuJoCo arm with position actuators along commanded angle profiles.

This is the stand-in for running the paper's V-REP arm (docs/model.md §11): the angle samples (every
``dt`` = 0.3 s) are interpolated linearly at the physics timestep, fed to the position
actuators, and the fingertip site is sampled every ``dt``. The kinematic path
(:func:`anmrehab.arm.kinematics.forward`) is what an ideal servo would give; servo mode measures
how far a simulated one falls behind (docs/arm.md gives the numbers).

Settings (:class:`~anmrehab.arm.mjcf.ServoSettings`, all [default]):

- gravity off: the paper's arm is position-controlled and reaches its preset angles; with
  gravity on, the sag ``m·g·l/kp`` would depend only on our choice of gain;
- every joint a critically damped 5 Hz loop (gains from the arm's inertia, see
  :func:`~anmrehab.arm.mjcf.servo_gains`);
- velocity feedforward: the command is ``q_ref + (kv/kp)·q̇_ref``, so the actuator force is
  ``kp·(q_ref − q) + kv·(q̇_ref − q̇)``: a PD servo with feedforward, which removes the lag a
  plain PD servo has on a moving reference.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from anmrehab.arm.joints import N_JOINTS
from anmrehab.arm.kinematics import KinematicsResult, forward, motors_to_joints
from anmrehab.arm.mjcf import DEFAULT_SERVO, FINGERTIP_SITE, ServoSettings, load_model
from anmrehab.arm.movements import DT, angle_profiles, combination_name, combinations
from anmrehab.data.trajectory import Trajectory
from anmrehab.errors import OptionError

__all__ = ["ServoResult", "run_servo", "servo_world_dataset"]


@dataclass(frozen=True)
class ServoResult:
    """What servo mode recorded, one row per sample (every ``dt`` seconds)."""

    points: np.ndarray  # (N, 3) fingertip site, m
    joint_angles: np.ndarray  # (N, 7) measured joint angles, deg
    commanded: KinematicsResult  # the commanded angles (clipped) and their kinematic path
    dt: float
    settings: ServoSettings

    @property
    def deviation(self) -> np.ndarray:
        """(N,) distance between the servo's and the kinematic fingertip, m."""
        return np.linalg.norm(self.points - self.commanded.points, axis=1)

    def trajectory(self, name: str = ""):
        """The servo fingertip path as a :class:`~anmrehab.data.trajectory.Trajectory`."""
        return Trajectory(self.points, self.dt, name)


def run_servo(angles_deg, dt: float = 0.3, settings: ServoSettings = DEFAULT_SERVO) -> ServoResult:
    """Run the position servos along ``angles_deg`` (N, 4) or (N, 7), degrees, every ``dt`` s.

    Angles are clipped to the joint limits first (reported in ``result.commanded``). The arm
    starts at the first sample at rest; the fingertip is recorded at t = 0, dt, …, (N−1)·dt.
    """
    cmd = forward(angles_deg)
    q_cmd = cmd.angles if cmd.angles.shape[1] == N_JOINTS else motors_to_joints(cmd.angles)
    substeps = dt / settings.timestep
    if not (math.isfinite(substeps) and substeps >= 1 and abs(substeps - round(substeps)) < 1e-9):
        raise OptionError(
            f"run_servo: dt = {dt!r} s must be a whole number of physics timesteps "
            f"({settings.timestep!r} s)"
        )
    substeps = round(substeps)
    model = load_model(settings)
    data = mujoco.MjData(model)
    site = model.site(FINGERTIP_SITE).id
    q_rad = np.deg2rad(q_cmd)
    # Feedforward: the position actuator gives kp·(ctrl − q) − kv·q̇, so with
    # ctrl = q_ref + (kv/kp)·q̇_ref it gives kp·(q_ref − q) + kv·(q̇_ref − q̇).
    kp, kv = -model.actuator_biasprm[:, 1], -model.actuator_biasprm[:, 2]
    lead = kv / kp if settings.feedforward else np.zeros(model.nu)
    frac = np.arange(substeps) / substeps  # where each physics step starts inside a sample interval

    n = q_rad.shape[0]
    points = np.empty((n, 3))
    measured = np.empty((n, N_JOINTS))
    data.qpos[:] = q_rad[0]
    data.qvel[:] = 0.0
    for k in range(n):
        mujoco.mj_kinematics(model, data)
        points[k] = data.site_xpos[site]
        measured[k] = data.qpos
        if k == n - 1:
            break
        slope = (q_rad[k + 1] - q_rad[k]) / dt
        ctrl = q_rad[k] + np.outer(frac * dt, slope) + lead * slope
        for s in range(substeps):
            data.ctrl[:] = ctrl[s]
            mujoco.mj_step(model, data)
    return ServoResult(points, np.rad2deg(measured), cmd, float(dt), settings)


def servo_world_dataset(settings: ServoSettings = DEFAULT_SERVO) -> dict[str, ServoResult]:
    """The 15 Artificial World movements run through servo mode, by name, in order."""
    return {combination_name(c): run_servo(angle_profiles(c), DT, settings) for c in combinations()}
