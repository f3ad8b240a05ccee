"""Control points: the search space of CMA-ES and the plain genetic algorithm.

Both optimise the same output as the ANM, the task's G output sequences of ``n_out`` samples
(motor angles on the arm, coordinates on a Cartesian task), through ``K`` control points per
group in normalised coordinates ``u`` in [0, 1]. A group's sequence is

    value(j) = lo + (hi − lo) · interp(j / (n_out − 1); k / (K − 1), u_k),   j = 0..n_out−1,

linear interpolation between control points spread evenly over the window, mapped onto the
task's ``output_bounds`` (lo, hi) per group. With the ANM's default ``output_range="task"`` the
ANM's outputs span exactly these bounds, so the three learners can reach the same sequences
(up to the shape the K points allow).
"""

from __future__ import annotations

import numpy as np

from anmrehab.anm.decoding import interpolation_matrix as anm_interpolation_matrix
from anmrehab.schema.base import Count, check_value

__all__ = [
    "DEFAULT_CONTROLS",
    "Controls",
    "check_controls",
    "decode_controls",
    "interpolation_matrix",
]

#: Control points per output group [default]: 8, as many as the ANM has neurons per group on
#: the arm (32 neurons / 4 motors), so the GA's genes and the ANM's neurons are equally many.
DEFAULT_CONTROLS = 8
#: Control points per output group: at least 2 (a line), at most 1000.
Controls = Count[2, 1000]


def check_controls(k) -> int:
    """``k`` checked as a count of control points (:data:`Controls`)."""
    return check_value(Controls, k, "n_controls")


def interpolation_matrix(n_controls: int, n_out: int) -> np.ndarray:
    """(K, n_out) weights W with ``sequence = u @ W`` for control values ``u`` (…, K): the
    same linear interpolation the ANM's ``decode="controls"``/``"time"`` use."""
    return anm_interpolation_matrix(check_controls(n_controls), int(n_out))


def decode_controls(u: np.ndarray, bounds: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """(G, K) normalised controls → (G, n_out) sequences within ``bounds`` (G, 2)."""
    u = np.clip(np.asarray(u, dtype=np.float64), 0.0, 1.0)
    b = np.asarray(bounds, dtype=np.float64)
    lo, span = b[:, :1], (b[:, 1] - b[:, 0])[:, None]
    return np.ascontiguousarray(lo + span * (u @ weights))
