"""What the comparison's table builders read: the suites, the context of one comparison
(:class:`Comparison`), the designs' fixed choices and the evaluations an ANM cycle counts."""

from __future__ import annotations

from dataclasses import dataclass, field

from anmrehab.anm import ANMParams
from anmrehab.data.trsp import N_POINTS as TRSP_POINTS
from anmrehab.errors import OptionError
from anmrehab.experiments.world import movements as world

__all__ = ["K_INTERMEDIATE", "SOURCE", "SUITES", "Comparison", "evals_per_cycle", "points"]

SUITES = ("world", "toronto")
SOURCE = world.ALL4  # Table 8's source (experiments/world/transfer.py)
#: Intermediate trajectories of the progressive design [paper: 2, path1 and path2].
K_INTERMEDIATE = 2


@dataclass
class Comparison:
    """The comparison's own context (``RunPlan.context``): the suite, fitness evaluations per
    ANM cycle, the progressive pairs (name, input, target) and where the data came from."""

    suite: str
    per_cycle: int
    pairs: list[dict] = field(default_factory=list)
    data: dict = field(default_factory=dict)


def points(suite: str) -> int:
    """Points of a trajectory in ``suite`` (a DTW over them is its DTW per point)."""
    return world.N_POINTS if suite == "world" else TRSP_POINTS


def evals_per_cycle(params: ANMParams) -> int:
    """Fitness evaluations of one ANM cycle; budgets are cycles × this."""
    if params.n_subnets != params.n_high_level:
        raise OptionError(
            "compare counts budgets as cycles × evaluations per cycle, which needs "
            f"n_subnets == n_high_level (got {params.n_subnets} and {params.n_high_level})"
        )
    return int(params.n_subnets)
