"""One stage made ready for the robot: angles inside the patient's range, retimed, checked.

For a stage's fingertip path (N points in the arm's frame, learned at one point every ``dt``):

1. **Inverse kinematics within the patient's range of motion less its margin** (the limits'
   ``rom_margin``, :attr:`Limits.inner_rom_deg`; :func:`solve_ik`), narrowed a further
   :data:`MARGINS_DEG` so that the spline between waypoints has room. The arm is redundant
   (five joints for a point), so a posture inside the range is often found where the
   unconstrained solution would leave it. A point that the arm reaches within its own joint
   limits but not within the range (closer than :data:`ALLOWED_MISS` of the accuracy
   tolerance, 5 mm by default) **refuses the stage**: the message names the joint the
   unconstrained posture needs outside the range, where, and by how much.
2. **Timing** (:mod:`anmrehab.plan.robot.timing`): a jerk-limited profile from rest to rest
   under the peak speed, acceleration and jerk of every joint: slowed down, never clipped in
   space.
3. **Checks on what would be exported**, every sample of the timed trajectory: each joint
   inside its range less the margin (the spline between waypoints included; a wider margin is
   tried when the spline overshoots, and last the shape-preserving path, :mod:`.timing`), its
   speed, acceleration and jerk inside the limits, the fingertip inside the workspace box.
   Any failure refuses the stage with the first place it happens.

Points the arm cannot reach at all (beyond its reach, whatever the range) are not a limit
violation: they are kept and flagged with their residual distance, as before.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from anmrehab.arm import joints
from anmrehab.arm.kinematics import fingertip_batch
from anmrehab.plan.request.limits import AXES, Limits
from anmrehab.plan.robot.ik import IK_JOINTS, IKResult, solve_ik
from anmrehab.plan.robot.timing import Retimed, RetimeError, retime

__all__ = ["MARGINS_DEG", "RobotStage", "Violation", "make_robot_stage"]

#: Margins (deg) inside the range of motion less its margin, tried for the waypoints, in order.
MARGINS_DEG = (0.5, 1.0, 2.0, 4.0)
#: The share of the accuracy tolerance a posture inside the range may miss the path by.
ALLOWED_MISS = 0.25
#: Retiming margins (fractions of the speed and acceleration limits) tried, in order.
RETIME_MARGINS = (0.97, 0.9, 0.8)
_N_IK = len(IK_JOINTS)
_TOL_DEG = 1e-6
_REL = 1e-6


@dataclass(frozen=True)
class Violation:
    """Why a stage was refused: what, which joint or axis, where, by how much."""

    kind: str  # "range_of_motion", "speed", "acceleration", "workspace", "retiming"
    what: str  # the joint or the axis
    t_s: float  # when (s): learned timing for waypoints, retimed timing for samples
    timing: str  # "learned" or "retimed"
    point: int | None  # 1-based waypoint, if the place is a waypoint
    value: float
    limit: float
    excess: float
    unit: str
    message: str

    def to_dict(self) -> dict:
        return dict(self.__dict__)


@dataclass
class RobotStage:
    """The robot's version of one stage; ``retimed`` is None when it was refused early."""

    ik: IKResult  # the angles used (within the range) or, when refused, the unconstrained ones
    ik_free: IKResult  # within the arm's joint limits only
    retimed: Retimed | None
    fingertip: np.ndarray | None  # (M, 3) the fingertip at each retimed sample, arm frame
    violations: list[Violation] = field(default_factory=list)
    margin_deg: float | None = None
    n_points: int = 0

    @property
    def accepted(self) -> bool:
        return not self.violations

    @property
    def refusal(self) -> str | None:
        """One line: the first violation, and how many more places fail."""
        if self.accepted:
            return None
        v = self.violations[0]
        more = len(self.violations) - 1
        return v.message + (f" ({more} more place{'s' * (more > 1)} fail)" if more else "")

    def check(self) -> dict:
        """The check result for plan.json."""
        r = self.retimed
        out = {
            "accepted": self.accepted,
            "refusal": self.refusal,
            "violations": [v.to_dict() for v in self.violations],
            "rom_margin_deg": self.margin_deg,
            "path": None if self.retimed is None else self.retimed.path.kind,
        }
        if r is not None:
            out |= {
                "original_duration_s": r.original_duration,
                "retimed_duration_s": r.duration,
                "peak_speed_deg_s": dict(zip(joints.JOINT_NAMES, r.peak_speed.tolist())),
                "peak_acceleration_deg_s2": dict(
                    zip(joints.JOINT_NAMES, r.peak_acceleration.tolist())
                ),
                "peak_jerk_deg_s3": dict(zip(joints.JOINT_NAMES, r.peak_jerk.tolist())),
                "time_at_95pct_of_limit": dict(
                    zip(("speed", "acceleration", "jerk"), r.at_limit.tolist())
                ),
                "timing": "jerk-limited rest-to-rest profile (ruckig)",
            }
        return out


def _fmt_range(lo: float, hi: float) -> str:
    return f"{lo:g}° to {hi:g}°"


def _dist(m: float) -> str:
    """A distance for people: cm, or mm below 1 cm."""
    return f"{100 * m:.1f} cm" if abs(m) >= 0.01 else f"{1000 * m:.1f} mm"


def _rom_violations(free: IKResult, rom: IKResult, limits: Limits, dt: float) -> list[Violation]:
    """Points reached within the arm's limits but not within the patient's range."""
    out = []
    bad = np.flatnonzero((rom.residual > free.residual + _allowed(limits)) & free.reachable)
    lim = limits.inner_rom_deg
    n = free.angles.shape[0]
    for k in bad:
        q = free.angles[k]
        excess = np.maximum(lim[:, 0] - q, q - lim[:, 1])
        j = int(np.argmax(excess[:_N_IK]))
        miss = float(rom.residual[k])
        where = f"at point {k + 1} of {n} (t = {k * dt:.2f} s as learned)"
        if excess[j] > 0:
            name = joints.JOINT_NAMES[j]
            msg = (
                f"range of motion: {where} the {name} would need {q[j]:.1f}°, "
                f"{excess[j]:.1f}° beyond {_fmt_range(*lim[j])}, the patient's range "
                f"{_fmt_range(*limits.rom_deg[j])} less its {limits.rom_margin_deg:g}° margin; "
                f"within it the fingertip misses the path by {_dist(miss)}"
            )
            what, value, limit, exc = (
                name,
                float(q[j]),
                float(lim[j][int(q[j] > lim[j][1])]),
                (float(excess[j])),
            )
        else:
            msg = (
                f"range of motion: {where} no posture inside the patient's ranges reaches the "
                f"path; the fingertip misses it by {_dist(miss)}"
            )
            what, value, limit, exc = "posture", miss, 0.0, miss
        out.append(
            Violation(
                "range_of_motion",
                what,
                k * dt,
                "learned",
                int(k + 1),
                value,
                limit,
                exc,
                "deg" if what != "posture" else "m",
                msg,
            )
        )
    return sorted(out, key=lambda v: -v.excess)  # the worst first


def _nearest_point(r: Retimed, t: float) -> int:
    return int(np.argmin(np.abs(r.waypoint_times - t))) + 1


def _sample_violations(r: Retimed, tip: np.ndarray, limits: Limits) -> list[Violation]:
    """The worst sample of each kind (range, speed, acceleration, workspace) that fails."""
    out = []
    n = r.original_times.size
    checks = (
        ("range_of_motion", r.positions, limits.inner_rom_deg, "deg", "°"),
        ("speed", r.velocities, None, "deg/s", "°/s"),
        ("acceleration", r.accelerations, None, "deg/s^2", "°/s²"),
        ("jerk", r.jerks, None, "deg/s^3", "°/s³"),
    )
    caps = {"speed": limits.max_speed, "acceleration": limits.max_acceleration,
            "jerk": limits.max_jerk}  # fmt: skip
    for kind, arr, rom, unit, sym in checks:
        if rom is not None:
            exc = np.maximum(rom[:, 0] - arr, arr - rom[:, 1])
            tol = _TOL_DEG
        else:
            cap = caps[kind]
            exc = np.abs(arr) - cap
            tol = _REL * cap
        if not np.any(exc > tol):
            continue
        m, j = np.unravel_index(int(np.argmax(exc - tol)), exc.shape)
        name = joints.JOINT_NAMES[j]
        t = float(r.times[m])
        near = _nearest_point(r, t)
        if rom is not None:
            limit = float(rom[j][int(arr[m, j] > rom[j][1])])
            msg = (
                f"range of motion: at t = {t:.2f} s (retimed, near point {near} of {n}) the "
                f"{name} reaches {arr[m, j]:.2f}° between waypoints, {exc[m, j]:.2f}° beyond "
                f"{_fmt_range(*rom[j])}, the patient's range {_fmt_range(*limits.rom_deg[j])} "
                f"less its {limits.rom_margin_deg:g}° margin"
            )
        else:
            limit = float(cap[j])
            msg = (
                f"{kind}: at t = {t:.2f} s (retimed, near point {near} of {n}) the {name} "
                f"moves at {abs(arr[m, j]):.1f} {sym}, {exc[m, j]:.2f} {sym} over its limit "
                f"{limit:g} {sym}"
            )
        out.append(
            Violation(
                kind, name, t, "retimed", None, float(arr[m, j]), limit, float(exc[m, j]), unit, msg
            )
        )
    lo, hi = limits.workspace
    exc = np.maximum(lo - tip, tip - hi)
    if np.any(exc > 1e-9):
        m, k = np.unravel_index(int(np.argmax(exc)), exc.shape)
        t = float(r.times[m])
        side = "upper" if tip[m, k] > hi[k] else "lower"
        limit = float(hi[k] if side == "upper" else lo[k])
        msg = (
            f"workspace: at t = {t:.2f} s (retimed, near point {_nearest_point(r, t)} of {n}) "
            f"the fingertip is at {AXES[k]} = {tip[m, k]:.3f} m, {_dist(exc[m, k])} "
            f"beyond the workspace's {side} {AXES[k]} = {limit:g} m"
        )
        out.append(
            Violation(
                "workspace",
                AXES[k],
                t,
                "retimed",
                None,
                float(tip[m, k]),
                limit,
                float(exc[m, k]),
                "m",
                msg,
            )
        )
    return out


def _allowed(limits: Limits) -> float:
    """How far (m) a posture inside the range may leave the path before the stage is refused:
    a quarter of the accuracy tolerance [default], a miss the path error check still sees."""
    return ALLOWED_MISS * limits.tolerance_cm / 100


def _narrowed(limits: Limits, margin: float) -> np.ndarray:
    rom = limits.inner_rom_deg[:_N_IK].copy()
    mid = rom.mean(axis=1)
    rom[:, 0] = np.minimum(rom[:, 0] + margin, mid)
    rom[:, 1] = np.maximum(rom[:, 1] - margin, mid)
    return rom


def _rest_violations(limits: Limits) -> list[Violation]:
    """Joints the plan holds at rest (wrist, fingers) whose rest lies outside the range."""
    out = []
    for j in range(_N_IK, joints.N_JOINTS):
        lo, hi = limits.rom_deg[j]
        rest = float(joints.REST_DEG[j])
        if not lo <= rest <= hi:
            name = joints.JOINT_NAMES[j]
            exc = max(lo - rest, rest - hi)
            out.append(
                Violation(
                    "range_of_motion",
                    name,
                    0.0,
                    "learned",
                    1,
                    rest,
                    lo if rest < lo else hi,
                    exc,
                    "deg",
                    f"range of motion: the {name} is held at its rest {rest:g}°, {exc:g}° "
                    f"outside the patient's range {_fmt_range(lo, hi)}",
                )
            )
    return out


def make_robot_stage(
    points,
    dt: float,
    limits: Limits,
    *,
    q0=None,
    tol: float = 1e-5,
    sample_period: float = 0.02,
) -> RobotStage:
    """The robot's version of the stage whose fingertip path is ``points`` (N, 3), arm frame,
    learned at one point every ``dt`` s (module doc). ``q0`` (5,) seeds the first IK point."""
    pts = np.asarray(points, dtype=np.float64)
    free = solve_ik(pts, tol=tol, q0=q0)
    n = pts.shape[0]
    rest = _rest_violations(limits)
    if rest:
        return RobotStage(free, free, None, None, rest, None, n)
    # 1. the unconstrained posture may already lie inside the range (with the first margin)
    inside = _narrowed(limits, MARGINS_DEG[0])
    q5 = free.angles[:, :_N_IK]
    if np.all((q5 >= inside[:, 0] - 1e-9) & (q5 <= inside[:, 1] + 1e-9)):
        stage = _retimed_stage(free, free, limits, dt, MARGINS_DEG[0], sample_period, n)
        if stage.accepted or not any(v.kind == "range_of_motion" for v in stage.violations):
            return stage
    # 2. can the range reach every point the arm reaches? If not, refuse
    allowed = max(tol, _allowed(limits))
    rom_ik = solve_ik(pts, tol=allowed, q0=q0, limits_deg=limits.inner_rom_deg[:_N_IK])
    bad = _rom_violations(free, rom_ik, limits, dt)
    if bad:
        return RobotStage(free, free, None, None, bad, None, n)
    # 3. postures inside the range, with growing margins while the spline overshoots it
    last = None
    for margin in MARGINS_DEG:
        ik = solve_ik(pts, tol=allowed, q0=q0, limits_deg=_narrowed(limits, margin))
        if np.any((ik.residual > free.residual + allowed) & free.reachable):
            break  # this margin is too wide for the path
        last = _retimed_stage(ik, free, limits, dt, margin, sample_period, n)
        if last.accepted or not any(v.kind == "range_of_motion" for v in last.violations):
            return last
    if last is None:
        last = _retimed_stage(rom_ik, free, limits, dt, 0.0, sample_period, n)
    # 4. the spline still overshoots: the shape-preserving path through the same waypoints
    if any(v.kind == "range_of_motion" for v in last.violations) and last.margin_deg is not None:
        pchip = _retimed_stage(
            last.ik, free, limits, dt, last.margin_deg, sample_period, n, "pchip"
        )
        if pchip.retimed is not None:
            return pchip
    return last


def _retimed_stage(ik, free, limits, dt, margin, sample_period, n, path="spline") -> RobotStage:
    """Retime ``ik``'s angles and check the samples; a tighter retiming margin is tried when
    discretisation lets a speed or an acceleration past its limit."""
    stage = None
    for rm in RETIME_MARGINS:
        try:
            r = retime(
                ik.angles,
                dt,
                limits.max_speed,
                limits.max_acceleration,
                limits.max_jerk,
                sample_period=sample_period,
                margin=rm,
                path=path,
            )
        except RetimeError as exc:
            v = Violation(
                "retiming", "path", 0.0, "learned", None, 0.0, 0.0, 0.0, "", f"retiming: {exc}"
            )
            return RobotStage(ik, free, None, None, [v], margin, n)
        tip = fingertip_batch(np.ascontiguousarray(r.positions))
        stage = RobotStage(ik, free, r, tip, _sample_violations(r, tip, limits), margin, n)
        if not any(v.kind in ("speed", "acceleration", "jerk") for v in stage.violations):
            break
    return stage
