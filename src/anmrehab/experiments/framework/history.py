"""Best-so-far histories in records: stored by their change points, read back at a cycle.

A stage record keeps ``history`` as :func:`encode_history` points and its length as ``cycles``
(the ANM engine) or ``n_evals`` (the other learners).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

__all__ = ["at_cycle", "decode_history", "encode_history", "stage_history"]


def encode_history(history: Sequence[float]) -> list[list]:
    """A best-so-far history as its change points ``[[index, value], ...]`` (lossless).

    Best-DTW histories are flat most of the time, so this is far smaller than the full list.
    """
    out: list[list] = []
    for i, v in enumerate(history):
        if not out or v != out[-1][1]:
            out.append([i, float(v)])
    return out


def decode_history(points: Sequence[Sequence], n: int) -> np.ndarray:
    """The full length-``n`` history back from :func:`encode_history`'s change points."""
    h = np.empty(n)
    for k, (i, v) in enumerate(points):
        end = points[k + 1][0] if k + 1 < len(points) else n
        h[int(i) : int(end)] = v
    return h


def _length(stage_record: dict) -> int:
    return int(stage_record["cycles"] if "cycles" in stage_record else stage_record["n_evals"])


def stage_history(stage_record: dict) -> np.ndarray:
    """The full best-DTW history of one stage of a record (per cycle, or per evaluation)."""
    return decode_history(stage_record["history"], _length(stage_record))


def at_cycle(stage_record: dict, cycle: int, *, hold: bool = False) -> float:
    """The best DTW after ``cycle`` cycles (or evaluations) of the stage, 1-based.

    NaN outside the stage, or with ``hold`` its final value past its end (a learner that
    stopped early, or a bound that makes one evaluation).
    """
    pts = stage_record["history"]
    n = _length(stage_record)
    if hold:
        cycle = min(int(cycle), n)
    if not 1 <= cycle <= n:
        return math.nan
    value = math.nan
    for i, v in pts:
        if i <= cycle - 1:
            value = v
        else:
            break
    return float(value)
