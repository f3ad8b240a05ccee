"""The bounds of the command line's counts, sizes and seeds: plain numbers, so that the options
modules (which import click only) declare them with click's own types (``click.IntRange``),
and ``docs/parameters.md`` lists them.

Each bound is generous for research use and small enough that nothing past it reaches NumPy,
numba or the operating system: a count of runs or rows that could not be held in memory, a
seed NumPy would not take, a worker count no machine has.
"""

from __future__ import annotations

__all__ = ["LIMITS", "LONG_WORK_H", "Limit"]

#: Work estimated to take longer than this many hours is refused unless ``--yes`` is given.
LONG_WORK_H = 1.0


class Limit:
    """One option's bounds: ``lo``, ``hi`` and what the bound protects."""

    def __init__(self, lo: int, hi: int, why: str):
        self.lo, self.hi, self.why = lo, hi, why


#: ``--option`` (of every command that has it) → its bounds.
LIMITS = {
    "--seed": Limit(0, 2**63 - 1, "a 64-bit seed for NumPy's SeedSequence"),
    "--seeds": Limit(1, 1000, "seeds 0..K-1 of a reproduction; each seed adds every run again"),
    "--cycles": Limit(1, 10**9, "cycles of one learning run (a time estimate comes first)"),
    "--workers": Limit(1, 1024, "local worker processes (capped at the cores)"),
    "--max-rows": Limit(2, 10**7, "rows of a trajectory file (memory and DTW time)"),
    "--radius": Limit(1, 10**4, "FastDTW's search radius"),
    "--k": Limit(1, 100, "clusters of healthy participants"),
    "--stages": Limit(1, 100, "intermediate trajectories of a plan (the paper uses 2)"),
    "--evals": Limit(1, 10**6, "fitness evaluations per stage of a plan"),
}


def bounds(option: str) -> dict:
    """``{"min": lo, "max": hi}`` of ``option``, for ``click.IntRange(**bounds(option))``."""
    lim = LIMITS[option]
    return {"min": lim.lo, "max": lim.hi}
