"""A comparison run's stages (legs) read back, in fitness evaluations: the best DTW after
each evaluation over the whole budget, and at a given evaluation."""

from __future__ import annotations

import numpy as np

from anmrehab.experiments.framework.history import at_cycle, stage_history

__all__ = ["leg_at", "leg_history"]


def leg_history(leg: dict) -> np.ndarray:
    """The best DTW after each evaluation of one stage (a leg) of a record, over its whole
    budget: a learner that stopped short of it (the ANM stops when the budget left might not
    hold a whole cycle) keeps its final value, as it spent nothing more."""
    h = stage_history(leg)
    n = max(int(leg.get("budget", h.size)), h.size)
    if h.size < n and h.size:
        h = np.concatenate([h, np.full(n - h.size, h[-1])])
    return h


def leg_at(leg: dict, evals: int) -> float:
    """Best fitness of a leg after ``evals`` evaluations (its final value past its end)."""
    return at_cycle(leg, evals, hold=True)
