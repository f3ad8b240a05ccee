"""Who learns a plan's stages, and how (paper §4.2.2–4.2.3; docs/plan.md): one code path for
every learner of the baselines registry.

The learner's registry record starts a chain of tasks (:meth:`LearnerRecord.start_chain`): the
ANM learns them on one system (:meth:`ANM.set_task`), any other learner from its own end state
(``run(..., start=previous)``). The chain first learns the warm start, the matched participant's
compensatory → normal movement (when ``warm_start="healthy"``), then each stage from the
previous one's state. Budgets (:func:`budgets`): with ``stage_evals`` the warm start and every
stage get that many fitness evaluations; without, the warm start gets ``warm_cycles`` ANM
cycles' worth, and a stage, for a learner counted in cycles, learns until the stop rule says it
stopped improving, else gets the warm start's budget.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from anmrehab.baselines import Budget
from anmrehab.plan.request.settings import PlanRequest
from anmrehab.plan.source.model import PlanSource
from anmrehab.rehab.progressive import (
    StageResult,
    interpolate_stages,
    stage_names,
    stage_weights,
)
from anmrehab.tasks import CARTESIAN_RANGE, CartesianTask, OutputRange

__all__ = ["budgets", "learn_stages", "plan_range", "warm_start_task"]


def plan_range(source: PlanSource) -> OutputRange:
    """The plan's output range (:data:`~anmrehab.tasks.CARTESIAN_RANGE`), resolved once over
    the warm start's and the patient's movements and the healthy target (every stage's target
    lies between the last two), so that the warm start and every stage share it."""
    trajs = [
        source.healthy_compensatory.points,
        source.healthy_normal.points,
        source.patient_movement.points,
    ]
    return OutputRange.parse(CARTESIAN_RANGE).resolve(trajs)


def warm_start_task(source: PlanSource, bounds: np.ndarray) -> CartesianTask:
    """The warm start's task: the matched healthy participant's compensatory movement to
    their normal one, with the plan's bounds and range."""
    return CartesianTask(
        source.healthy_compensatory.points,
        source.healthy_normal.points,
        bounds,
        name=f"warm start {source.healthy}",
        output_range=plan_range(source),
    )


def budgets(request: PlanRequest) -> tuple[Budget, Budget]:
    """The warm start's budget and each stage's (module doc)."""
    warm = Budget(evaluations=int(request.warm_cycles) * int(request.params.n_subnets))
    if request.stage_evals is not None:
        stage = warm = Budget(evaluations=int(request.stage_evals))
    elif request.record.unit == "cycles" and request.stop is not None:
        stage = Budget(stop=request.stop)
    else:
        stage = warm
    return warm, stage


def learn_stages(
    source: PlanSource,
    request: PlanRequest,
    rng: np.random.Generator,
    callback: Callable | None = None,
) -> tuple[list[StageResult], dict | None]:
    """The K + 1 stages learned in sequence by the request's learner, after the warm start;
    also the warm start's record (None without one). ``callback(anm, stage)`` is called after
    each cycle of a learner counted in cycles, ``stage`` naming what is learned (``"warm
    start"``, ``"stage 2 of 3 (path2)"``)."""
    bounds = np.stack([source.bounds.lo, source.bounds.hi])
    record = request.record
    chain = record.start_chain(request.params, rng, None)

    def on(stage: str):
        return None if callback is None else (lambda anm: callback(anm, stage))

    warm_budget, stage_budget = budgets(request)
    warm_info = None
    if request.warm_start == "healthy":
        task = warm_start_task(source, bounds)
        leg = chain.learn(task, warm_budget, on("warm start"))
        warm_info = {
            "healthy": source.healthy,
            "learner": record.name,
            "unit": leg.unit,
            "spent": leg.spent,
            "evaluations": leg.evaluations,
            "first": float(leg.history[0]),
            "final": float(leg.history[-1]),
            "best_constant": float(task.best_constant_dtw()),
            "wall_time_s": leg.wall_s,
        }
    k = request.k
    targets = interpolate_stages(source.patient_movement.points, source.healthy_normal.points, k)
    names, weights = stage_names(k), stage_weights(k)
    stages: list[StageResult] = []
    inp, inp_name = source.patient_movement.points, "compensatory"
    for j, tgt in enumerate(targets):
        if j > 0 and request.stage_input == "previous_output":
            inp, inp_name = stages[-1].learned, f"{stages[-1].name} learned"
        elif j > 0 and request.stage_input == "previous_target":
            inp, inp_name = stages[-1].target, stages[-1].name
        task = CartesianTask(
            inp,
            tgt,
            bounds,
            name=f"{source.patient}_{source.task}/{names[j]}",
            output_range=plan_range(source),
        )
        leg = chain.learn(task, stage_budget, on(f"stage {j + 1} of {len(targets)} ({names[j]})"))
        stages.append(
            StageResult(
                index=j,
                name=names[j],
                weight=float(weights[j]),
                input_name=inp_name,
                input=np.array(inp),
                target=np.array(tgt),
                learned=np.array(leg.output),
                start_cycle=leg.start,
                cycles=leg.spent,
                carry_over=leg.carry_over,
                history=leg.history,
                best_constant=float(task.best_constant_dtw()),
                stopped=leg.stopped,
                wall_time_s=leg.wall_s,
            )
        )
    return stages, warm_info
