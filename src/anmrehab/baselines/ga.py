"""A plain genetic algorithm: the ANM's evaluate–copy–mutate loop without the neurons.

This is the ablation that asks whether the cellular-automaton neurons add anything. The loop is
the ANM's cytoskeletal cycle (docs/model.md §7), acting directly on control points
(:mod:`anmrehab.baselines.controls`) instead of on neurons whose spike trains are decoded:

1. *Evaluate* every individual of the population.
2. *Copy the best*: a strictly better one becomes the elite (an equal DTW does not replace it,
   the elite is never lost); the elite is copied into every individual.
3. *Mutate* copies 1..S−1; copy 0 stays an unmutated copy of the elite.

How each ANM rate maps onto it:

=========================================  ==================================================
ANM (``ANMParams``)                          plain GA
=========================================  ==================================================
``n_subnets`` = 8 subnets                    population of 8 individuals
a neuron (32 per subnet)                     a control point (G × ``n_controls``: 4 × 8 = 32
                                             on the arm)
``p_neuron_mutation``: each neuron of a      each control point of a mutated copy is
mutated copy is mutated with p (0.4 when     mutated with p = ``p_gene`` = 0.4
the GA was written, 0.6 since; see below)
copy j mutates class (j + cycle) mod 4 of    copy j uses step class (j + generation) mod 4:
MAP, type, readin, readout                   a Gaussian step of σ = ``steps[class]`` (in units
                                             of the output range), clipped to [0, 1]
reference level: masks, ``p_mask_flip``,     none: there are no neurons to enable or disable,
``block`` cycles per level                   so every generation is a cytoskeletal-style one
initial population: random neurons           uniform random control points in [0, 1]
=========================================  ==================================================

``p_gene`` is the ANM's mutation rate at the time the GA was written. When the ANM's default
moved to 0.6 (with its time-aligned decoding, ``docs/deviations.md``) the GA kept 0.4, so that
tuning the ANM never changes its baseline (the ANM's is 0.4 again since
``docs/learner-screen.md``).

It re-evaluates the unmutated copy of the elite each generation (one of the 8 evaluations), as
the ANM did before ``skip_repeats``; the GA was written that way and is kept that way
(``docs/baselines.md``, "How fair is this?"). A warm start carries the population and
the elite; the elite is evaluated on the new task (the carry-over) and the generation counter
carries on, as the ANM's cycle counter does.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated

import numpy as np
from pydantic import Field

from anmrehab.anm import ANMParams
from anmrehab.baselines.base import (
    LEARNER,
    Evaluator,
    History,
    Timer,
    check_run_args,
    finish,
    register,
)
from anmrehab.baselines.controls import (
    DEFAULT_CONTROLS,
    Controls,
    decode_controls,
    interpolation_matrix,
)
from anmrehab.schema.base import Above, Real, option, validated

__all__ = ["GAState", "GeneticAlgorithm"]

#: σ of the four mutation classes, in units of each group's output range [default]: log-spaced
#: from fine to coarse, as the ANM's four classes range from a single MAP toggle to moving a
#: readin enzyme.
DEFAULT_STEPS = (0.02, 0.05, 0.15, 0.4)
#: One to 16 step sizes, each in (0, 10].
Steps = Annotated[tuple[Above[0, 10], ...], Field(min_length=1, max_length=16)]


@dataclass(frozen=True)
class GAState:
    """The GA between generations: population (S, G, K), elite (G, K), its fitness."""

    population: np.ndarray
    elite: np.ndarray
    elite_fitness: float
    generation: int


@register("ga", label="plain GA", colour="#2ca02c", cost_per_eval=0.2, options=("params",))
@validated(label="ga")
class GeneticAlgorithm:
    """The ANM's evolutionary loop on control points (see the module docstring)."""

    params: ANMParams = option(
        doc="The ANM's parameters; the population size is n_subnets.", factory=ANMParams
    )
    n_controls: Controls = option(DEFAULT_CONTROLS, "Control points per output group.")
    p_gene: Real[0, 1] = option(0.4, "Chance each control point of a mutated copy is mutated.")
    steps: Steps = option(
        DEFAULT_STEPS, "σ of the mutation classes, in units of each group's output range."
    )

    kind = LEARNER

    def run(self, task, budget, rng, *, start: History | None = None) -> History:
        check_run_args(self, task, budget, rng, start)
        ev = Evaluator(task, budget)
        s_pop = int(self.params.n_subnets)
        p_gene = float(self.p_gene)
        g, k = int(ev.n_groups), self.n_controls
        bounds = np.asarray(ev.output_bounds, float)
        w = interpolation_matrix(k, int(ev.n_out))
        steps = np.asarray(self.steps, float)

        def decode(u):
            return decode_controls(u, bounds, w)

        with Timer() as timer:
            if start is None:
                pop = rng.random((s_pop, g, k))
                elite, elite_fit, gen = pop[0].copy(), np.inf, 0
            else:
                st: GAState = start.state
                pop, elite, gen = st.population.copy(), st.elite.copy(), st.generation
                elite_fit = ev.carry(lambda: ev.fitness(decode(elite)))
            while ev.remaining > 0:
                # I. evaluate
                n = min(s_pop, ev.remaining)
                fits = np.array([ev.fitness(decode(pop[i])) for i in range(n)])
                b = int(np.argmin(fits))
                if fits[b] < elite_fit:  # an equal DTW does not replace the elite
                    elite, elite_fit = pop[b].copy(), float(fits[b])
                # II. copy the elite into every individual
                pop[:] = elite[None]
                # III. mutate copies 1..S-1, copy j with step class (j + generation) mod 4
                hit = rng.random((s_pop, g, k)) < p_gene
                noise = rng.standard_normal((s_pop, g, k))
                cls = (np.arange(s_pop) + gen) % steps.size
                sigma = steps[cls][:, None, None]
                hit[0] = False
                pop = np.clip(pop + hit * sigma * noise, 0.0, 1.0)
                gen += 1
            seqs = decode(elite)
            output = ev.output(seqs)
        end = GAState(pop, elite, float(elite_fit), gen)
        info = {"generations": gen - (0 if start is None else start.state.generation)}
        return finish(self, ev, timer, output, seqs, state=end, info=info)
