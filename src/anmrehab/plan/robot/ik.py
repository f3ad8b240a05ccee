"""Inverse kinematics of our arm for a fingertip path in the arm's frame (docs/model.md §11).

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

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from anmrehab.arm import joints
from anmrehab.arm.kinematics import fingertip_batch
from anmrehab.data.trajectory import validate_points
from anmrehab.errors import OptionError

__all__ = ["IK_JOINTS", "IKResult", "solve_ik"]

#: The joints inverse kinematics moves: motors 1–4 and the elbow (docs/model.md §11).
IK_JOINTS: tuple[str, ...] = joints.JOINT_NAMES[:5]
_N_IK = len(IK_JOINTS)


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
