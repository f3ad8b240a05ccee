"""Which automaton kernel simulates what: the learner's one door to the cellular automaton.

:class:`Automaton` fills the spike cache (:class:`~anmrehab.anm.state.ANMState` ``raster``):

- :meth:`Automaton.simulate`: neurons from rest (a new population, a new input, or every
  neuron when the cache is off): the word-set kernel
  (:mod:`anmrehab.anm.cytoskeleton_bits`) on grids of up to 64 sites, else the event-driven
  kernel (:mod:`anmrehab.anm.cytoskeleton`), spread over threads with ``parallel``;
- :meth:`Automaton.offspring`: a cycle's mutated neurons, each re-simulated only where it can
  differ from the elite's neuron it was copied from (:mod:`anmrehab.anm.incremental`), from
  the elite's recorded states. It keeps that record in step with the elite
  (:meth:`Automaton.follow`): built whole for a new population, a new input or a loaded
  checkpoint (a checkpoint does not hold it), and for the neurons that changed when a new
  elite is chosen.

Every path gives the same spike trains (tests hold them to the readable reference,
:mod:`anmrehab.anm.cytoskeleton_reference`, and to each other, cycle by cycle).
"""

from __future__ import annotations

import numpy as np

from anmrehab.anm.cytoskeleton import rule_args, simulate_population, simulate_population_parallel
from anmrehab.anm.cytoskeleton_bits import energy_planes, fits, simulate_population_bits
from anmrehab.anm.genome import Genome
from anmrehab.anm.incremental import BLOCK, record_elite, resimulate_offspring, tables_for
from anmrehab.anm.params import ANMParams

__all__ = ["Automaton"]


class Automaton:
    """The kernels for one parameter set, and the elite's record.

    ``parallel`` spreads simulations from rest over threads (the event-driven kernel; the
    same results). ``incremental=False`` simulates every mutated neuron from rest instead
    of re-simulating it from the elite's record (the same results, slower; for checks).
    """

    def __init__(self, params: ANMParams, *, parallel: bool = False, incremental: bool = True):
        self.params = params
        self.rules = rule_args(params)
        self.words = fits(params)
        self.parallel = parallel
        self.incremental = bool(incremental) and self.words
        self.n_planes = energy_planes(params)
        self._elite: Genome | None = None  # the genome the record describes
        self._lines: np.ndarray | None = None
        self.record: np.ndarray | None = None  # (M, 1 + B, T) uint64
        self.summary: np.ndarray | None = None  # (M, ceil(T / BLOCK), 2) uint64
        self.record_raster: np.ndarray | None = None  # (M, T) uint8: the elite's own trains
        self.tables: tuple | None = None  # the elite's neurons' static tables
        self._ready = False  # the record's trains are the spike cache's copy of the elite's
        #: (S, M): whether each neuron's train may differ from the elite's after
        #: :meth:`offspring`; (0, 0) when not known.
        self.differs = np.zeros((0, 0), np.bool_)

    # ------------------------------------------------------------------ from rest
    def simulate(self, genome: Genome, which: np.ndarray, lines: np.ndarray, raster: np.ndarray):
        """Simulate the neurons ``(s, n)`` with ``which[s, n]`` from rest into ``raster``."""
        if self.parallel:
            kernel = simulate_population_parallel
        elif self.words:
            kernel = simulate_population_bits
        else:
            kernel = simulate_population
        return kernel(*genome.arrays(), which, lines, *self.rules, raster)

    # ------------------------------------------------------------------ the elite's record
    def follow(self, elite: Genome, lines: np.ndarray, elite_raster: np.ndarray) -> int:
        """Keep the record in step with ``elite`` (M, G, G) on input ``lines``: record the
        neurons whose genome differs from the recorded one (all of them for a new input or
        the first time). ``elite_raster`` is the spike cache's copy of the elite's trains
        (the same as the record's, unless the elite was never evaluated). Returns the number
        of neurons recorded."""
        if not self.incremental:
            return 0
        m, steps = elite.ctype.shape[0], self.params.window(lines.shape[0])
        fresh = (
            self.record is None
            or self.record.shape[::2] != (m, steps)
            or self._lines is None
            or not np.array_equal(self._lines, lines)
        )
        if fresh:
            self.record = np.zeros((m, 1 + self.n_planes, steps), np.uint64)
            self.summary = np.zeros((m, -(-steps // BLOCK), 2), np.uint64)
            self.record_raster = np.zeros((m, steps), np.uint8)
            self.tables = tables_for(m, self.params.grid**2)
            which = np.ones(m, np.bool_)
        else:
            which = np.zeros(m, np.bool_)
            for a, b in zip(elite.arrays(), self._elite.arrays()):
                which |= (a != b).reshape(m, -1).any(axis=1)
            if not which.any():
                self._ready = np.array_equal(self.record_raster, elite_raster)
                return 0
        record_elite(
            *elite.arrays(),
            which,
            lines,
            *self.rules,
            self.record_raster,
            self.record,
            self.summary,
            self.tables,
        )
        self._elite = elite.copy()
        self._lines = lines.copy()
        self._ready = np.array_equal(self.record_raster, elite_raster)
        return int(which.sum())

    # ------------------------------------------------------------------ one cycle's copies
    def offspring(
        self,
        genome: Genome,
        touched: np.ndarray,
        changed: np.ndarray,
        stale: np.ndarray,
        elite: Genome,
        elite_raster: np.ndarray,
        lines: np.ndarray,
        raster: np.ndarray,
    ):
        """A cycle's spike cache: the mutated neurons ``touched`` (copies of ``elite``'s,
        mutated; the words of their changed sites in ``changed``, as the mutation reports
        them) simulated into ``raster``, and the rows ``stale`` among the others set to the
        cache's copy of the elite's trains, ``elite_raster`` (the others hold it already).
        Returns the steps simulated (incremental) or the neurons (from rest). The record
        must follow ``elite`` on ``lines`` (:meth:`follow`). Afterwards :attr:`differs`
        says which trains differ from ``elite_raster``, where known."""
        if not self.incremental:
            self.differs = np.zeros((0, 0), np.bool_)
            raster[stale] = np.broadcast_to(elite_raster, raster.shape)[stale]
            return self.simulate(genome, touched, lines, raster)
        if self.differs.shape != touched.shape:
            self.differs = np.zeros(touched.shape, np.bool_)
        return resimulate_offspring(
            genome.ctype,
            genome.map_h,
            genome.map_v,
            genome.readin,
            genome.readout,
            touched,
            changed,
            stale,
            elite.ctype,
            elite.readin,
            self.record,
            self.summary,
            self.record_raster,
            self.tables,
            lines,
            *self.rules,
            elite_raster,
            self._ready,
            raster,
            self.differs,
        )
