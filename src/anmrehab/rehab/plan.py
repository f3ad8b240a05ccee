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
5. **Safety** (:mod:`anmrehab.rehab.robot_stage`): the angles are kept inside the patient's
   range of motion, retimed under the speed and acceleration limits
   (:mod:`anmrehab.rehab.limits`, :mod:`anmrehab.rehab.retime`) and checked sample by sample;
   a stage that cannot be made to fit is refused, and the others go on.
6. **Replay** (:mod:`anmrehab.rehab.replay`): every accepted stage is played on the MuJoCo arm
   in servo mode, and its tracking error and the joint speeds reached are recorded.

Any learner of the baselines registry can learn the stages (``learner``, the ANM by default):
the ANM learns each stage until the stop rule says so; another learner gets a fixed budget of
fitness evaluations per stage (``stage_evals``), warm-starting each stage from its own end
state as the ANM does.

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
from anmrehab.baselines import REGISTRY, History, learner_names, make_learner
from anmrehab.baselines.base import LEARNER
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
from anmrehab.rehab.arm_ik import BodyFrame, IKResult, body_frame, joint_central
from anmrehab.rehab.clustering import ClusterResult, cluster_movement
from anmrehab.rehab.limits import Limits, default_limits
from anmrehab.rehab.matching import MatchResult, match_patients
from anmrehab.rehab.progressive import (
    ProgressiveResult,
    StageResult,
    StopRule,
    interpolate_stages,
    run_progressive,
    stage_names,
    stage_weights,
)
from anmrehab.rehab.replay import ReplayResult, replay
from anmrehab.rehab.robot_stage import RobotStage, make_robot_stage
from anmrehab.tasks import CartesianTask

__all__ = [
    "BOUNDS_SCOPES",
    "WARM_STARTS",
    "Plan",
    "PlanSource",
    "PlanStage",
    "check_learner",
    "learner_bounds",
    "make_plan",
    "plan_learners",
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
    match: MatchResult | None = None  # the whole patients × healthy matrix (Table 20)
    clusters: ClusterResult | None = None  # the healthy group's clustering (Fig. 12)
    warnings: tuple[str, ...] = ()  # what the loader trimmed or skipped in this task's trials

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
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", TRSPWarning)
            clusters = cluster_movement(dataset, movement, side, metric=metric)
    except DatasetError:
        clusters = None  # fewer than 3 healthy participants: no dendrogram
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
        match=match,
        clusters=clusters,
        warnings=tuple(dataset.warnings_for(movement, side)),
    )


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
    def path_error_cm(self) -> np.ndarray:
        """(N,) distance between the learned path and the stage's target, point by point, cm
        (the data's frame)."""
        return 100 * np.linalg.norm(self.result.learned - self.result.target, axis=1)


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
    learner: str = "anm"
    stage_evals: int | None = None  # the fixed budget of a learner other than the ANM
    limits: Limits = field(default_factory=default_limits)
    timings: dict = field(default_factory=dict)  # s, by step: learn, robot, replay, …

    @property
    def refused(self) -> list[PlanStage]:
        return [ps for ps in self.stages if not ps.accepted]


def plan_learners() -> list[str]:
    """The learners a plan can use: every ``"learner"`` of the baselines registry."""
    return learner_names(LEARNER)


def check_learner(name: str) -> None:
    """Refuse a name that is not a learner of the baselines registry, saying what is."""
    if name in plan_learners():
        return
    if name in REGISTRY:
        raise OptionError(
            f"--learner {name}: {name!r} is a bound (an oracle that reads the target), not a "
            f"learner; learners: {', '.join(plan_learners())}"
        )
    make_learner(name)  # raises the registry's error, naming the closest learner


def _learner_stages(
    source: PlanSource,
    name: str,
    params: ANMParams,
    *,
    k: int,
    stage_input: str,
    budget: int,
    warm: bool,
    rng: np.random.Generator,
    bounds: np.ndarray,
) -> tuple[ProgressiveResult, dict | None]:
    """Progressive stages with any registered learner at ``budget`` evaluations per stage, each
    warm-started from the previous stage's end state (and stage 1 from the warm start)."""
    if name in ("anm", "random", "ga"):
        learner = make_learner(name, params=params)
    else:
        learner = make_learner(name)
    prev: History | None = None
    warm_info = None
    if warm:
        task = CartesianTask(
            source.healthy_compensatory.points,
            source.healthy_normal.points,
            bounds,
            name=f"warm start {source.healthy}",
        )
        prev = learner.run(task, budget, rng)
        warm_info = {
            "healthy": source.healthy,
            "evaluations": prev.n_evals,
            "cycles": None,
            "first": float(prev.best[0]),
            "final": prev.final,
            "best_constant": float(task.best_constant_dtw()),
            "wall_time_s": prev.wall_s,
        }
    targets = interpolate_stages(source.patient_movement.points, source.healthy_normal.points, k)
    names, weights = stage_names(k), stage_weights(k)
    stages: list[StageResult] = []
    inp, inp_name = source.patient_movement.points, "compensatory"
    for j, tgt in enumerate(targets):
        if j > 0 and stage_input == "previous_output":
            inp, inp_name = stages[-1].learned, f"{stages[-1].name} learned"
        elif j > 0 and stage_input == "previous_target":
            inp, inp_name = stages[-1].target, stages[-1].name
        task = CartesianTask(inp, tgt, bounds, name=f"{source.patient}_{source.task}/{names[j]}")
        h = learner.run(task, budget, rng, start=prev)
        stages.append(
            StageResult(
                index=j,
                name=names[j],
                weight=float(weights[j]),
                input_name=inp_name,
                input=np.array(inp),
                target=np.array(tgt),
                learned=np.array(h.output),
                start_cycle=0,
                cycles=h.n_evals,
                carry_over=h.carry_over,
                history=h.best,
                best_constant=float(task.best_constant_dtw()),
                stopped="budget",
                wall_time_s=h.wall_s,
            )
        )
        prev = h
    return ProgressiveResult(stages, None, k, stage_input), warm_info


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
    learner: str = "anm",
    stage_evals: int | None = None,
    limits: Limits | None = None,
    sample_period: float = 0.02,
    replay_stages: bool = True,
) -> Plan:
    """Learn the plan's stages, make each safe for the robot, and replay it.

    With the ANM (``learner="anm"``), stages learn until ``stop`` says they stopped improving,
    or ``cycles`` in total (one of the two). Another learner gets ``stage_evals`` fitness
    evaluations per stage and for the warm start (default: ``warm_cycles`` ANM cycles' worth).
    ``limits`` (default :func:`~anmrehab.rehab.limits.default_limits`) are checked on every
    stage; ``sample_period`` is the spacing of the retimed samples, s. ``k`` < 1 is refused: a
    plan with no intermediate stage is not progressive.
    """
    if isinstance(k, bool) or not isinstance(k, int | np.integer) or k < 1:
        raise OptionError(
            f"--stages must be an integer ≥ 1 (intermediate trajectories between "
            f"the patient's and the healthy movement), got {k!r}"
        )
    if warm_start not in WARM_STARTS:
        raise OptionError(f"warm start {warm_start!r} is unknown; choose {', '.join(WARM_STARTS)}")
    check_learner(learner)
    if stop is None and cycles is None:
        stop = StopRule()
    limits = limits if limits is not None else default_limits()
    params = params if params is not None else ANMParams(neurons_per_subnet=33)
    rng = make_rng(int(seed))
    t0 = time.perf_counter()
    b = np.stack([source.bounds.lo, source.bounds.hi])
    robot = {
        "limits": limits,
        "ik_tol": ik_tol,
        "sample_period": sample_period,
        "replay_stages": replay_stages,
    }
    common = {
        "k": int(k),
        "seed": int(seed),
        "params": params,
        "stage_input": stage_input,
        "warm_start": warm_start,
    }
    if learner != "anm":
        per_cycle = int(params.n_subnets)
        budget = int(stage_evals) if stage_evals is not None else int(warm_cycles) * per_cycle
        if budget < 1:
            raise OptionError(f"--evals must be ≥ 1 fitness evaluation, got {stage_evals!r}")
        prog, warm = _learner_stages(
            source,
            learner,
            params,
            k=int(k),
            stage_input=stage_input,
            budget=budget,
            warm=warm_start == "healthy",
            rng=rng,
            bounds=b,
        )
        return _finish(
            source,
            prog,
            warm,
            t0,
            robot,
            **common,
            stop=None,
            cycles=None,
            learner=learner,
            stage_evals=budget,
        )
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
    return _finish(
        source,
        prog,
        warm,
        t0,
        robot,
        **common,
        stop=stop if cycles is None else None,
        cycles=cycles,
        learner="anm",
        stage_evals=None,
    )


def _finish(source, prog, warm, t0, robot: dict, **kw) -> Plan:
    """The robot's side of every learned stage: angles within the range, retimed, checked,
    replayed. A refused stage does not stop the others."""
    learned_s = time.perf_counter() - t0
    limits = robot["limits"]
    dt0, dt1 = source.patient_movement.dt, source.healthy_normal.dt
    stages = []
    prev_q = None
    robot_s = replay_s = 0.0
    for st in prog.stages:
        w = st.weight
        shoulder = (1 - w) * source.patient_shoulder + w * source.healthy_shoulder
        arm_pts = source.frame.to_arm(st.learned, shoulder)
        dt = (1 - w) * dt0 + w * dt1
        r0 = time.perf_counter()
        rs = make_robot_stage(
            arm_pts,
            dt,
            limits,
            q0=prev_q,
            tol=robot["ik_tol"],
            sample_period=robot["sample_period"],
        )
        r1 = time.perf_counter()
        rep = replay(rs.retimed) if rs.accepted and robot["replay_stages"] else None
        robot_s += r1 - r0
        replay_s += time.perf_counter() - r1
        if rs.accepted:
            prev_q = rs.ik.angles[-1, :5]
        target_arm = source.frame.to_arm(st.target, shoulder)
        stages.append(PlanStage(st.name, w, dt, st, shoulder, rs, rep, target_arm))
    timings = {"learn_s": learned_s, "robot_s": robot_s, "replay_s": replay_s}
    return Plan(
        source=source,
        warm=warm,
        stages=stages,
        progressive=prog,
        wall_time_s=time.perf_counter() - t0,
        limits=limits,
        timings=timings,
        **kw,
    )
