"""Input encoding (docs/model.md §4); the output decoding (§5; the paper's Eq. 1 and Eq. 2)
lives in :mod:`anmrehab.anm.decoding` (the reference) and :mod:`anmrehab.anm.decoder` (numba).

**Streaming input.** Each axis of the input trajectory is normalised to [0, 1] with fixed
bounds and quantised into ``levels`` levels, which gives ``3 · levels`` input lines
(line = axis · levels + level). Point k is presented at step ``k · Δ_in``: its three lines are
active at that step.

The decoding's names are re-exported here.
"""

from __future__ import annotations

import numpy as np

from anmrehab.anm.decoder import Decoder, decode_subnet
from anmrehab.anm.decoding import decode_reference, spike_times
from anmrehab.errors import ShapeError

__all__ = ["Decoder", "decode_reference", "decode_subnet", "encode_input", "spike_times"]


def encode_input(points: np.ndarray, bounds: np.ndarray, levels: int) -> np.ndarray:
    """(N, 3) points → (N, 3) int64 input line ids (axis · levels + level)."""
    pts = np.asarray(points, dtype=np.float64)
    b = np.asarray(bounds, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise ShapeError(f"input trajectory must be (N, 3), got {pts.shape}")
    if b.shape != (2, 3) or not np.all(b[1] > b[0]):
        raise ShapeError(f"input bounds must be (2, 3) with hi > lo, got {b.tolist()}")
    u = np.clip((pts - b[0]) / (b[1] - b[0]), 0.0, 1.0)
    level = np.minimum((u * levels).astype(np.int64), levels - 1)
    return level + levels * np.arange(3, dtype=np.int64)[None, :]
