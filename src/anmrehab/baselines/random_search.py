"""Random search: random ANM subnets, as many as the evaluations allow. What evolution adds.

Each evaluation is a fresh random subnet drawn exactly as the ANM draws its initial population
(:func:`anmrehab.anm.genome.random_genome`, docs/model.md §3), simulated and
decoded by the ANM's own code (it builds :class:`anmrehab.anm.ANM` objects of up to
``params.n_subnets`` random subnets and reads their spike trains), with every bundle enabled,
as the ANM's initial masks are. The best subnet seen is kept.

A warm start carries that best subnet: it is re-simulated if the new task's input differs,
evaluated on the new task (the carry-over), and stays the one to beat.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

import numpy as np

from anmrehab.anm import ANM, ANMParams, ANMState
from anmrehab.baselines.anm_learner import params_for
from anmrehab.baselines.base import (
    LEARNER,
    Evaluator,
    History,
    Timer,
    check_run_args,
    finish,
    register,
)

__all__ = ["RandomSearch"]


def _one_subnet_state(genome, raster, lines, fitness, rng) -> ANMState:
    """An ANM state holding one subnet as its elite (what random search carries)."""
    m = raster.shape[0]
    ones = np.ones((1, m), np.bool_)
    return ANMState(
        genome=genome[None].copy(),
        raster=raster[None].copy(),
        elite=genome.copy(),
        elite_raster=raster.copy(),
        elite_fitness=float(fitness),
        masks=ones.copy(),
        mask=ones[0].copy(),
        cycle=1,
        input_lines=lines.copy(),
        rng=rng,
    )


@register("random", label="random search", colour="#7f7f7f", cost_per_eval=6.0, options=("params",))
@dataclass(frozen=True)
class RandomSearch:
    """Random ANM subnets under the same budget (see the module docstring)."""

    params: ANMParams = field(default_factory=ANMParams)

    kind = LEARNER

    def run(self, task, budget, rng, *, start: History | None = None) -> History:
        check_run_args(self, task, budget, rng, start)
        ev = Evaluator(task, budget)
        p = params_for(self.params, task)
        best_fit, best, best_seqs = np.inf, None, None
        sampled = 0
        with Timer() as timer:
            if start is not None:
                state = copy.deepcopy(start.state)
                state.rng = rng
                anm = ev.carry(lambda: ANM(ev, p, state=state, transfer=True))
                st = anm.state
                best_fit = ev.carry_over if ev.carry_over is not None else np.inf
                best = (st.elite.copy(), st.elite_raster.copy(), st.input_lines.copy())
                best_seqs = anm.best_sequences()
            while ev.remaining > 0:
                n = min(p.n_subnets, ev.remaining)
                anm = ANM(ev, p.replace(n_subnets=max(2, n)), rng=rng)
                st = anm.state
                ones = np.ones(st.raster.shape[1], np.bool_)
                for s in range(n):
                    seqs = anm.sequences(st.raster[s], ones)
                    f = ev.fitness(seqs)
                    if f < best_fit:
                        best_fit, best_seqs = f, seqs
                        best = (st.genome[s].copy(), st.raster[s].copy(), st.input_lines.copy())
                sampled += n
            output = ev.output(best_seqs)
        end = _one_subnet_state(*best, best_fit, rng)
        info = {"subnets_sampled": sampled, "params_digest": p.digest()}
        return finish(self, ev, timer, output, best_seqs, state=end, info=info)
