"""Driving our arm with human data: from the Kinect frame to joint angles (docs/model.md §11).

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

**Inverse kinematics** (:func:`solve_ik`) [default]: each point is solved for motors 1–4 and
the elbow (joint 5; following a human reach needs it, docs/model.md §11), with the wrist and
fingers at rest, by bounded least squares within the joint limits
(:func:`scipy.optimize.least_squares`, ``trf``, tolerances 1e-15),

    q_j = argmin_{lo ≤ q ≤ hi} ‖fingertip(q) − p_j‖²,

warm-started from point j − 1's solution so the angles move smoothly. The fast path is a
damped Gauss–Newton iteration from that start (minimum-norm steps, clipped to the limits);
where it stays further than ``tol`` away, the bounded least squares runs from it, and the
first point, or one still further than ``tol``, is also tried from a fixed set of starts; the
best is kept (among those within ``tol``, the one nearest the previous angles).
A point still further than ``tol`` is **unreachable**: it is kept, flagged, and its residual
distance (how far the fingertip stays from it) is reported. Nothing is dropped.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.ndimage import median_filter
from scipy.optimize import least_squares

from anmrehab.arm import joints
from anmrehab.arm.kinematics import chain_points_reference, fingertip_batch
from anmrehab.data.trajectory import resample, validate_points
from anmrehab.data.trsp import JOINTS as KINECT_JOINTS
from anmrehab.data.trsp import N_POINTS, Trial, endpoint, normalise_side, segment_repetitions
from anmrehab.errors import DatasetError, OptionError, ShapeError

__all__ = [
    "IK_JOINTS",
    "ROBOT_ARM_LENGTH",
    "ROBOT_SHOULDER",
    "BodyFrame",
    "IKResult",
    "body_frame",
    "human_arm_length",
    "joint_central",
    "solve_ik",
]

#: The joints inverse kinematics moves: motors 1–4 and the elbow (docs/model.md §11).
IK_JOINTS: tuple[str, ...] = joints.JOINT_NAMES[:5]
_N_IK = len(IK_JOINTS)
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


# ---------------------------------------------------------------------- inverse kinematics
@dataclass(frozen=True)
class IKResult:
    """Joint angles for a sequence of fingertip targets, and how close each came."""

    angles: np.ndarray  # (N, 7) deg, every joint (wrist and fingers at rest)
    targets: np.ndarray  # (N, 3) m, arm frame
    reached: np.ndarray  # (N, 3) m, the fingertip at those angles
    residual: np.ndarray  # (N,) m, ‖reached − target‖
    tol: float

    @property
    def reachable(self) -> np.ndarray:
        """(N,) bool: the fingertip gets within ``tol`` of the point."""
        return self.residual <= self.tol

    @property
    def n_unreachable(self) -> int:
        return int((~self.reachable).sum())

    @property
    def max_residual(self) -> float:
        return float(self.residual.max()) if self.residual.size else 0.0


def _starts(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    fixed = [
        joints.REST_DEG[:_N_IK],
        [0.0, 0.0, 0.0, 45.0, 60.0],
        [0.0, 0.0, 0.0, 80.0, 20.0],
        [0.0, 30.0, 30.0, 60.0, 90.0],
        [0.0, 0.0, 60.0, 30.0, 40.0],
        [0.0, 60.0, 10.0, 90.0, 45.0],
        [0.0, -20.0, 20.0, 30.0, 110.0],
        0.5 * (lo + hi),
    ]
    return np.clip(np.asarray(fixed, dtype=np.float64), lo, hi)


_LO, _HI = (np.array(a) for a in joints.LIMITS_DEG[:_N_IK].T)
_H = 1e-4  # deg, central-difference step of the Jacobian


def _full(q5: np.ndarray) -> np.ndarray:
    q = np.array(joints.REST_DEG, dtype=np.float64)
    q[:_N_IK] = q5
    return q


def _tip_and_jacobian(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The fingertip (3,) at ``q`` (5,) and its Jacobian (3, 5) in m/deg, by central
    differences in one batch of forward kinematics."""
    Q = np.tile(np.asarray(joints.REST_DEG, dtype=np.float64), (2 * _N_IK + 1, 1))
    eye = np.eye(_N_IK) * _H
    Q[:, :_N_IK] = np.concatenate([q[None], q + eye, q - eye])
    tips = fingertip_batch(Q)
    return tips[0], ((tips[1 : _N_IK + 1] - tips[_N_IK + 1 :]) / (2 * _H)).T


def _newton(
    target: np.ndarray, x0: np.ndarray, lo: np.ndarray, hi: np.ndarray, iters: int = 60
) -> tuple[np.ndarray, float]:
    """The fast path: damped Gauss–Newton (minimum-norm steps, so the redundant angles move as
    little as they can), clipped to the limits, with joints held at a limit they push against."""
    q = np.clip(np.asarray(x0, dtype=np.float64), lo, hi)
    free = np.ones(_N_IK, bool)
    r = np.inf
    for _ in range(iters):
        tip, J = _tip_and_jacobian(q)
        e = target - tip
        r = float(np.linalg.norm(e))
        if r < 1e-12:
            break
        Jf = J[:, free]
        dq = np.zeros(_N_IK)
        dq[free] = Jf.T @ np.linalg.solve(Jf @ Jf.T + 1e-10 * np.eye(3), e)
        big = np.abs(dq).max()
        if big > 20.0:  # degrees: keep each step in the region where the model holds
            dq *= 20.0 / big
        new = np.clip(q + dq, lo, hi)
        free = ~(((new <= lo) & (dq < 0)) | ((new >= hi) & (dq > 0)))
        if not free.any():
            break
        q = new
    tip, _ = _tip_and_jacobian(q)
    return q, float(np.linalg.norm(target - tip))


def _solve_one(
    target: np.ndarray, x0: np.ndarray, lo: np.ndarray, hi: np.ndarray
) -> tuple[np.ndarray, float]:
    """Bounded least squares from ``x0`` (the robust path)."""

    def fun(q):
        return fingertip_batch(_full(q)[None])[0] - target

    def jac(q):
        return _tip_and_jacobian(q)[1]

    x0 = np.clip(x0, lo + 1e-9, hi - 1e-9)
    sol = least_squares(
        fun,
        x0,
        jac=jac,
        bounds=(lo, hi),
        method="trf",
        xtol=1e-15,
        ftol=1e-15,
        gtol=1e-15,
        max_nfev=200,
    )
    q = np.clip(sol.x, lo, hi)
    return q, float(np.linalg.norm(fun(q)))


def solve_ik(points, *, tol: float = 1e-5, q0=None, limits_deg=None) -> IKResult:
    """Joint angles that put our fingertip on each of ``points`` (N, 3), in the arm's frame.

    ``tol`` (m) is how close counts as reached; ``q0`` (5,) optionally seeds the first point.
    ``limits_deg`` (5, 2), ``[lower, upper]`` per IK joint in degrees, narrows the search to a
    range inside the joint limits (a patient's range of motion); default: the joint limits.
    See the module doc for the method.
    """
    pts = validate_points(points, name="inverse-kinematics targets", min_points=1)
    if not (np.isfinite(tol) and tol > 0):
        raise OptionError(f"tol must be > 0 m, got {tol!r}")
    lo, hi = _LO, _HI
    if limits_deg is not None:
        lim = np.asarray(limits_deg, dtype=np.float64)
        if lim.shape != (_N_IK, 2) or not np.all(lim[:, 0] <= lim[:, 1]):
            raise OptionError(f"limits_deg must be ({_N_IK}, 2) [lower, upper] pairs, got {lim}")
        lo, hi = np.maximum(lim[:, 0], _LO), np.minimum(lim[:, 1], _HI)
    starts = _starts(lo, hi)
    n = pts.shape[0]
    Q = np.empty((n, _N_IK))
    res = np.empty(n)
    prev = None if q0 is None else np.asarray(q0, dtype=np.float64).reshape(_N_IK)
    for j in range(n):
        cands = []
        if prev is not None:
            cands.append(_newton(pts[j], prev, lo, hi))
            if cands[0][1] > tol:
                cands.append(_solve_one(pts[j], prev, lo, hi))
        if prev is None or min(c[1] for c in cands) > tol:
            fast = [_newton(pts[j], s, lo, hi) for s in starts]
            cands += fast
            if min(c[1] for c in fast) > tol:
                cands += [_solve_one(pts[j], s, lo, hi) for s in starts]
        ref = prev if prev is not None else joints.REST_DEG[:_N_IK]
        good = [c for c in cands if c[1] <= tol]
        if good:
            q, r = min(good, key=lambda c: float(np.linalg.norm(c[0] - ref)))
        else:
            q, r = min(cands, key=lambda c: c[1])
        Q[j], res[j] = q, r
        prev = q
    angles = np.tile(np.asarray(joints.REST_DEG, dtype=np.float64), (n, 1))
    angles[:, :_N_IK] = Q
    reached = fingertip_batch(angles)
    residual = np.linalg.norm(reached - pts, axis=1)
    return IKResult(angles, pts.copy(), reached, residual, float(tol))
