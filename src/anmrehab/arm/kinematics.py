"""Forward kinematics of the arm: a readable NumPy reference and fast numba kernels.

Both are built from the joint table (:mod:`anmrehab.arm.joints`). With ``T_i`` the moving frame
of joint ``i`` (a 4×4 homogeneous transform, ``T_0`` the world),

    T_i = T_{i-1} · Trans(offset_i) · Rot(axis_i, q_i),      fingertip = T_7 · tip,

which is :func:`fingertip_reference`. The kernels compute the same point from the tip inwards,
``v ← offset_i + Rot(axis_i, q_i) · v`` for i = 7..1 with Rodrigues' formula, which needs no
matrix products; tests check them against the reference and against MuJoCo's ``mj_kinematics``.

The raw kernels do not clip. :func:`forward` is the checked entry point: it clips angles to the
joint limits and reports what it clipped.

Numba caches compiled kernels on disk, and its cache does not notice edits to the joint table
(globals are baked in as constants). :func:`_refresh_stale_kernels` runs at import and
recompiles the kernels when the baked table differs from the live one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numba import njit, prange
from scipy.optimize import minimize

from anmrehab.arm.joints import (
    AXES,
    JOINT_NAMES,
    LIMITS_DEG,
    MOTOR_RANGES,
    N_JOINTS,
    N_MOTORS,
    OFFSETS,
    REST_DEG,
    TIP_OFFSET,
)
from anmrehab.data.trajectory import Trajectory
from anmrehab.errors import OptionError, ShapeError

__all__ = [
    "KinematicsResult",
    "chain_points_reference",
    "fingertip_batch",
    "fingertip_motors_nb",
    "fingertip_reference",
    "forward",
    "motors_to_joints",
    "workspace_bounds",
]

DEG = math.pi / 180.0


# --------------------------------------------------------------------------------------------
# NumPy reference: the specification
# --------------------------------------------------------------------------------------------
def _rotation(axis: np.ndarray, angle_rad: float) -> np.ndarray:
    """3×3 rotation by ``angle_rad`` about the unit ``axis`` (right-hand rule)."""
    k = np.asarray(axis, dtype=np.float64)
    kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + math.sin(angle_rad) * kx + (1.0 - math.cos(angle_rad)) * (kx @ kx)


def _joint_transform(i: int, angle_deg: float) -> np.ndarray:
    """Trans(offset_i) · Rot(axis_i, q_i) as a 4×4 homogeneous transform."""
    t = np.eye(4)
    t[:3, :3] = _rotation(AXES[i], angle_deg * DEG)
    t[:3, 3] = OFFSETS[i]
    return t


def _frames_reference(q_deg, first: int = 0) -> list[np.ndarray]:
    """Moving frames of joints ``first..7`` for angles ``q_deg`` (one per joint from ``first``)."""
    q = np.asarray(q_deg, dtype=np.float64)
    if q.shape != (N_JOINTS - first,):
        raise ShapeError(f"expected {N_JOINTS - first} joint angles, got shape {q.shape}")
    t = np.eye(4)
    frames = []
    for i in range(first, N_JOINTS):
        t = t @ _joint_transform(i, q[i - first])
        frames.append(t)
    return frames


def fingertip_reference(q_deg7) -> np.ndarray:
    """Fingertip (3,) in the world frame, m, for 7 joint angles in degrees. No clipping."""
    t = _frames_reference(q_deg7)[-1]
    return t[:3, :3] @ TIP_OFFSET + t[:3, 3]


def chain_points_reference(q_deg7) -> np.ndarray:
    """Points along the arm (9, 3), m: the base, the 7 hinge positions, the fingertip.

    Hinges that share a point (the three shoulder motors) repeat it; used to draw the arm.
    """
    frames = _frames_reference(q_deg7)
    pts = [np.zeros(3)] + [f[:3, 3] for f in frames]
    pts.append(frames[-1][:3, :3] @ TIP_OFFSET + frames[-1][:3, 3])
    return np.array(pts)


def motors_to_joints(angles_deg) -> np.ndarray:
    """(N, 4) motor angles → (N, 7) joint angles, with joints 5-7 at rest."""
    a = np.asarray(angles_deg, dtype=np.float64)
    rest = np.broadcast_to(REST_DEG[N_MOTORS:], (a.shape[0], N_JOINTS - N_MOTORS))
    return np.ascontiguousarray(np.hstack([a, rest]))


#: Fingertip in the moving frame of motor 4 when joints 5-7 rest: the motor kernel's start.
_DISTAL: np.ndarray = (lambda t: t[:3, :3] @ TIP_OFFSET + t[:3, 3])(
    _frames_reference(REST_DEG[N_MOTORS:], first=N_MOTORS)[-1]
)
_DISTAL.setflags(write=False)


# --------------------------------------------------------------------------------------------
# numba kernels (the joint table's arrays are compile-time constants)
# --------------------------------------------------------------------------------------------
@njit(cache=True)
def _apply_joint(i, angle_rad, v0, v1, v2):
    """offset_i + Rot(axis_i, angle) · v, by Rodrigues' formula."""
    k0 = AXES[i, 0]
    k1 = AXES[i, 1]
    k2 = AXES[i, 2]
    c = math.cos(angle_rad)
    s = math.sin(angle_rad)
    kv = (k0 * v0 + k1 * v1 + k2 * v2) * (1.0 - c)
    r0 = v0 * c + (k1 * v2 - k2 * v1) * s + k0 * kv
    r1 = v1 * c + (k2 * v0 - k0 * v2) * s + k1 * kv
    r2 = v2 * c + (k0 * v1 - k1 * v0) * s + k2 * kv
    return OFFSETS[i, 0] + r0, OFFSETS[i, 1] + r1, OFFSETS[i, 2] + r2


@njit(cache=True)
def _fingertip_row(Q_deg, k, out):
    v0 = TIP_OFFSET[0]
    v1 = TIP_OFFSET[1]
    v2 = TIP_OFFSET[2]
    for i in range(N_JOINTS - 1, -1, -1):
        v0, v1, v2 = _apply_joint(i, Q_deg[k, i] * DEG, v0, v1, v2)
    out[k, 0] = v0
    out[k, 1] = v1
    out[k, 2] = v2


#: Below this many configurations :func:`fingertip_batch` runs serially: starting the thread
#: team costs more than the work (milliseconds when the cores are busy with other processes).
PARALLEL_MIN = 65536


@njit(cache=True, parallel=True)
def fingertip_batch(Q_deg):
    """Fingertips (K, 3), m, for K configurations of 7 joint angles (K, 7) in degrees.

    No clipping (see :func:`forward`). Runs in parallel over K when K ≥ :data:`PARALLEL_MIN`.
    """
    if Q_deg.ndim != 2 or Q_deg.shape[1] != N_JOINTS:
        raise ValueError("fingertip_batch: expected a (K, 7) array of joint angles in degrees")
    K = Q_deg.shape[0]
    out = np.empty((K, 3))
    if K >= PARALLEL_MIN:
        for k in prange(K):
            _fingertip_row(Q_deg, k, out)
    else:
        for k in range(K):
            _fingertip_row(Q_deg, k, out)
    return out


@njit(cache=True)
def fingertip_motors_nb(angles_deg, out):
    """Fill ``out`` (N, 3) with fingertips for motor angles ``angles_deg`` (4, N) in degrees.

    Joints 5-7 rest. A serial scalar loop with no allocation, callable from other numba code
    (the learner's decoder). No clipping: pass angles inside :data:`MOTOR_RANGES`.
    """
    n = angles_deg.shape[1]
    if angles_deg.shape[0] != N_MOTORS or out.shape[0] != n or out.shape[1] != 3:
        raise ValueError("fingertip_motors_nb: expected angles (4, N) and out (N, 3)")
    for p in range(n):
        v0 = _DISTAL[0]
        v1 = _DISTAL[1]
        v2 = _DISTAL[2]
        for i in range(N_MOTORS - 1, -1, -1):
            v0, v1, v2 = _apply_joint(i, angles_deg[i, p] * DEG, v0, v1, v2)
        out[p, 0] = v0
        out[p, 1] = v1
        out[p, 2] = v2


_TABLE_VECTOR = np.concatenate([OFFSETS.ravel(), AXES.ravel(), TIP_OFFSET, _DISTAL])


@njit(cache=True)
def _baked_table():
    return _TABLE_VECTOR.copy()


def _refresh_stale_kernels() -> bool:
    """Recompile the kernels if their disk cache holds an older joint table; True if it did."""
    if np.array_equal(_baked_table(), _TABLE_VECTOR):
        return False
    for kernel in (
        _baked_table,
        _apply_joint,
        _fingertip_row,
        fingertip_batch,
        fingertip_motors_nb,
    ):
        kernel.recompile()  # flushes the kernel's disk cache, compiles with today's table
    return True


_refresh_stale_kernels()


# --------------------------------------------------------------------------------------------
# The checked entry point
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class KinematicsResult:
    """Fingertips for a sequence of configurations, with what was clipped.

    ``angles`` are the angles actually used (clipped to the joint limits), with the same width
    as the input: 4 motors (joints 5-7 rest) or all 7 joints. ``clipped[n, j]`` says that angle
    ``j`` of row ``n`` was outside its limits; ``max_excess_deg`` is how far outside the worst
    one was (0 when nothing was clipped).
    """

    points: np.ndarray  # (N, 3), m
    angles: np.ndarray  # (N, 4) or (N, 7), deg, after clipping
    clipped: np.ndarray  # (N, 4) or (N, 7) bool
    n_clipped: int
    max_excess_deg: float

    @property
    def joint_names(self) -> tuple[str, ...]:
        return JOINT_NAMES[: self.angles.shape[1]]

    def clipped_joints(self) -> tuple[str, ...]:
        """Names of the joints clipped at least once."""
        return tuple(n for n, c in zip(self.joint_names, self.clipped.any(axis=0)) if c)

    def trajectory(self, dt: float = 0.3, name: str = ""):
        """The fingertip path as a :class:`~anmrehab.data.trajectory.Trajectory`."""
        return Trajectory(self.points, dt, name)


def _readonly(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a


def forward(angles_deg) -> KinematicsResult:
    """Fingertips for (N, 4) motor angles (joints 5-7 rest) or (N, 7) joint angles, in degrees.

    Angles outside the joint limits (:data:`~anmrehab.arm.joints.LIMITS_DEG`) are clipped to
    them, and the result reports it (``clipped``, ``n_clipped``, ``max_excess_deg``).
    """
    a = np.asarray(angles_deg, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] not in (N_MOTORS, N_JOINTS):
        hint = " (for one configuration pass angles[None, :])" if a.ndim == 1 else ""
        raise ShapeError(
            f"forward: expected angles of shape (N, 4) for motors 1-4 or (N, 7) for all "
            f"joints, in degrees; got shape {a.shape}{hint}"
        )
    bad = ~np.isfinite(a)
    if bad.any():
        row = int(np.argmax(bad.any(axis=1)))
        raise OptionError(f"forward: angles row {row} holds NaN or inf: {a[row].tolist()}")
    lim = LIMITS_DEG[: a.shape[1]]
    used = np.clip(a, lim[:, 0], lim[:, 1])
    excess = np.maximum(lim[:, 0] - a, a - lim[:, 1])
    clipped = excess > 0
    q = used if a.shape[1] == N_JOINTS else motors_to_joints(used)
    return KinematicsResult(
        points=_readonly(fingertip_batch(q)),
        angles=_readonly(used),
        clipped=_readonly(clipped),
        n_clipped=int(clipped.sum()),
        max_excess_deg=float(excess.max(initial=0.0)),
    )


# --------------------------------------------------------------------------------------------
# Workspace
# --------------------------------------------------------------------------------------------
#: Grid points per motor for the workspace search, then refined by local optimisation
#: from the best few nodes of each of the six extremes.
WORKSPACE_GRID = 25
WORKSPACE_STARTS = 2


@lru_cache(maxsize=1)
def _workspace_bounds() -> tuple[np.ndarray, np.ndarray]:
    axes = [np.linspace(lo, hi, WORKSPACE_GRID) for lo, hi in MOTOR_RANGES]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, N_MOTORS)
    pts = fingertip_batch(motors_to_joints(grid))
    lo, hi = pts.min(axis=0), pts.max(axis=0)

    # The grid misses extremes between its nodes: polish each of the 6 from its best nodes.
    buf = np.empty((1, 3))

    def tip(m):
        fingertip_motors_nb(np.ascontiguousarray(m, dtype=np.float64).reshape(N_MOTORS, 1), buf)
        return buf[0]

    bounds = [tuple(r) for r in MOTOR_RANGES]
    for d in range(3):
        for sign, target in ((1.0, lo), (-1.0, hi)):
            for start in np.argpartition(sign * pts[:, d], WORKSPACE_STARTS)[:WORKSPACE_STARTS]:
                res = minimize(
                    lambda m, d=d, sign=sign: sign * tip(m)[d],
                    grid[start],
                    method="L-BFGS-B",
                    bounds=bounds,
                    options={"ftol": 1e-15, "gtol": 1e-12, "maxiter": 1000},
                )
                value = tip(np.clip(res.x, MOTOR_RANGES[:, 0], MOTOR_RANGES[:, 1]))[d]
                target[d] = min(target[d], value) if sign > 0 else max(target[d], value)
    return _readonly(lo), _readonly(hi)


def workspace_bounds() -> tuple[np.ndarray, np.ndarray]:
    """The fingertip workspace box ``(lo (3,), hi (3,))``, m, over the motor working ranges.

    Joints 5-7 rest. Computed once per process: a 25⁴ grid over :data:`MOTOR_RANGES`, each of
    the six extremes then polished by bounded local optimisation from its 2 best nodes. The
    box is exact, not padded (its front face, x = 0.729 m, is the shoulder-to-fingertip
    distance). The ANM learner normalises Artificial World inputs with it (docs/model.md §4).
    """
    return _workspace_bounds()
