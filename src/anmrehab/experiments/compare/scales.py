"""Named scales of the comparison with the baselines: budgets in ANM cycles (turned into
fitness evaluations, :func:`evals_per_cycle` per cycle) and what to run."""

from __future__ import annotations

from dataclasses import dataclass

from anmrehab.anm import ANMParams
from anmrehab.errors import OptionError
from anmrehab.experiments import world
from anmrehab.experiments.framework.scale import Scale, ScaleRegistry, reduced_anm

__all__ = ["PAPER_PAIRS", "SCALES", "CompareScale", "evals_per_cycle", "get_scale"]


@dataclass(frozen=True)
class CompareScale(Scale):
    """Budgets (in ANM cycles, turned into evaluations) and what to run at one scale."""

    name: str
    description: str
    source_cycles: int  # transfer: the 4-DOF source ...
    target_cycles: int  # ... and each target; world runs last source + target
    progressive_cycles: int  # total of the progressive stages, = one direct stage
    combos: tuple[str, ...] | None = None  # world movements (None: all 15)
    #: Toronto pairs: names (``H05_Fwr_Bck_L``), a count (the first n), or None (all).
    toronto_pairs: tuple[str, ...] | int | None = None
    trsp_profile: str = "full"  # synthetic stand-in profile when no --data is given
    overrides: tuple[tuple[str, object], ...] = ()  # ANMParams overrides
    default_seeds: int = 10

    recorded_properties = ("world_cycles",)

    @property
    def world_cycles(self) -> int:
        return self.source_cycles + self.target_cycles


#: The healthy participants of the paper's Tables 22 (Fwr_Bck_L) and 23 (Sd2Sd_Bck_L).
PAPER_PAIRS = (
    "H05_Fwr_Bck_L",
    "H06_Fwr_Bck_L",
    "H10_Fwr_Bck_L",
    "H03_Sd2Sd_Bck_L",
    "H04_Sd2Sd_Bck_L",
    "H09_Sd2Sd_Bck_L",
)

SCALES = ScaleRegistry(
    [
        CompareScale(
            "smoke",
            "seconds, for tests: a reduced ANM (4 subnets of 8 neurons) on 3 movements",
            source_cycles=6,
            target_cycles=6,
            progressive_cycles=6,
            combos=(world.ALL4, "shrug+up-lift", "up-lift"),
            toronto_pairs=2,
            trsp_profile="tiny",
            overrides=reduced_anm(8),
            default_seeds=2,
        ),
        CompareScale(
            "quick",
            "a few minutes on 2 cores: 200 cycles' evaluations per world run (100 source + "
            "100 target), 200 over the progressive stages",
            source_cycles=100,
            target_cycles=100,
            progressive_cycles=200,
            toronto_pairs=PAPER_PAIRS,
        ),
        CompareScale(
            "paper",
            "the paper's Table 8 cycle counts (800 source + 800 target; world runs of 1,600 "
            "cycles' evaluations) and 600 cycles over the progressive stages (Table 3's 600)",
            source_cycles=800,
            target_cycles=800,
            progressive_cycles=600,
            toronto_pairs=PAPER_PAIRS,
        ),
    ]
)

#: The comparison's scale called ``name`` (:class:`OptionError` naming the closest).
get_scale = SCALES.get_scale


def evals_per_cycle(params: ANMParams) -> int:
    """Fitness evaluations of one ANM cycle; budgets are cycles × this."""
    if params.n_subnets != params.n_high_level:
        raise OptionError(
            "compare counts budgets as cycles × evaluations per cycle, which needs "
            f"n_subnets == n_high_level (got {params.n_subnets} and {params.n_high_level})"
        )
    return int(params.n_subnets)
