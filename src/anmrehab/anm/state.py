"""The learner's state: everything the ANM is, apart from its parameters and its task.

:class:`ANMState` holds every subnet's genome, the spike cache, the high-level masks, the elite
and its fitness, the cycle count, the random generator and the histories; a checkpoint
(:mod:`anmrehab.anm.checkpoint`) is this state written out. :func:`level_of` says which of
the two levels learns in a cycle (docs/model.md §7).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from anmrehab.anm.genome import Genome

__all__ = ["CYTOSKELETAL", "LEVELS", "REFERENCE", "ANMState", "level_of"]

CYTOSKELETAL = "cytoskeletal"
REFERENCE = "reference"
LEVELS = (CYTOSKELETAL, REFERENCE)


@dataclass
class ANMState:
    """Everything the learner is: genomes, spike cache, masks, elite, cycle count, RNG."""

    genome: Genome  # (S, M, G, G) arrays
    raster: np.ndarray  # (S, M, T) uint8: the spike cache, one row per neuron
    elite: Genome  # (M, G, G) arrays
    elite_raster: np.ndarray  # (M, T)
    elite_fitness: float
    masks: np.ndarray  # (H, M) bool: the high-level reference neurons
    mask: np.ndarray  # (M,) bool: the best mask, the enabled bundles
    cycle: int  # cycles completed
    input_lines: np.ndarray  # (N, 3) the encoded input the cache was computed for
    rng: np.random.Generator
    history_fitness: list[float] = field(default_factory=list)
    history_level: list[str] = field(default_factory=list)
    carry_over: list[tuple[int, float]] = field(default_factory=list)  # (cycle, DTW) per switch
    # the timing offsets (steps each neuron's train is moved as it is decoded; docs/model.md
    # §6): (S, M) and the elite's (M,) int64; None: all 0 (ANM fills them in)
    offset: np.ndarray | None = None
    elite_offset: np.ndarray | None = None

    def fill_offsets(self) -> None:
        """Zero offsets where none are held (a state made without them)."""
        s, m = self.raster.shape[:2]
        if self.offset is None:
            self.offset = np.zeros((s, m), np.int64)
        if self.elite_offset is None:
            self.elite_offset = np.zeros(m, np.int64)


def level_of(cycle: int, block: int, reference_block: int | None = None) -> str:
    """The level that learns in ``cycle`` (0-based): ``block`` cytoskeletal cycles, then
    ``reference_block`` reference cycles (``block`` when None), and so on."""
    ref = block if reference_block is None else reference_block
    return CYTOSKELETAL if cycle % (block + ref) < block else REFERENCE
