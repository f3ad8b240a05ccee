"""Two-level evolutionary learning of the ANM system (docs/model.md §7; the paper's §2, Fig. 3).

The learner has explicit state (:class:`ANMState`) and one method that advances it by a cycle
(:meth:`ANM.step`). We chose a stateful object holding an explicit, checkpointable state over
a pure ``ask/tell`` pair: a cycle's evaluation is a handful of cheap calls into the task, and
keeping the spike cache beside the genomes avoids copying ~60 kB of arrays per cycle. Every bit
of state lives in :class:`ANMState`; :mod:`anmrehab.anm.checkpoint` writes it out whole.

A **cycle** at the active level does: evaluate, copy the best, mutate.

- *Cytoskeletal cycle*: evaluate every subnet under the current best mask; a strictly better
  one becomes the elite; copy the elite into every subnet; subnet 0 stays an unmutated copy and
  copy j mutates class (j + cycle) mod 4, each of its neurons with p = ``p_neuron_mutation``;
  with ``shift_steps`` > 0, class (j + cycle) mod 5, the fifth being *timing* (a neuron's
  spike train moved by a few steps as it is decoded: its offset, kept beside its genome).
- *Reference cycle*: evaluate every high-level neuron's mask on the elite; a strictly better
  mask becomes the best; copy it to every high-level neuron and mutate all copies but one.

Levels alternate: ``params.block`` cytoskeletal cycles, then ``params.reference_block``
reference cycles, and so on. The elite is never
lost, so the best fitness never rises from one cycle to the next.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from anmrehab.anm.checkpoint import load_checkpoint, save_checkpoint
from anmrehab.anm.encoding import Decoder, encode_input
from anmrehab.anm.genome import random_genome
from anmrehab.anm.mutation import (
    UNIFORMS_PER_NEURON,
    breed,
    mutate_masks,
    n_classes,
    shift_offsets,
)
from anmrehab.anm.params import ANMParams
from anmrehab.anm.simulation import Automaton
from anmrehab.anm.state import CYTOSKELETAL, LEVELS, REFERENCE, ANMState, level_of
from anmrehab.anm.task import Task
from anmrehab.errors import OptionError, ShapeError

__all__ = ["ANM", "LEVELS", "ANMState", "level_of", "make_rng"]

#: "Which trains differ from the elite's is not known": the decoder compares them.
_UNKNOWN = np.zeros((0, 0), np.bool_)


class ANM:
    """The artificial neuromolecular system learning one task at a time.

    ``rng`` is a :class:`numpy.random.Generator`; pass ``seed`` instead to build
    ``Generator(PCG64(SeedSequence(seed)))``. Nothing touches NumPy's global RNG.
    """

    def __init__(
        self,
        task: Task,
        params: ANMParams | None = None,
        *,
        rng: np.random.Generator | None = None,
        seed: int | None = None,
        parallel: bool = False,
        use_cache: bool = True,
        state: ANMState | None = None,
        transfer: bool = False,
    ):
        self.params = params if params is not None else ANMParams()
        self.parallel = parallel
        self.use_cache = use_cache
        self._auto = Automaton(self.params, parallel=parallel, incremental=use_cache)
        self._elite_out: np.ndarray | None = None  # the elite's output under the best mask
        self._outs: np.ndarray | None = None  # the candidates' outputs of the last cycle
        self._same: np.ndarray | None = None
        self._classes: list[np.ndarray] = []  # the class each copy mutates, by cycle mod 4 (5)
        self._touched = np.zeros((0, 0), np.bool_)
        self._differs_known = False  # the Automaton knows which trains differ from the elite's
        self._stale = np.zeros((0, 0), np.bool_)  # subnets' neurons that differ from the elite
        self._all_stale = True  # … or all of them (a new state, task or input)
        self._elite_trains = np.zeros((0, 0), np.bool_)
        self._uniforms = np.zeros((0, 0, UNIFORMS_PER_NEURON))  # a cycle's draws, reused
        if state is not None:
            state.fill_offsets()
            self.state = state
            self.task = None
            self.set_task(task, record=transfer)
            return
        if rng is None:
            if seed is None:
                raise OptionError("ANM needs a numpy Generator (rng=...) or a seed (seed=...)")
            rng = make_rng(seed)
        elif not isinstance(rng, np.random.Generator):
            raise OptionError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
        self._check_task(task)
        p = self.params
        m = p.neurons_per_subnet
        lines = encode_input(task.input_points, task.input_bounds, p.levels)
        t_steps = p.window(lines.shape[0])
        genome = random_genome(p, rng)
        if p.initial_mask == "ones":
            masks = np.ones((p.n_high_level, m), np.bool_)
        else:
            masks = rng.random((p.n_high_level, m)) < 0.5
        self.state = ANMState(
            genome=genome,
            raster=np.zeros((p.n_subnets, m, t_steps), np.uint8),
            elite=genome[0].copy(),
            elite_raster=np.zeros((m, t_steps), np.uint8),
            elite_fitness=math.inf,
            masks=masks,
            mask=masks[0].copy(),
            cycle=0,
            input_lines=lines,
            rng=rng,
        )
        self.state.fill_offsets()
        self.task = task
        self._decoder = self._make_decoder(task)
        self._simulate(np.ones((p.n_subnets, m), np.bool_))
        self._auto.follow(self.state.elite, lines, self.state.elite_raster)

    # ------------------------------------------------------------------ task handling
    def _check_task(self, task: Task) -> None:
        p = self.params
        g = int(task.n_groups)
        if g < 1 or p.neurons_per_subnet % g != 0:
            raise OptionError(
                f"task {task.name!r} has {g} output groups, but {p.neurons_per_subnet} neurons "
                f"per subnet do not split into {g} equal groups; set neurons_per_subnet to a "
                f"multiple of {g} (e.g. 33 for 3 groups)"
            )
        b = np.asarray(task.output_bounds)
        if b.shape != (g, 2):
            raise ShapeError(f"task {task.name!r}: output_bounds must be ({g}, 2), got {b.shape}")
        if int(task.n_out) < 2:
            raise OptionError(f"task {task.name!r}: n_out must be ≥ 2, got {task.n_out}")

    def _make_decoder(self, task: Task) -> Decoder:
        return Decoder(
            self.params,
            task.sigmoid,
            np.asarray(task.output_bounds, float),
            np.asarray(task.rest, float),
            int(task.n_out),
        )

    def set_task(self, task: Task, *, record: bool = True) -> float:
        """Switch to ``task`` (transfer, cross-task, a progressive stage); return carry-over.

        Sets the new target, re-encodes the input (re-simulating every neuron if any input
        line changed), and re-evaluates the elite on the new task: a stale fitness from the
        old task would reject every challenger. The cycle counter carries on.
        """
        self._check_task(task)
        st = self.state
        p = self.params
        lines = encode_input(task.input_points, task.input_bounds, p.levels)
        self.task = task
        self._decoder = self._make_decoder(task)
        self._forget_outputs()
        if lines.shape != st.input_lines.shape or not np.array_equal(lines, st.input_lines):
            st.input_lines = lines
            t_steps = p.window(lines.shape[0])
            s, m = st.raster.shape[:2]
            st.raster = np.zeros((s, m, t_steps), np.uint8)
            st.elite_raster = np.zeros((m, t_steps), np.uint8)
            self._simulate(np.ones((s, m), np.bool_))
            self._simulate_elite()
        self._auto.follow(st.elite, st.input_lines, st.elite_raster)
        if math.isfinite(st.elite_fitness) or st.cycle > 0:
            st.elite_fitness = self._fitness(st.elite_raster, st.mask, st.elite_offset)
        if record:
            st.carry_over.append((st.cycle, st.elite_fitness))
        return st.elite_fitness

    # ------------------------------------------------------------------ simulation
    def _simulate(self, which: np.ndarray) -> int:
        st = self.state
        return self._auto.simulate(st.genome, which, st.input_lines, st.raster)

    def _simulate_elite(self) -> None:
        st = self.state
        raster = st.elite_raster[None]
        self._auto.simulate(
            st.elite[None], np.ones(raster.shape[:2], np.bool_), st.input_lines, raster
        )

    # ------------------------------------------------------------------ evaluation
    def sequences(
        self, raster: np.ndarray, mask: np.ndarray, offsets: np.ndarray | None = None
    ) -> np.ndarray:
        """Decoded (G, n_out) output sequences of one subnet's raster under ``mask``, each
        train moved by its timing ``offsets`` (none: unmoved)."""
        return self._decoder(raster, mask, offsets=offsets)

    def _fitness(self, raster: np.ndarray, mask: np.ndarray, offsets=None) -> float:
        return float(self.task.fitness(self._decoder(raster, mask, offsets=offsets)))

    def _forget_outputs(self) -> None:
        """The decoded outputs kept between cycles are stale (a new task or decoder)."""
        self._elite_out = None
        self._outs = None
        self._differs_known = False
        self._all_stale = True

    def _elite_output(self) -> np.ndarray:
        """The elite's decoded output under the best mask, decoded once per change of either."""
        if self._elite_out is None:
            st = self.state
            self._elite_out = self._decoder(st.elite_raster, st.mask, offsets=st.elite_offset)
        return self._elite_out

    def _scores(
        self, rasters: np.ndarray, masks: np.ndarray, differs: np.ndarray, offsets: np.ndarray
    ):
        """Fitness of each candidate: ``rasters[i]`` under ``masks[i]`` with timing
        ``offsets[i]`` (one raster, mask or offsets row is shared by all; ``differs``: which
        trains may differ from the elite's, see
        :func:`~anmrehab.anm.decoder.decode_candidates`). A group unchanged from the elite's
        (the same enabled spike trains and offsets, the same mask bits) takes the elite's
        decoded output instead of being decoded again. With ``skip_repeats``, an output
        identical to the elite's is given the elite's known fitness without scoring it again
        (the fitness is a function of the output alone), so it costs no fitness evaluation."""
        st = self.state
        known = self.params.skip_repeats and math.isfinite(st.elite_fitness)
        n = max(rasters.shape[0], masks.shape[0])
        if self._outs is None or self._outs.shape[0] < n:
            self._outs = np.empty((n, self._decoder.n_groups, self._decoder.n_out))
            self._same = np.empty(n, np.bool_)
        outs, same = self._outs[:n], self._same[:n]
        self._decoder.candidates(
            rasters,
            masks,
            differs,
            st.elite_raster,
            st.mask,
            self._elite_output(),
            outs,
            same,
            offsets,
            st.elite_offset,
        )
        fits = np.empty(n)
        fitness = self.task.fitness
        elite_fitness = st.elite_fitness
        for i, repeat in enumerate(same.tolist()):
            fits[i] = elite_fitness if known and repeat else float(fitness(outs[i]))
        return fits

    def best_sequences(self) -> np.ndarray:
        """The elite's output sequences (e.g. motor angles) under the best mask."""
        st = self.state
        return self.sequences(st.elite_raster, st.mask, st.elite_offset)

    def best_output(self) -> np.ndarray:
        """The elite's learned (n_out, 3) trajectory."""
        return np.asarray(self.task.output(self.best_sequences()))

    # ------------------------------------------------------------------ one cycle
    @property
    def level(self) -> str:
        """The level the next cycle will run at."""
        return level_of(self.state.cycle, self.params.block, self.params.reference_block)

    def step(self) -> float:
        """Run one cycle at the active level; return the best fitness after it."""
        if self.level == CYTOSKELETAL:
            self._cytoskeletal_cycle()
            lvl = CYTOSKELETAL
        else:
            self._reference_cycle()
            lvl = REFERENCE
        st = self.state
        st.cycle += 1
        st.history_fitness.append(st.elite_fitness)
        st.history_level.append(lvl)
        return st.elite_fitness

    def _cytoskeletal_cycle(self) -> None:
        st, p = self.state, self.params
        n_sub, m = st.raster.shape[:2]
        # I. evaluate every subnet under the best mask
        differs = self._auto.differs if self._differs_known else _UNKNOWN
        fits = self._scores(st.raster, st.mask[None], differs, st.offset)
        b = int(fits.argmin())
        improved = bool(fits[b] < st.elite_fitness)  # an equal DTW does not replace the elite
        if improved:
            st.elite = st.genome[b].copy()
            st.elite_raster = st.raster[b].copy()
            st.elite_fitness = float(fits[b])
            st.elite_offset = st.offset[b].copy()
            self._elite_out = self._outs[b].copy()
            self._auto.follow(st.elite, st.input_lines, st.elite_raster)
        # II. copy the elite (and its spike trains) into every subnet: only the neurons that
        # differ from it, those mutated in the last cytoskeletal cycle (and, with a new
        # elite, those it was mutated in); everything the first time
        n_cls = n_classes(p.shift_steps)
        if self._touched.shape != (n_sub, m) or len(self._classes) != n_cls:
            self._touched = np.zeros((n_sub, m), np.bool_)
            self._changed = np.zeros((n_sub, m, 4), np.uint64)
            self._stale = np.ones((n_sub, m), np.bool_)
            self._classes = [  # copy 0 is not mutated
                np.array([-1] + [(j + c) % n_cls for j in range(1, n_sub)], np.int64)
                for c in range(n_cls)
            ]
        elif self._all_stale:
            self._stale[:] = True
        else:
            np.copyto(self._stale, self._touched)
            if improved:
                self._stale |= self._touched[b]
        self._all_stale = False
        # III. mutate copies 1..S-1, copy j in class (j + cycle) mod 4 (mod 5 with timing)
        classes = self._classes[st.cycle % n_cls]
        uniforms = self._uniforms
        if uniforms.shape[:2] != (n_sub, m):
            uniforms = self._uniforms = np.empty((n_sub, m, UNIFORMS_PER_NEURON))
        st.rng.random(out=uniforms)  # the same draws as rng.random((n_sub, m, U))
        touched = self._touched
        touched[:] = False
        g, e = st.genome, st.elite
        breed(
            g.ctype,
            g.map_h,
            g.map_v,
            g.readin,
            g.readout,
            e.ctype,
            e.map_h,
            e.map_v,
            e.readin,
            e.readout,
            self._stale,
            classes,
            uniforms,
            p.p_neuron_mutation,
            p.n_lines,
            touched,
            self._changed,
        )
        if p.shift_steps > 0:  # the timing class: offsets, not genomes (nothing to simulate)
            shift_offsets(
                st.offset,
                st.elite_offset,
                classes,
                uniforms,
                p.p_neuron_mutation,
                p.shift_steps,
                p.shift_max,
            )
        if not self.use_cache:  # re-simulate everyone: slower, and the same result
            touched[:] = True
        self._auto.offspring(
            g, touched, self._changed, self._stale, e, st.elite_raster, st.input_lines, st.raster
        )
        self._differs_known = self._auto.differs.shape == touched.shape

    def _reference_cycle(self) -> None:
        st, p = self.state, self.params
        # I. evaluate each high-level neuron's mask on the elite (its trains are cached)
        m = st.elite_raster.shape[0]
        if self._elite_trains.shape != (1, m):
            self._elite_trains = np.zeros((1, m), np.bool_)  # the candidates' trains: the elite's
        fits = self._scores(
            st.elite_raster[None], st.masks, self._elite_trains, st.elite_offset[None]
        )
        b = int(fits.argmin())
        if fits[b] < st.elite_fitness:
            st.mask = st.masks[b].copy()
            st.elite_fitness = float(fits[b])
            self._elite_out = self._outs[b].copy()
        # II + III. copy the best mask to every high-level neuron and mutate all but one
        mutate_masks(st.masks, st.mask, p.p_mask_flip, st.rng)

    # ------------------------------------------------------------------ many cycles
    def run(self, n_cycles: int, callback: Callable[[ANM], object] | None = None) -> list[float]:
        """Run ``n_cycles`` cycles; call ``callback(self)`` after each. Returns the history."""
        if n_cycles < 0:
            raise OptionError(f"n_cycles must be ≥ 0, got {n_cycles}")
        for _ in range(n_cycles):
            self.step()
            if callback is not None:
                callback(self)
        return list(self.state.history_fitness)

    # ------------------------------------------------------------------ checkpoints
    def save(self, path) -> None:
        """Write the whole state to ``path`` atomically (see :mod:`anmrehab.anm.checkpoint`)."""
        save_checkpoint(path, self.state, self.params, task_name=getattr(self.task, "name", ""))

    @classmethod
    def load(
        cls, path, task: Task, params: ANMParams | None = None, *, transfer: bool = False, **kw
    ) -> ANM:
        """Start from a checkpoint on ``task``.

        With ``transfer=False`` this resumes an interrupted run (same task). With
        ``transfer=True`` it is transfer learning: the saved state starts a new task, and the
        carry-over DTW (the transferred elite on the new task, before any cycle) is recorded.
        If ``params`` is given it must equal the checkpoint's, or :class:`CheckpointError`
        says which fields differ.
        """
        state, stored = load_checkpoint(path, params)
        return cls(task, stored, state=state, transfer=transfer, **kw)


def make_rng(seed: int) -> np.random.Generator:
    """``Generator(PCG64(SeedSequence(seed)))`` for a non-negative integer seed."""
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise OptionError(f"seed must be a non-negative integer, got {seed!r}")
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(int(seed))))
