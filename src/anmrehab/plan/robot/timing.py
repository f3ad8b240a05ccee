"""Timing a stage's joint path smoothly: jerk-limited time scaling, never changing the path.

A stage's joint angles are N waypoints ``q_k`` at the learned timing ``t_k = k·dt``. The
**path** is the C² cubic spline through them, parameterised by that original time ``s``
(``scipy.interpolate.CubicSpline``, not-a-knot): it passes through every waypoint and has a
continuous second derivative. The timed trajectory is ``q(s(τ))`` for a new clock τ, where
``s(τ)`` is one **jerk-limited rest-to-rest profile** computed by ``ruckig`` (Berscheid &
Kröger, RSS 2021): ``s`` goes from the first waypoint to the last with ``ṡ``, ``s̈`` and
``s⃛`` bounded and ``ṡ = s̈ = 0`` at both ends. By the chain rule

    q̇ = q′ ṡ,   q̈ = q″ ṡ² + q′ s̈,   q⃛ = q‴ ṡ³ + 3 q″ ṡ s̈ + q′ s⃛,

so bounds on ``|ṡ|, |s̈|, |s⃛|`` chosen from the path's largest ``|q′|, |q″|, |q‴|`` keep every
joint under its speed, acceleration and jerk limits (planned at ``margin`` of them, checked at
100 %), and ``ṡ ≤ 1``: never faster than the learned timing; of the bounds that do, those that
give the shortest profile are taken (a grid of ṡ and s̈ bounds, each with the largest s⃛ bound
it allows), and the profile is then played as much faster as its measured peaks allow (c times
faster: c, c², c³ times the speeds, accelerations and jerks). Every stage therefore starts and
ends at rest with zero acceleration, its acceleration is continuous (q″ is continuous and s̈
is), and its jerk is bounded. The bounds are global (one speed of progress along the whole path,
limited by its hardest part): slower than a time-optimal profile, and smooth, the
minimum-jerk-like motion a rehabilitation robot should move a patient's arm with.

A cubic spline can overshoot its waypoints where the path turns sharply, and so leave the
patient's range between two waypoints inside it. ``path="pchip"`` then follows the
shape-preserving interpolant (``scipy.interpolate.PchipInterpolator``: between two waypoints
each joint stays between their two values) through the same waypoints, made C² by a cubic
spline through it sampled :data:`PCHIP_DENSITY` times a segment (its overshoot is that of a
spline over points 1/8 of a segment apart: a small fraction of the original's).

Why ``ruckig`` and not ``toppra``: TOPP-RA is time-optimal, which makes the profile
bang-bang (a joint at its acceleration limit for much of a stage, jumps in acceleration at
every switch); ruckig's open-source edition has no intermediate waypoints, so it times the
one path coordinate ``s`` rather than the joints (docs/plan.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from ruckig import InputParameter, Result, Ruckig, Trajectory
from scipy.interpolate import CubicSpline, PchipInterpolator

from anmrehab.errors import AnmRehabError, OptionError

__all__ = ["PATHS", "JointPath", "RetimeError", "Retimed", "retime"]

#: The interpolants a path can use through its waypoints (module doc).
PATHS = ("spline", "pchip")
#: The limits are planned at this fraction, and checked at 100 %.
MARGIN = 0.97
#: Samples a segment of the shape-preserving path is made C² through.
PCHIP_DENSITY = 8
#: Points a segment the path's derivative bounds are taken over.
BOUND_DENSITY = 40
#: Time step of the dense evaluation behind the peaks and the time at the limits, s.
FINE_STEP = 0.002
#: A limit counts as reached at this fraction of it.
AT_LIMIT = 0.95


class RetimeError(AnmRehabError):
    """No jerk-limited profile was found (a path the limits cannot follow at any speed)."""


class JointPath:
    """The C² interpolant through the waypoints (``kind``: the cubic spline, or the
    shape-preserving path made C², module doc), in original time ``s``."""

    def __init__(self, s: np.ndarray, q: np.ndarray, kind: str = "spline"):
        if kind not in PATHS:
            raise OptionError(f"retime: path must be one of {', '.join(PATHS)}, got {kind!r}")
        self.s = np.asarray(s, dtype=np.float64)
        self.kind = kind
        q = np.asarray(q, dtype=np.float64)
        if kind == "spline":
            self.spline = CubicSpline(self.s, q, bc_type="not-a-knot")
        else:
            dense = np.linspace(self.s[0], self.s[-1], PCHIP_DENSITY * (self.s.size - 1) + 1)
            shape = PchipInterpolator(self.s, q, axis=0)(dense)
            self.spline = CubicSpline(dense, shape, bc_type="not-a-knot")

    def joints(self, s, order: int = 0) -> np.ndarray:
        """The joint angles (or their s-derivatives) at path positions ``s``."""
        x = np.clip(np.asarray(s, dtype=np.float64), self.s[0], self.s[-1])
        return self.spline(x, order)

    def bounds(self) -> np.ndarray:
        """(3, J) the largest |q′|, |q″|, |q‴| of each joint along the path."""
        x = np.linspace(self.s[0], self.s[-1], BOUND_DENSITY * (self.s.size - 1) + 1)
        return np.stack([np.abs(self.spline(x, k)).max(axis=0) for k in (1, 2, 3)])


@dataclass(frozen=True, eq=False)
class Retimed:
    """A timed stage: samples every ``sample_period`` s (the last at ``duration``)."""

    times: np.ndarray  # (M,) s
    positions: np.ndarray  # (M, J) deg
    velocities: np.ndarray  # (M, J) deg/s
    accelerations: np.ndarray  # (M, J) deg/s²
    jerks: np.ndarray  # (M, J) deg/s³
    waypoint_times: np.ndarray  # (N,) s: when the timed stage passes each waypoint
    original_times: np.ndarray  # (N,) s: the learned timing of the waypoints
    path: JointPath
    trajectory: object  # ruckig's profile of s(τ)
    sample_period: float
    margin: float
    limits: np.ndarray  # (3, J) the speed, acceleration and jerk limits it was timed under
    peaks: np.ndarray  # (3, J) the largest |q̇|, |q̈|, |q⃛| over a 2 ms grid
    at_limit: np.ndarray  # (3,) share of time some joint is at ≥ 95 % of that limit

    def at(self, taus, order: int = 0) -> np.ndarray:
        """The joint angles (order 0, deg), speeds (1, deg/s), accelerations (2) or jerks (3)
        of the timed trajectory at times ``taus`` (s, clipped to [0, duration])."""
        t = np.clip(np.atleast_1d(np.asarray(taus, dtype=np.float64)), 0.0, self.duration)
        return _joint_state(self.path, _profile(self.trajectory, t))[order]

    @property
    def duration(self) -> float:
        return float(self.times[-1])

    @property
    def original_duration(self) -> float:
        return float(self.original_times[-1] - self.original_times[0])

    @property
    def peak_speed(self) -> np.ndarray:
        """(J,) the largest |velocity| of each joint, deg/s."""
        return self.peaks[0]

    @property
    def peak_acceleration(self) -> np.ndarray:
        return self.peaks[1]

    @property
    def peak_jerk(self) -> np.ndarray:
        """(J,) the largest |jerk| of each joint, deg/s³."""
        return self.peaks[2]


def _profile(traj: Trajectory, t: np.ndarray) -> np.ndarray:
    """(4, M) s, ṡ, s̈ and s⃛ of ruckig's profile at times ``t``."""
    out = np.empty((4, t.size))
    for i, ti in enumerate(t):
        p, v, a = traj.at_time(float(ti))
        out[:3, i] = p[0], v[0], a[0]
    # the jerk is piecewise constant: from the acceleration's slope just after each time
    h = 1e-6
    ahead = np.array([traj.at_time(float(min(ti + h, traj.duration)))[2][0] for ti in t])
    back = np.array([traj.at_time(float(max(ti - h, 0.0)))[2][0] for ti in t])
    span = np.minimum(t + h, traj.duration) - np.maximum(t - h, 0.0)
    out[3] = (ahead - back) / np.maximum(span, 1e-12)
    return out


def _joint_state(path: JointPath, sp: np.ndarray) -> tuple[np.ndarray, ...]:
    s, sd, sdd, sddd = sp
    d1, d2, d3 = (path.joints(s, k) for k in (1, 2, 3))
    q = path.joints(s)
    v = d1 * sd[:, None]
    a = d2 * (sd**2)[:, None] + d1 * sdd[:, None]
    j = d3 * (sd**3)[:, None] + 3 * d2 * (sd * sdd)[:, None] + d1 * sddd[:, None]
    return q, v, a, j


def _scaling(bounds: np.ndarray, lim: np.ndarray, S: float) -> tuple[float, float, float]:
    """Bounds on ṡ, s̈, s⃛ that keep every joint within ``lim`` (3, J) (module doc), chosen
    among a grid of ṡ and s̈ bounds as those whose profile over ``S`` is the shortest."""
    d1, d2, d3 = np.maximum(bounds, 1e-12)
    v, a, j = lim
    v_top = min(1.0, float(np.min(v / d1)))
    best = None
    for V in v_top * np.geomspace(1.0, 1e-3, 60):
        a_top = float(np.min((a - d2 * V**2) / d1))
        if a_top <= 0:
            continue
        for A in a_top * np.geomspace(1.0, 1e-2, 12):
            J = float(np.min((j - d3 * V**3 - 3 * d2 * V * A) / d1))
            if J <= 0:
                continue
            T = float(_solve(S, V, A, J).duration)
            if best is None or T < best[0]:
                best = (T, V, A, J)
    if best is None:
        raise RetimeError("no jerk-limited profile keeps this path within the limits")
    return best[1:]


def _headroom(jp: JointPath, traj: Trajectory, lim: np.ndarray, V: float) -> float:
    """How many times faster the profile may be played and stay within ``lim``, and ṡ ≤ 1."""
    t = np.linspace(0.0, float(traj.duration), max(2, int(traj.duration / FINE_STEP) + 1))
    _, v, a, j = _joint_state(jp, _profile(traj, t))
    c = 1.0 / V
    for k, x in enumerate((v, a, j), start=1):
        peak = np.abs(x).max(axis=0)
        ok = peak > 1e-12
        if np.any(ok):
            c = min(c, float(np.min((lim[k - 1][ok] / peak[ok]) ** (1.0 / k))))
    return 0.999 * c


def _solve(S: float, V: float, A: float, J: float) -> Trajectory:
    inp = InputParameter(1)
    inp.current_position, inp.current_velocity, inp.current_acceleration = [0.0], [0.0], [0.0]
    inp.target_position, inp.target_velocity, inp.target_acceleration = [S], [0.0], [0.0]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [V], [A], [J]
    traj = Trajectory(1)
    if Ruckig(1).calculate(inp, traj) != Result.Working:
        raise RetimeError("ruckig found no jerk-limited profile for the path")
    return traj


def retime(
    waypoints_deg,
    dt: float,
    max_speed,
    max_acceleration,
    max_jerk,
    *,
    sample_period: float = 0.02,
    margin: float = MARGIN,
    path: str = "spline",
) -> Retimed:
    """Time the path through ``waypoints_deg`` (N, J), learned at one point every ``dt`` s,
    so that no joint exceeds ``max_speed`` (J,) deg/s, ``max_acceleration`` deg/s² or
    ``max_jerk`` deg/s³, from rest to rest (module doc). Raises :class:`RetimeError` if no
    profile fits."""
    q = np.asarray(waypoints_deg, dtype=np.float64)
    if q.ndim != 2 or q.shape[0] < 2 or not np.all(np.isfinite(q)):
        raise OptionError(f"retime: waypoints must be a finite (N ≥ 2, J) array, got {q.shape}")
    lim = np.stack(
        [np.broadcast_to(np.asarray(x, dtype=np.float64), q.shape[1:])
         for x in (max_speed, max_acceleration, max_jerk)]
    )  # fmt: skip
    if not np.all(lim > 0):
        raise OptionError("retime: speed, acceleration and jerk limits must be > 0")
    if not (dt > 0 and sample_period > 0 and 0 < margin <= 1):
        raise OptionError("retime: dt, sample_period > 0 and 0 < margin ≤ 1")
    s = np.arange(q.shape[0]) * float(dt)
    jp = JointPath(s, q, path)
    V, A, J = _scaling(jp.bounds(), lim * margin, float(s[-1]))
    traj = _solve(float(s[-1]), V, A, J)
    # the bounds hold everywhere, so they are loose where the path is easy: the same profile
    # played c times faster has c, c², c³ times the joint speeds, accelerations and jerks
    # (exactly), so it is compressed as far as the measured peaks allow
    c = _headroom(jp, traj, lim * margin, V)
    if c > 1.0 + 1e-6:
        V, A, J = V * c, A * c**2, J * c**3
        traj = _solve(float(s[-1]), V, A, J)
    T = float(traj.duration)
    ts = np.arange(0.0, T, sample_period)
    ts = np.append(ts[ts < T - 1e-9], T)
    sp = _profile(traj, ts)
    pos, vel, acc, jerk = _joint_state(jp, sp)
    pos[0], pos[-1] = q[0], q[-1]
    vel[0] = vel[-1] = acc[0] = acc[-1] = 0.0
    fine_t = np.linspace(0.0, T, max(2, int(np.ceil(T / FINE_STEP)) + 1))
    fine = _profile(traj, fine_t)
    _, fv, fa, fj = _joint_state(jp, fine)
    peaks = np.stack([np.abs(x).max(axis=0) for x in (fv, fa, fj)])
    at_limit = np.array(
        [float(np.mean(np.any(np.abs(x) >= AT_LIMIT * lim[k], axis=1)))
         for k, x in enumerate((fv, fa, fj))]
    )  # fmt: skip
    wt = np.interp(s, np.maximum.accumulate(fine[0]), fine_t)
    wt[0], wt[-1] = 0.0, T
    return Retimed(
        times=ts, positions=pos, velocities=vel, accelerations=acc, jerks=jerk,
        waypoint_times=wt, original_times=s, path=jp, trajectory=traj,
        sample_period=float(sample_period), margin=float(margin), limits=lim, peaks=peaks,
        at_limit=at_limit,
    )  # fmt: skip
