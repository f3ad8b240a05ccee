"""Replay a timed stage on the MuJoCo arm: the dynamics, not only kinematics.

The arm is the MuJoCo model built from the joint table (:func:`anmrehab.arm.mjcf.load_model`),
with a position servo on every joint (:mod:`anmrehab.arm.servo`: a PD loop, critically damped
at 5 Hz, ``kp = I·ω²``, ``kv = 2ζ·I·ω`` with ``I`` the joint's largest inertia over the
workspace; velocity feedforward). At every physics step (2 ms) the servos are commanded the
trajectory's angle and speed at that instant (``ctrl = q(τ) + (kv/kp)·q̇(τ)``). The arm
starts at rest on the first sample. Two replays (:data:`REPLAYS`):

- ``ideal``: gravity off, ideal servos (what the path itself asks of the arm);
- ``gravity``: gravity on (9.81 m/s², the model's masses: capsules of 1,000 kg/m³) with the
  controller a real arm uses, **gravity compensation plus PD**: the same PD servos plus a
  feedforward torque ``g(q_d)``, the gravity torque of the commanded posture from the
  model's own inverse dynamics (``mj_inverse`` at rest in ``q_d``), so the PD loop corrects
  only what the model does not predict.

What is measured, at every sample of the retimed trajectory:

- the **tracking error**: the distance between the fingertip of the simulated arm and the
  fingertip the commanded angles would give (forward kinematics), in cm;
- the **joint speeds actually reached** (MuJoCo's joint velocities at every physics step);
- the simulated joint angles, which the animations draw.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import mujoco
import numpy as np

from anmrehab.arm import joints
from anmrehab.arm.kinematics import fingertip_batch
from anmrehab.arm.mjcf import DEFAULT_SERVO, FINGERTIP_SITE, ServoSettings, load_model
from anmrehab.plan.robot.timing import Retimed

__all__ = ["REPLAYS", "ReplayResult", "replay"]

#: The replays of every accepted stage (module doc).
REPLAYS = ("ideal", "gravity")


@dataclass(frozen=True, eq=False)
class ReplayResult:
    """What servo mode did along one retimed stage."""

    times: np.ndarray  # (M,) s, the retimed samples
    angles: np.ndarray  # (M, 7) deg, the simulated joint angles at each sample
    fingertip: np.ndarray  # (M, 3) m, the simulated fingertip
    commanded_fingertip: np.ndarray  # (M, 3) m, forward kinematics of the commanded angles
    peak_speed: np.ndarray  # (7,) deg/s, the largest |joint velocity| over every physics step
    settings: ServoSettings
    compensation: bool = False  # gravity compensation g(q_d) added to the PD servos

    @property
    def error(self) -> np.ndarray:
        """(M,) tracking error, m."""
        return np.linalg.norm(self.fingertip - self.commanded_fingertip, axis=1)

    @property
    def mean_error_cm(self) -> float:
        return float(100 * self.error.mean())

    @property
    def max_error_cm(self) -> float:
        return float(100 * self.error.max())

    def summary(self) -> dict:
        return {
            "tracking_error_mean_cm": self.mean_error_cm,
            "tracking_error_max_cm": self.max_error_cm,
            "peak_speed_deg_s": dict(zip(joints.JOINT_NAMES, self.peak_speed.tolist())),
            "servo": {
                "timestep_s": self.settings.timestep,
                "natural_hz": self.settings.natural_hz,
                "damping_ratio": self.settings.damping_ratio,
                "gravity": self.settings.gravity,
                "gravity_compensation": self.compensation,
                "feedforward": self.settings.feedforward,
                "controller": (
                    "PD position servos with velocity feedforward"
                    + (" and gravity compensation g(q_d)" if self.compensation else "")
                ),
            },
        }


def replay(retimed: Retimed, mode: str = "ideal") -> ReplayResult:
    """Play ``retimed`` on the MuJoCo arm, ``mode`` one of :data:`REPLAYS` (module doc)."""
    if mode not in REPLAYS:
        raise ValueError(f"replay mode {mode!r}: one of {', '.join(REPLAYS)}")
    settings = DEFAULT_SERVO if mode == "ideal" else replace(DEFAULT_SERVO, gravity=True)
    return _replay(retimed, settings, compensation=mode == "gravity")


def _gravity(model, q_rad: np.ndarray) -> np.ndarray:
    """(S, nv) the gravity torque of each posture (at rest), by inverse dynamics."""
    data = mujoco.MjData(model)
    out = np.empty((q_rad.shape[0], model.nv))
    for i, q in enumerate(q_rad):
        data.qpos[:] = q
        data.qvel[:] = 0.0
        data.qacc[:] = 0.0
        mujoco.mj_inverse(model, data)
        out[i] = data.qfrc_inverse
    return out


def _replay(retimed: Retimed, settings: ServoSettings, *, compensation: bool) -> ReplayResult:
    model = load_model(settings)
    data = mujoco.MjData(model)
    site = model.site(FINGERTIP_SITE).id
    kp, kv = -model.actuator_biasprm[:, 1], -model.actuator_biasprm[:, 2]
    lead = kv / kp if settings.feedforward else np.zeros(model.nu)
    h = settings.timestep
    T = retimed.duration
    n_steps = int(np.ceil(T / h - 1e-9))
    # the trajectory at every physics step: path position s(τ), then angles and speeds
    taus = np.arange(n_steps + 1) * h
    traj_q, traj_v = _evaluate(retimed, np.minimum(taus, T))
    ctrl = np.deg2rad(traj_q + lead[None, :] * traj_v)
    grav = _gravity(model, np.deg2rad(traj_q)) if compensation else None
    samples = retimed.times
    at_step = np.minimum(np.round(samples / h).astype(int), n_steps)
    m = samples.size
    angles = np.empty((m, model.nq))
    tip = np.empty((m, 3))
    data.qpos[:] = np.deg2rad(retimed.positions[0])
    data.qvel[:] = 0.0
    peak = np.zeros(model.nv)
    k = 0
    for step in range(n_steps + 1):
        while k < m and at_step[k] == step:
            mujoco.mj_kinematics(model, data)
            angles[k] = data.qpos
            tip[k] = data.site_xpos[site]
            k += 1
        if step == n_steps:
            break
        data.ctrl[:] = ctrl[step]
        if grav is not None:
            data.qfrc_applied[:] = grav[step]
        mujoco.mj_step(model, data)
        np.maximum(peak, np.abs(data.qvel), out=peak)
    commanded = fingertip_batch(np.ascontiguousarray(retimed.positions))
    return ReplayResult(
        times=samples.copy(),
        angles=np.rad2deg(angles),
        fingertip=tip,
        commanded_fingertip=commanded,
        peak_speed=np.rad2deg(peak),
        settings=settings,
        compensation=compensation,
    )


def _evaluate(retimed: Retimed, taus: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Angles (deg) and speeds (deg/s) of the retimed trajectory at times ``taus``."""
    return retimed.at(taus), retimed.at(taus, 1)
