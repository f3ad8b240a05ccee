"""What a made plan holds: its settings and, per stage, what was learned, the robot's version
of it and its replay (docs/plan.md).

A :class:`PlanStage` joins a learned stage (:class:`~anmrehab.rehab.progressive.StageResult`)
to its :class:`~anmrehab.plan.robot.stage.RobotStage` (angles within the range, retimed,
checked) and its MuJoCo replay; a :class:`Plan` is the list of them with its source and
settings. :func:`~anmrehab.plan.make.make_plan` makes one; the writers read it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from anmrehab.arm import joints
from anmrehab.baselines import Budget
from anmrehab.metrics import dtw, improvement_rate
from anmrehab.plan.request.limits import Limits
from anmrehab.plan.request.settings import PlanRequest
from anmrehab.plan.robot.ik import IKResult
from anmrehab.plan.robot.replay import ReplayResult
from anmrehab.plan.robot.stage import RobotStage
from anmrehab.plan.source.model import PlanSource
from anmrehab.rehab.progressive import StageResult

__all__ = ["Plan", "PlanStage", "stage_facts"]


@dataclass
class PlanStage:
    """One stage of the plan: what was learned, the robot's version of it, and its replay."""

    name: str
    weight: float
    dt: float  # s between points, as learned
    result: StageResult
    shoulder: np.ndarray  # (N, 3) the stage's shoulder track (camera space)
    robot: RobotStage  # angles within the range, retimed, checked
    replay: ReplayResult | None = None  # None when the stage was refused
    target_arm: np.ndarray | None = None  # (N, 3) the stage's target in the arm's frame
    gravity: ReplayResult | None = None  # the replay under gravity, compensated + PD

    @property
    def ik(self) -> IKResult:
        """The joint angles of the learned points (targets: the learned trajectory in the
        arm's frame)."""
        return self.robot.ik

    @property
    def accepted(self) -> bool:
        return self.robot.accepted

    @property
    def times(self) -> np.ndarray:
        """When each learned point is reached: the retimed clock, or the learned one for a
        refused stage."""
        if self.robot.retimed is not None:
            return self.robot.retimed.waypoint_times
        return self.learned_times

    @property
    def learned_times(self) -> np.ndarray:
        return np.arange(self.result.learned.shape[0]) * self.dt

    @property
    def extent_cm(self) -> float:
        """The stage target's extent: the largest distance between two of its points, cm."""
        t = self.result.target
        return float(100 * np.linalg.norm(t[:, None, :] - t[None, :, :], axis=2).max())

    @property
    def path_error_cm(self) -> np.ndarray:
        """(N,) distance between the learned path and the stage's target, point by point, cm
        (the data's frame)."""
        return 100 * np.linalg.norm(self.result.learned - self.result.target, axis=1)


@dataclass
class Plan:
    """A made plan: the request it answers, its source, the warm start, and its stages.
    :attr:`facts` is the one record per stage that every view and file renders."""

    request: PlanRequest
    source: PlanSource
    warm: dict | None  # the warm-start run: learner, unit, spent, first, final, best_constant
    stages: list[PlanStage]
    stage_budget: Budget
    wall_time_s: float
    settings: dict = field(default_factory=dict)  # what the caller adds: scale, data
    timings: dict = field(default_factory=dict)  # s, by step: learn, robot, replay, …
    #: Where the plan came from (:class:`anmrehab.provenance.Provenance`), set when written.
    provenance: object | None = None

    @property
    def learner(self) -> str:
        return self.request.learner

    @property
    def record(self):
        return self.request.record

    @property
    def unit(self) -> str:
        """What the learner's budget is counted in: ``"cycles"`` or ``"evaluations"``."""
        return self.record.unit

    @property
    def limits(self) -> Limits:
        return self.request.limits

    @property
    def k(self) -> int:
        return self.request.k

    @property
    def seed(self) -> int:
        return self.request.seed

    @property
    def params(self):
        return self.request.params

    @property
    def stage_input(self) -> str:
        return self.request.stage_input

    @property
    def stop(self):
        """The stop rule each stage learned until, or None for a fixed budget."""
        return self.stage_budget.stop

    @property
    def stage_evals(self) -> int | None:
        """Each stage's fixed budget of fitness evaluations, or None under a stop rule."""
        return self.stage_budget.evaluations

    @property
    def total_cycles(self) -> int | None:
        """Cycles of the warm start and every stage, for a learner counted in cycles."""
        if self.unit != "cycles":
            return None
        return sum(ps.result.cycles for ps in self.stages) + (self.warm or {}).get("spent", 0)

    @property
    def refused(self) -> list[PlanStage]:
        return [ps for ps in self.stages if not ps.accepted]

    @property
    def within_tolerance(self) -> int:
        """How many stages' mean path error is within the tolerance."""
        return sum(r["within_tolerance"] for r in self.facts)

    @cached_property
    def facts(self) -> list[dict]:
        """One dict per stage, computed once: what it learned, how close, how it was made
        safe, its replay (:func:`stage_facts`)."""
        return stage_facts(self)


def _peak(values: np.ndarray) -> tuple[float, str]:
    j = int(np.argmax(values))
    return float(values[j]), joints.JOINT_NAMES[j]


def stage_facts(plan: Plan) -> list[dict]:
    """One dict per stage: what it learned, how close, how it was made safe, its replay."""
    out = []
    normal = plan.source.healthy_normal.points
    per_cycle = plan.record.evals_per_cycle
    cycles = plan.unit == "cycles"
    for j, ps in enumerate(plan.stages, start=1):
        st, rb, rp = ps.result, ps.robot, ps.replay
        err = ps.path_error_cm
        extent = ps.extent_cm
        within = bool(err.mean() <= plan.limits.tolerance_cm)
        row = {
            "stage": j,
            "target": ps.name,
            "weight": ps.weight,
            "input": st.input_name,
            "learner": plan.learner,
            "start_cycle": st.start_cycle if cycles else None,
            "cycles": st.cycles if cycles else None,
            "evaluations": st.cycles * per_cycle(plan.params) if cycles else st.cycles,
            "stopped": st.stopped,
            "carry_over_dtw": st.carry_over,
            "first_dtw": st.first,
            "final_dtw": st.final,
            "improvement_rate_pct": improvement_rate(st.first, st.final)
            if st.first > 0
            else math.nan,
            "best_constant_dtw": st.best_constant,
            "dtw_to_normal": float(dtw(st.learned, normal)),
            "path_error_mean_cm": float(err.mean()),
            "path_error_max_cm": float(err.max()),
            "extent_cm": extent,
            "path_error_mean_pct": 100 * float(err.mean()) / extent if extent > 0 else math.nan,
            "path_error_max_pct": 100 * float(err.max()) / extent if extent > 0 else math.nan,
            "tolerance_cm": plan.limits.tolerance_cm,
            "within_tolerance": within,
            "status": "refused" if not rb.accepted else ("passed" if within else "review"),
            "dt_s": ps.dt,
            "learned_duration_s": ps.dt * (st.learned.shape[0] - 1),
            "wall_time_s": st.wall_time_s,
            "points": int(st.learned.shape[0]),
            "unreachable_points": ps.ik.n_unreachable,
            "ik_residual_max_m": ps.ik.max_residual,
            "accepted": rb.accepted,
            "refusal": rb.refusal,
            "retimed_duration_s": None,
            "peak_speed_deg_s": None,
            "peak_speed_joint": None,
            "peak_acceleration_deg_s2": None,
            "peak_acceleration_joint": None,
            "peak_jerk_deg_s3": None,
            "peak_jerk_joint": None,
            "time_at_speed_limit_pct": None,
            "time_at_acceleration_limit_pct": None,
            "time_at_jerk_limit_pct": None,
            "replay_error_mean_cm": None,
            "replay_error_max_cm": None,
            "replay_peak_speed_deg_s": None,
            "gravity_replay_error_mean_cm": None,
            "gravity_replay_error_max_cm": None,
        }
        if rb.retimed is not None and rb.accepted:
            r = rb.retimed
            row["retimed_duration_s"] = r.duration
            row["peak_speed_deg_s"], row["peak_speed_joint"] = _peak(r.peak_speed)
            pa, pj = _peak(r.peak_acceleration)
            row["peak_acceleration_deg_s2"], row["peak_acceleration_joint"] = pa, pj
            row["peak_jerk_deg_s3"], row["peak_jerk_joint"] = _peak(r.peak_jerk)
            for kind, share in zip(("speed", "acceleration", "jerk"), r.at_limit):
                row[f"time_at_{kind}_limit_pct"] = 100 * float(share)
        if rp is not None:
            row["replay_error_mean_cm"] = rp.mean_error_cm
            row["replay_error_max_cm"] = rp.max_error_cm
            row["replay_peak_speed_deg_s"] = float(rp.peak_speed.max())
        if ps.gravity is not None:
            row["gravity_replay_error_mean_cm"] = ps.gravity.mean_error_cm
            row["gravity_replay_error_max_cm"] = ps.gravity.max_error_cm
        out.append(row)
    return out


_MOVEMENT_WORDS = {
    "Fwr_Bck": "reach forward and back",
    "Sd2Sd_Bck": "reach from side to side and back",
}
_SIDE_WORDS = {"L": "left", "R": "right"}


def _stage_list(rows: list[dict]) -> str:
    """``Stage 1`` or ``Stages 2, 3 and 4``."""
    n = [str(r["stage"]) for r in rows]
    return f"Stage {n[0]}" if len(n) == 1 else f"Stages {', '.join(n[:-1])} and {n[-1]}"


def plan_words(plan: Plan) -> dict:
    """The plan in plain words, for the top of plan.md and plan.html and the console: what
    the patient will do, the stages and their durations, how accurate they are, which need
    review, and what the replays assume. Every view shows these sentences as they are."""
    src, rows = plan.source, plan.facts
    side = _SIDE_WORDS.get(src.side, src.side)
    extent = float(
        100 * np.ptp(src.healthy_normal.points, axis=0).max()
        if src.healthy_normal.points.size
        else 0.0
    )
    what = _MOVEMENT_WORDS.get(src.movement, "make the recorded movement")
    movement = (
        f"{src.patient} will {what} with the {side} arm, about {extent:.0f} cm at its widest, "
        f"guided by the robot through {len(rows)} stages: from {src.patient}'s own movement "
        f"towards {src.healthy}'s normal movement, each a little closer to it."
    )
    durations = "; ".join(
        f"stage {r['stage']} ({r['target']}) "
        + (
            f"{r['retimed_duration_s']:.1f} s"
            if r["retimed_duration_s"] is not None
            else "refused, not exported"
        )
        for r in rows
    )
    stages = (
        f"Stages: {durations}. Each exported stage starts and ends at rest and moves smoothly "
        f"(speed, acceleration and jerk limited), keeping {plan.limits.rom_margin_deg:g}° "
        f"inside the patient's range of motion."
    )
    tol = plan.limits.tolerance_cm
    within = [r for r in rows if r["within_tolerance"]]
    accuracy = (
        f"Accuracy: {len(within)} of {len(rows)} stages are within the {tol:g} cm tolerance "
        f"(mean distance between the learned path and the stage's target): "
        + "; ".join(
            f"stage {r['stage']} {r['path_error_mean_cm']:.1f} cm "
            f"({r['path_error_mean_pct']:.0f} % of its {r['extent_cm']:.0f} cm extent)"
            for r in rows
        )
        + "."
    )
    review = [r for r in rows if r["status"] == "review"]
    refused = [r for r in rows if r["status"] == "refused"]
    verdict = []
    if review:
        verdict.append(
            f"{_stage_list(review)} {'is' if len(review) == 1 else 'are'} further from "
            f"{'its' if len(review) == 1 else 'their'} target than the tolerance and "
            f"{'needs' if len(review) == 1 else 'need'} review by a therapist before use."
        )
    if refused:
        verdict.append(
            f"{_stage_list(refused)} {'was' if len(refused) == 1 else 'were'} refused by the "
            f"safety checks; nothing is exported for {'it' if len(refused) == 1 else 'them'}."
        )
    if not review and not refused:
        verdict.append("Every stage passed the safety checks and is within the tolerance.")
    mirror = (
        f"The robot model is a right arm: this {side}-arm plan is played on it mirrored "
        f"(left and right swapped); the patient's {side} arm makes the same movement."
        if src.frame.mirrored
        else "The robot model is a right arm, the same side as the patient's."
    )
    ideal = [r["replay_error_mean_cm"] for r in rows if r["replay_error_mean_cm"] is not None]
    grav = [
        r["gravity_replay_error_mean_cm"]
        for r in rows
        if r["gravity_replay_error_mean_cm"] is not None
    ]
    replay = (
        "Replays on the simulated arm (MuJoCo): ideal (gravity off, ideal position servos) "
        f"{max(ideal):.2f} cm mean tracking error at worst; with gravity, gravity "
        f"compensation and the same PD servos {max(grav):.2f} cm."
        if ideal and grav
        else "No stage was replayed."
    )
    return {
        "movement": movement,
        "stages": stages,
        "accuracy": accuracy,
        "verdict": " ".join(verdict),
        "mirror": mirror,
        "replay": replay,
    }
