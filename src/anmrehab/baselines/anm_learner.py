"""The ANM itself behind the learners' API, so that every comparison runs it the same way.

It is :class:`anmrehab.anm.ANM`, unchanged, learning against an
:class:`~anmrehab.baselines.base.Evaluator`: cycles run while the budget still holds a whole
cycle's evaluations (a cytoskeletal cycle evaluates ``params.n_subnets`` subnets, a reference
cycle ``params.n_high_level`` masks; 8 each by default), so a budget that is not a multiple of
8 is used only down to the last whole cycle. With ``skip_repeats`` (the default) a cycle spends
only the evaluations of its candidates whose output differs from the elite's, so it usually
costs fewer than 8, and a run stops once the budget left might not hold a whole cycle: it ends
up to 7 evaluations short of its budget, and its best after those is its final value. A run
also stops after :data:`STALL_CYCLES` cycles in a row that spent no evaluation, so that a
population whose every mutation is neutral (which costs nothing) cannot loop for ever.

A task whose G groups do not divide ``neurons_per_subnet`` gets the next multiple of G (33 for
a Cartesian task with G = 3, docs/model.md §1). A warm start is the ANM's own transfer: the
whole end state (genomes, spike cache, masks, elite) starts the new task through ``ANM(state=…,
transfer=True)``, which re-encodes the input and re-evaluates the elite (the carry-over). The
cycle counter carries on; the new run draws from the ``rng`` it is given.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field

import numpy as np

from anmrehab.anm import ANM, ANMParams
from anmrehab.baselines.base import (
    LEARNER,
    Budget,
    Evaluator,
    History,
    Leg,
    Timer,
    check_run_args,
    finish,
    register,
)
from anmrehab.rehab.progressive import learn_stage

__all__ = ["STALL_CYCLES", "ANMChain", "ANMLearner", "params_for"]

#: With ``skip_repeats``, a run stops after this many cycles in a row without one evaluation.
STALL_CYCLES = 1000


def params_for(params: ANMParams, task) -> ANMParams:
    """``params`` with ``neurons_per_subnet`` rounded up to a multiple of the task's groups."""
    g = int(task.n_groups)
    m = int(params.neurons_per_subnet)
    if m % g == 0:
        return params
    return params.replace(neurons_per_subnet=g * math.ceil(m / g))


def cycle_cost(anm: ANM) -> int:
    """Fitness evaluations the ANM's next cycle makes."""
    st = anm.state
    return int(st.raster.shape[0] if anm.level == "cytoskeletal" else st.masks.shape[0])


class ANMChain:
    """Tasks learned one after another on one ANM (paper §4.2.3; docs/model.md §8): the first
    from scratch, each next one from the state the last ended in (:meth:`ANM.set_task`: the
    carry-over), for a number of cycles or until a stop rule says so."""

    def __init__(self, params: ANMParams, rng: np.random.Generator, callback=None):
        self.params = params
        self.rng = rng
        self.callback = callback
        self.anm: ANM | None = None

    def learn(self, task, budget: Budget, callback=None) -> Leg:
        per = int(self.params.n_subnets)
        cycles = None if budget.evaluations is None else max(1, int(budget.evaluations) // per)
        if self.anm is None:
            self.anm = ANM(task, self.params, rng=self.rng)
            carry = None
        else:
            carry = float(self.anm.set_task(task))
        start = int(self.anm.state.cycle)
        hist, reason, wall = learn_stage(
            self.anm, cycles=cycles, stop=budget.stop, callback=callback or self.callback
        )
        return Leg(
            output=np.array(self.anm.best_output()),
            history=hist,
            unit="cycles",
            start=start,
            spent=len(hist),
            evaluations=len(hist) * per,
            carry_over=carry,
            stopped=reason,
            wall_s=wall,
        )


@register(
    "anm",
    label="ANM",
    colour="#d62728",
    cost_per_eval=1.0,
    options=("params",),
    evals_per_cycle=lambda params: int(params.n_subnets),
    chain=ANMChain,
)
@dataclass(frozen=True)
class ANMLearner:
    """The artificial neuromolecular system (docs/model.md), counted in fitness evaluations."""

    params: ANMParams = field(default_factory=ANMParams)

    kind = LEARNER

    def run(self, task, budget, rng, *, start: History | None = None) -> History:
        check_run_args(self, task, budget, rng, start)
        ev = Evaluator(task, budget)
        p = params_for(self.params, task)
        with Timer() as timer:
            if start is None:
                anm = ANM(ev, p, rng=rng)
            else:
                state = copy.deepcopy(start.state)
                state.rng = rng
                anm = ev.carry(lambda: ANM(ev, p, state=state, transfer=True))
            cycle0 = anm.state.cycle
            idle = 0
            while ev.remaining >= cycle_cost(anm) and idle < STALL_CYCLES:
                used = ev.used
                anm.step()
                idle = idle + 1 if ev.used == used else 0
            seqs = anm.best_sequences()
            output = anm.best_output()
        info = {"cycles": anm.state.cycle - cycle0, "params_digest": p.digest()}
        return finish(self, ev, timer, output, seqs, state=anm.state, info=info)
