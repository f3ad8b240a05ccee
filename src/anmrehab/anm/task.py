"""The task interface the ANM learns against, and the output equations (Eq. 1, Eq. 2).

The learner knows nothing of arms or patients. A task gives it:

- ``input_points`` (N_in, 3): the input trajectory, and ``input_bounds`` (2, 3): the fixed
  per-axis bounds used to normalise it (the same across tasks, so transfer sees one encoding);
- ``n_groups`` (G) output sequences of ``n_out`` samples each, through the ``sigmoid``
  (Eq. 1 or Eq. 2), within ``output_bounds`` (G, 2), with a ``rest`` value per group;
- ``fitness(seqs)``: the number to minimise (DTW against the target) for one (G, n_out)
  array of output sequences, and ``output(seqs)``: the learned (n_out, 3) trajectory.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

__all__ = ["EQ1", "EQ2", "Sigmoid", "Task"]


@dataclass(frozen=True)
class Sigmoid:
    """``value(t) = scale / (1 + exp(−gain · (t − 0.5) · 2)) + offset``, t in [0, 1]."""

    scale: float
    gain: float
    offset: float

    def __call__(self, t):
        return self.scale / (1.0 + np.exp(-self.gain * (np.asarray(t) - 0.5) * 2.0)) + self.offset


#: Eq. 1: robot-arm motor angle in degrees (the minus signs the printed text lost restored).
EQ1 = Sigmoid(250.0, 3.0, -100.0)
#: Eq. 2: Toronto coordinate in metres.
EQ2 = Sigmoid(2.7, 2.0, -2.0)


@runtime_checkable
class Task(Protocol):
    name: str
    input_points: np.ndarray
    input_bounds: np.ndarray
    n_groups: int
    n_out: int
    sigmoid: Sigmoid
    output_bounds: np.ndarray
    rest: np.ndarray

    def fitness(self, seqs: np.ndarray) -> float: ...

    def output(self, seqs: np.ndarray) -> np.ndarray: ...
