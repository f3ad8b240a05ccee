"""A progressive rehabilitation plan for one patient (paper §4.2.2–4.2.3; docs/model.md §11–§12).

The steps, each a part of this package, in the order the data flows:

1. **Source** (:mod:`.source`): the patient's movement and the matched healthy participant's
   (Table 20: the nearest healthy LnFwr compensatory movement; a nearer one without the normal
   movement on that arm is passed over, and the plan says so).
2. **Learn** (:mod:`.learn`): the warm start [default ``warm_start="healthy"``; paper §4.2.2:
   "use the previous ANM system learning results for transfer learning"], then K intermediate
   trajectories from the patient's own movement towards the matched participant's normal
   movement, then the normal movement itself; learned in sequence, each from the previous
   stage's state, by any learner of the baselines registry (one code path for all).
3. **Robot** (:mod:`.robot`): each stage's learned trajectory moved into our arm's frame,
   solved by inverse kinematics inside the patient's range of motion (with its margin),
   timed under the speed, acceleration and jerk limits, checked sample by sample, and replayed
   on the MuJoCo arm; a stage that cannot be made to fit is refused, and the others go on.
4. **Model** (:mod:`.model`): the :class:`~.model.Plan` and its facts per stage, which
   :mod:`anmrehab.plan.write` turns into files. Nothing here prints.
"""

from __future__ import annotations

import time
from collections.abc import Callable

from anmrehab.anm import make_rng
from anmrehab.plan.learn import budgets, learn_stages
from anmrehab.plan.model import Plan
from anmrehab.plan.request.settings import PlanRequest
from anmrehab.plan.robot.chain import robot_stages
from anmrehab.plan.source.model import PlanSource

__all__ = ["make_plan"]


def make_plan(source: PlanSource, request: PlanRequest, callback: Callable | None = None) -> Plan:
    """Learn the plan's stages, make each safe for the robot, and replay it.

    ``callback(anm)`` is called after each cycle of a learner counted in cycles (progress)."""
    rng = make_rng(int(request.seed))
    t0 = time.perf_counter()
    learned, warm = learn_stages(source, request, rng, callback)
    learned_s = time.perf_counter() - t0
    stages, robot_s, replay_s = robot_stages(source, learned, request)
    return Plan(
        request=request,
        source=source,
        warm=warm,
        stages=stages,
        stage_budget=budgets(request)[1],
        wall_time_s=time.perf_counter() - t0,
        timings={"learn_s": learned_s, "robot_s": robot_s, "replay_s": replay_s},
    )
