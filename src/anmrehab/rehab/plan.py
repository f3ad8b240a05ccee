"""A progressive rehabilitation plan for one patient (paper §4.2.2–4.2.3; docs/model.md §11–§12).

1. **Match** (Table 20): the patient's movement (the central trajectory of their normal trial(s)
   of that movement and arm) is compared with every healthy participant's LnFwr compensatory
   movement; the nearest healthy participant is the match. A nearer one without the normal
   movement on that arm (H02's right arm) cannot give a goal and is passed over, and the plan
   says so.
2. **Warm start** [default ``warm_start="healthy"``; paper §4.2.2: "use the previous ANM system
   learning results for transfer learning"]: the ANM first learns the matched participant's
   adaptive task, its compensatory movement → its normal movement (Tables 12–19), from scratch.
   ``warm_start="none"`` starts the patient's first stage from scratch instead.
3. **Stages** (:func:`anmrehab.rehab.progressive.run_progressive`): K intermediate trajectories
   from the patient's own movement towards the matched participant's normal movement, then the
   normal movement itself; learned in sequence, each from the previous stage's state.
4. **Arm angles** (:mod:`anmrehab.rehab.arm_ik`): each stage's learned trajectory is moved into
   our arm's frame (relative to the moving shoulder, rotated by the patient's body frame,
   mirrored for a left arm, scaled by arm lengths) and solved by inverse kinematics for motors
   1–4 and the elbow. Points out of reach are flagged with their distance, never dropped.

The stage's shoulder trajectory [default] is interpolated with the same weight as its target
between the patient's shoulder (in the patient's trials) and the matched participant's (in
their normal trials), so a patient's trunk lean is taken out at the first stage and none
remains at the last. Stage timing [default] is interpolated the same way: the patient's mean
repetition duration at the start, the healthy participant's at the goal.

:func:`prepare_plan` gathers the inputs (and checks them), :func:`make_plan` learns and solves,
:mod:`anmrehab.rehab.plan_output` writes the files. Nothing here prints.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from anmrehab.anm import ANM, ANMParams, make_rng
from anmrehab.data.trajectory import Trajectory
from anmrehab.data.trsp import (
    Bounds,
    Dataset,
    TRSPWarning,
    central_trajectory,
    centrals,
    coordinate_bounds,
    dataset_bounds,
    normalise_movement,
    normalise_side,
    normalise_subject,
)
from anmrehab.errors import DatasetError, OptionError
from anmrehab.rehab.arm_ik import BodyFrame, IKResult, body_frame, joint_central, solve_ik
from anmrehab.rehab.matching import match_patients
from anmrehab.rehab.progressive import ProgressiveResult, StopRule, run_progressive
from anmrehab.tasks import CartesianTask

__all__ = [
    "BOUNDS_SCOPES",
    "WARM_STARTS",
    "Plan",
    "PlanSource",
    "PlanStage",
    "learner_bounds",
    "make_plan",
    "prepare_plan",
]

#: Which trajectories fix the learner's normalisation bounds (see :func:`learner_bounds`).
BOUNDS_SCOPES = ("movement_side", "dataset")
WARM_STARTS = ("healthy", "none")
COMPENSATION = "LnFwr"  # paper §4.2: "all use the lean-forward (LnFwr) compensation action"


def learner_bounds(
    dataset: Dataset, movement: str, side: str, *, scope: str = "movement_side"
) -> Bounds:
    """The fixed bounds the learner normalises inputs and outputs with [default].

    ``"movement_side"``: the bounds (10 % margin) of every central trajectory of this movement
    and arm in the dataset: every participant, normal and compensatory, healthy and patient.
    Every task that transfers to another (a cluster's members, a progressive stage, a plan)
    stays within one movement and arm, so the encoding is the same across them.
    ``"dataset"``: the bounds of the whole dataset (:func:`~anmrehab.data.trsp.dataset_bounds`),
    both arms included; an axis then spans about twice what one arm uses, and a movement gets
    fewer of the decoder's output levels (docs/reproduction.md measures the difference).
    """
    if scope not in BOUNDS_SCOPES:
        raise OptionError(f"bounds scope {scope!r} is unknown; choose {', '.join(BOUNDS_SCOPES)}")
    if scope == "dataset":
        return dataset_bounds(dataset)
    cents = centrals(dataset, movement=normalise_movement(movement), side=normalise_side(side))
    if not cents:
        raise DatasetError(f"no {movement}_{side} trials to take the learner's bounds from")
    return coordinate_bounds(cents.values())


@dataclass
class PlanSource:
    """Everything a plan is made from, checked."""

    patient: str
    movement: str
    side: str
    healthy: str  # the matched healthy participant
    distance: float  # patient ↔ matched participant's compensatory movement
    metric: str
    passed_over: list[str]  # nearer participants without the normal movement on this arm
    ranking: list[tuple[str, float]]  # (healthy, distance), nearest first, NaN left out
    patient_movement: Trajectory  # where the plan starts
    healthy_compensatory: Trajectory
    healthy_normal: Trajectory  # where it ends
    patient_shoulder: np.ndarray  # (N, 3) central shoulder track, same frame as the hand
    healthy_shoulder: np.ndarray
    frame: BodyFrame  # the patient's
    bounds: Bounds
    bounds_scope: str
    synthetic: bool
    synthetic_info: dict | None = None
    root: str = ""

    @property
    def task(self) -> str:
        return f"{self.movement}_{self.side}"


def _quiet_central(trials, name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TRSPWarning)
        return central_trajectory(trials, name=name)


def _quiet_joint(trials, joint):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TRSPWarning)
        return joint_central(trials, joint)


def prepare_plan(
    dataset: Dataset,
    patient: str,
    movement: str,
    side: str,
    *,
    metric: str = "euclidean",
    bounds_scope: str = "movement_side",
) -> PlanSource:
    """Check the request against ``dataset`` and gather the plan's inputs.

    Raises :class:`DatasetError` naming what is missing and what is available: an unknown
    patient, a movement or arm the patient lacks, no healthy compensatory trials to match
    against, or no matched participant with the normal movement.
    """
    movement, side = normalise_movement(movement), normalise_side(side)
    patients = dataset.subjects("patient")
    try:
        code = normalise_subject(patient)
    except OptionError:
        raise DatasetError(
            f"--patient {patient!r} is not a subject code; patients in the "
            f"dataset: {', '.join(patients) or 'none'}"
        ) from None
    if code not in patients:
        what = (
            "a healthy participant, not a patient"
            if code in dataset.subjects("healthy")
            else "not in the dataset"
        )
        raise DatasetError(
            f"--patient {code} is {what}; patients in the dataset: {', '.join(patients) or 'none'}"
        )
    own = dataset.find(subject=code, movement=movement, side=side, compensation=None)
    if not own:
        have = sorted(
            {f"{t.movement} {t.side}" for t in dataset.find(subject=code, compensation=None)}
        )
        raise DatasetError(
            f"{code} has no {movement} trial with the {side} arm; {code} has: "
            f"{', '.join(have) or 'no trials'}"
        )
    comp_trials = dataset.find(
        group="healthy", movement=movement, side=side, compensation=COMPENSATION
    )
    if not comp_trials:
        have = sorted(
            {
                f"{t.movement}_{t.compensation}_{t.side}"
                for t in dataset.find(group="healthy")
                if t.compensation
            }
        )
        raise DatasetError(
            f"no healthy participant has a {COMPENSATION} compensatory trial of {movement} with "
            f"the {side} arm (Rch_{movement}_{COMPENSATION}_{side}) to match {code} against; "
            f"healthy compensatory tasks in the dataset: {', '.join(have) or 'none'}"
        )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TRSPWarning)
        match = match_patients(dataset, movement, side, metric=metric, compensation=COMPENSATION)
    row = match.distances.loc[code].dropna().sort_values(kind="stable")
    ranking = [(str(h), float(d)) for h, d in row.items()]
    passed, chosen = [], None
    for h, d in ranking:
        if dataset.find(subject=h, movement=movement, side=side, compensation=None):
            chosen = (h, d)
            break
        passed.append(h)
    if chosen is None:
        raise DatasetError(
            f"none of the healthy participants with a {COMPENSATION} {movement}_{side} trial "
            f"({', '.join(h for h, _ in ranking)}) has the normal {movement}_{side} movement "
            f"to aim for"
        )
    healthy, dist = chosen
    h_norm = dataset.find(subject=healthy, movement=movement, side=side, compensation=None)
    h_comp = dataset.find(subject=healthy, movement=movement, side=side, compensation=COMPENSATION)
    sname = f"Shoulder{'Left' if side == 'L' else 'Right'}"
    return PlanSource(
        patient=code,
        movement=movement,
        side=side,
        healthy=healthy,
        distance=dist,
        metric=metric,
        passed_over=passed,
        ranking=ranking,
        patient_movement=_quiet_central(own, f"{code}_{movement}_{side}_central"),
        healthy_compensatory=_quiet_central(
            h_comp, f"{healthy}_{movement}_{COMPENSATION}_{side}_central"
        ),
        healthy_normal=_quiet_central(h_norm, f"{healthy}_{movement}_{side}_central"),
        patient_shoulder=_quiet_joint(own, sname),
        healthy_shoulder=_quiet_joint(h_norm, sname),
        frame=body_frame(own, side),
        bounds=learner_bounds(dataset, movement, side, scope=bounds_scope),
        bounds_scope=bounds_scope,
        synthetic=bool(dataset.synthetic),
        synthetic_info=dataset.synthetic_info if dataset.synthetic else None,
        root=str(dataset.root or ""),
    )


@dataclass
class PlanStage:
    """One stage of the plan: what was learned, and the arm angles that follow it."""

    name: str
    weight: float
    dt: float  # s between points
    result: object  # anmrehab.rehab.progressive.StageResult
    shoulder: np.ndarray  # (N, 3) the stage's shoulder track (camera space)
    ik: IKResult  # targets: the learned trajectory in the arm's frame

    @property
    def times(self) -> np.ndarray:
        return np.arange(self.result.learned.shape[0]) * self.dt


@dataclass
class Plan:
    source: PlanSource
    k: int
    seed: int
    params: ANMParams
    stage_input: str
    warm_start: str
    stop: StopRule | None
    cycles: int | None
    warm: dict | None  # the warm-start run: cycles, first, final, best_constant
    stages: list[PlanStage]
    progressive: ProgressiveResult
    wall_time_s: float
    settings: dict = field(default_factory=dict)


def make_plan(
    source: PlanSource,
    *,
    k: int = 2,
    seed: int = 0,
    params: ANMParams | None = None,
    stage_input: str = "previous_output",
    stop: StopRule | None = None,
    cycles: int | None = None,
    warm_start: str = "healthy",
    warm_cycles: int = 800,
    ik_tol: float = 1e-5,
    callback: Callable[[ANM], object] | None = None,
) -> Plan:
    """Learn the plan's stages and solve each for the arm's joint angles.

    Stages learn until ``stop`` says they stopped improving, or ``cycles`` in total (one of the
    two). ``k`` < 1 is refused: a plan with no intermediate stage is not progressive.
    """
    if isinstance(k, bool) or not isinstance(k, int | np.integer) or k < 1:
        raise OptionError(
            f"--stages must be an integer ≥ 1 (intermediate trajectories between "
            f"the patient's and the healthy movement), got {k!r}"
        )
    if warm_start not in WARM_STARTS:
        raise OptionError(f"warm start {warm_start!r} is unknown; choose {', '.join(WARM_STARTS)}")
    if stop is None and cycles is None:
        stop = StopRule()

    params = params if params is not None else ANMParams(neurons_per_subnet=33)
    rng = make_rng(int(seed))
    t0 = time.perf_counter()
    b = np.stack([source.bounds.lo, source.bounds.hi])
    anm, warm = None, None
    if warm_start == "healthy":
        task = CartesianTask(
            source.healthy_compensatory.points,
            source.healthy_normal.points,
            b,
            name=f"warm start {source.healthy}",
        )
        anm = ANM(task, params, rng=rng)
        w0 = time.perf_counter()
        anm.run(int(warm_cycles), callback)
        h = anm.state.history_fitness
        warm = {
            "healthy": source.healthy,
            "cycles": int(warm_cycles),
            "first": float(h[0]),
            "final": float(h[-1]),
            "best_constant": float(task.best_constant_dtw()),
            "wall_time_s": time.perf_counter() - w0,
        }
    prog = run_progressive(
        source.patient_movement.points,
        source.healthy_normal.points,
        bounds=b,
        k=int(k),
        stage_input=stage_input,
        cycles=cycles,
        stop=None if cycles is not None else stop,
        params=params,
        rng=rng if anm is None else None,
        anm=anm,
        name=f"{source.patient}_{source.task}",
        callback=callback,
    )
    dt0, dt1 = source.patient_movement.dt, source.healthy_normal.dt
    stages = []
    prev_q = None
    for st in prog.stages:
        w = st.weight
        shoulder = (1 - w) * source.patient_shoulder + w * source.healthy_shoulder
        arm_pts = source.frame.to_arm(st.learned, shoulder)
        ik = solve_ik(arm_pts, tol=ik_tol, q0=prev_q)
        prev_q = ik.angles[-1, :5]
        stages.append(PlanStage(st.name, w, (1 - w) * dt0 + w * dt1, st, shoulder, ik))
    return Plan(
        source=source,
        k=int(k),
        seed=int(seed),
        params=params,
        stage_input=stage_input,
        warm_start=warm_start,
        stop=stop if cycles is None else None,
        cycles=cycles,
        warm=warm,
        stages=stages,
        progressive=prog,
        wall_time_s=time.perf_counter() - t0,
    )
