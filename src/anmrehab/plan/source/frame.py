"""A person's body frame: from the Kinect frame into our arm's (docs/model.md §11).

**Into the arm's frame.** A hand trajectory from the TRSP data is in Kinect camera space (x the
person's right, y up, z depth; relative to the trial's SpineBase after preprocessing).
docs/model.md §11: express the hand relative to the moving arm's shoulder joint, rotate it
into the arm's frame, and scale it by the ratio of the two arms' lengths:

    p_arm = S_robot + s · M · R · (hand − shoulder)

- ``shoulder``: the moving arm's shoulder joint (``ShoulderLeft`` for side L), point by point,
  so a trunk that leans carries the shoulder with it and only the arm's own motion remains.
- ``R`` (3 × 3) [default]: the person's body frame, estimated from the skeleton rather than
  assumed from the camera (the sensor is tilted, and chairs are turned): up = the median of
  SpineShoulder − SpineBase, left = the median of ShoulderLeft − ShoulderRight made orthogonal
  to up, forward = left × up. Its rows are the arm's x (forward), y (left) and z (up) axes in
  camera coordinates.
- ``M`` **mirrors a left arm onto our right arm** [default]: our arm is a right arm, so a
  left-arm trajectory is reflected in the body's sagittal plane, y → −y (``M = diag(1, −1,
  1)``); a right arm keeps ``M = I``. Forward and up are unchanged; "out to the side" stays out
  to the side.
- ``s`` = our arm's length (shoulder to fingertip with the elbow straight, 0.74 m, from the
  joint table) / the person's (ShoulderX → ElbowX → WristX → HandX, the median over frames):
  the person's end-point is the hand joint, ours the fingertip.
- ``S_robot``: our arm's shoulder (the swing hinge) at rest, (0, −0.18, 0) m.

:class:`BodyFrame` does this and its exact inverse.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.ndimage import median_filter

from anmrehab.arm import joints
from anmrehab.arm.kinematics import chain_points_reference
from anmrehab.data.trajectory import resample
from anmrehab.data.trsp import JOINTS as KINECT_JOINTS
from anmrehab.data.trsp import N_POINTS, Trial, endpoint, normalise_side, segment_repetitions
from anmrehab.errors import DatasetError, OptionError, ShapeError

__all__ = [
    "ROBOT_ARM_LENGTH",
    "ROBOT_SHOULDER",
    "BodyFrame",
    "body_frame",
    "human_arm_length",
    "joint_central",
]

#: Our arm's shoulder (the swing hinge) at rest, m, in the arm's frame.
ROBOT_SHOULDER: np.ndarray = chain_points_reference(joints.REST_DEG)[2].copy()
ROBOT_SHOULDER.setflags(write=False)
#: Our arm's length from the shoulder to the fingertip with the elbow straight, m.
ROBOT_ARM_LENGTH: float = float(
    np.linalg.norm(joints.OFFSETS[4:], axis=1).sum() + np.linalg.norm(joints.TIP_OFFSET)
)
_MIRROR = np.diag([1.0, -1.0, 1.0])
_KJ = {name: i for i, name in enumerate(KINECT_JOINTS)}
_SIDE_NAME = {"L": "Left", "R": "Right"}


def _positions(trials: Trial | Sequence[Trial]) -> np.ndarray:
    trials = [trials] if isinstance(trials, Trial) else list(trials)
    if not trials:
        raise DatasetError("no trials given to estimate the body frame from")
    return np.concatenate([np.asarray(t.positions, dtype=np.float64) for t in trials])


def body_frame_rotation(trials: Trial | Sequence[Trial]) -> np.ndarray:
    """R (3 × 3): rows are forward, left and up of the person, in camera coordinates."""
    pos = _positions(trials)
    up = np.median(pos[:, _KJ["SpineShoulder"]] - pos[:, _KJ["SpineBase"]], axis=0)
    left = np.median(pos[:, _KJ["ShoulderLeft"]] - pos[:, _KJ["ShoulderRight"]], axis=0)
    z = up / np.linalg.norm(up)
    y = left - (left @ z) * z
    norm = np.linalg.norm(y)
    if not np.isfinite(norm) or norm < 1e-6:
        raise DatasetError("cannot tell left from up in this skeleton: the shoulders coincide")
    y /= norm
    x = np.cross(y, z)
    return np.stack([x, y, z])


def human_arm_length(trials: Trial | Sequence[Trial], side: str) -> float:
    """The person's arm, shoulder → elbow → wrist → hand joint, m (the median over frames)."""
    s = _SIDE_NAME[normalise_side(side)]
    pos = _positions(trials)
    chain = [pos[:, _KJ[f"{j}{s}"]] for j in ("Shoulder", "Elbow", "Wrist", "Hand")]
    length = sum(np.linalg.norm(b - a, axis=1) for a, b in itertools.pairwise(chain))
    value = float(np.median(length))
    if not np.isfinite(value) or value <= 0:
        raise DatasetError(f"the {s.lower()} arm has no length in these trials")
    return value


def joint_central(trials: Trial | Sequence[Trial], joint: str, *, n: int = N_POINTS) -> np.ndarray:
    """The central trajectory (n, 3) of any Kinect ``joint``, segmented by the hand's
    repetitions exactly as :func:`anmrehab.data.trsp.central_trajectory` segments the hand,
    despiked and relative to the trial's median SpineBase as the hand is."""
    if joint not in _KJ:
        raise DatasetError(f"unknown Kinect joint {joint!r}; joints: {', '.join(_KJ)}")
    trials = [trials] if isinstance(trials, Trial) else list(trials)
    reps = []
    for t in trials:
        hand = endpoint(t)
        seg = segment_repetitions(hand, dt=t.dt, name=str(t.path or t.name))
        pos = np.asarray(t.positions, dtype=np.float64)
        track = median_filter(pos[:, _KJ[joint]], size=(5, 1), mode="nearest")  # as the hand
        track = track - np.median(pos[:, _KJ["SpineBase"]], axis=0)
        for a, b in seg.bounds:
            if b - a >= 2:
                reps.append(resample(track[a:b], n).points)
    if not reps:
        raise DatasetError(f"no usable repetitions for {joint} in {trials[0].name}")
    return np.mean(reps, axis=0)


@dataclass(frozen=True)
class BodyFrame:
    """The map between a person's Kinect coordinates and our arm's frame (module doc)."""

    rotation: np.ndarray  # (3, 3) rows: forward, left, up in camera coordinates
    side: str  # the person's moving arm, "L" or "R"
    scale: float  # our arm length / the person's
    human_arm_length: float
    robot_shoulder: np.ndarray = field(default_factory=lambda: ROBOT_SHOULDER)

    def __post_init__(self):
        r = np.asarray(self.rotation, dtype=np.float64)
        if r.shape != (3, 3) or not np.allclose(r @ r.T, np.eye(3), atol=1e-9):
            raise ShapeError("BodyFrame.rotation must be a 3 × 3 rotation matrix")
        object.__setattr__(self, "rotation", r)
        object.__setattr__(self, "side", normalise_side(self.side))
        if not (np.isfinite(self.scale) and self.scale > 0):
            raise OptionError(f"BodyFrame.scale must be > 0, got {self.scale!r}")

    @property
    def mirrored(self) -> bool:
        """A left arm is mirrored onto our right arm."""
        return self.side == "L"

    @property
    def linear(self) -> np.ndarray:
        """``s · M · R``: camera-space arm vectors to arm-frame vectors."""
        m = _MIRROR if self.mirrored else np.eye(3)
        return self.scale * (m @ self.rotation)

    def to_arm(self, hand, shoulder) -> np.ndarray:
        """Points (N, 3) in camera space → our arm's frame, given the shoulder (N, 3) or (3,)."""
        h = np.asarray(hand, dtype=np.float64)
        s = np.broadcast_to(np.asarray(shoulder, dtype=np.float64), h.shape)
        return self.robot_shoulder + (h - s) @ self.linear.T

    def from_arm(self, points, shoulder) -> np.ndarray:
        """The inverse of :meth:`to_arm`."""
        p = np.asarray(points, dtype=np.float64)
        s = np.broadcast_to(np.asarray(shoulder, dtype=np.float64), p.shape)
        return s + (p - self.robot_shoulder) @ np.linalg.inv(self.linear).T

    def to_dict(self) -> dict:
        return {
            "rotation_rows_forward_left_up_in_camera": np.round(self.rotation, 9).tolist(),
            "side": self.side,
            "mirrored_onto_right_arm": self.mirrored,
            "scale": self.scale,
            "human_arm_length_m": self.human_arm_length,
            "robot_arm_length_m": ROBOT_ARM_LENGTH,
            "robot_shoulder_m": self.robot_shoulder.tolist(),
        }


def body_frame(trials: Trial | Sequence[Trial], side: str) -> BodyFrame:
    """The :class:`BodyFrame` of the person in ``trials``, moving arm ``side``."""
    length = human_arm_length(trials, side)
    return BodyFrame(body_frame_rotation(trials), side, ROBOT_ARM_LENGTH / length, length)
