"""Every named scale of every suite, in one registry: :data:`SCALES`.

A scale says how long each experiment runs; ``SCALES.get_scale(suite, name)`` finds one (and
names the closest for a typo). Each suite has ``smoke`` (seconds, for tests: a reduced ANM),
``quick`` (a few minutes on 2 cores) and ``paper``.

**world** (Tables 3–11). ``paper`` uses the paper's cycle counts where it gives them: Table 3
is read at cycle 600 and its runs continue to 2,000 (§4.1.1), Table 8 at cycles 1 and 800
(§4.1.3), and Tables 9–11 at the first cycle after the switch (§4.1.4). Where the paper is
silent it is our choice [default]: the cycles of each adaptive stage (Tables 4–7): 600, the
cycle Table 3 reports; the source of transfer learning (Table 8): the 4-DOF movement learned
for 800 cycles, the same budget as the target, so that the from-scratch run of equal total
cycles (1,600) is inside the 2,000-cycle perpetual runs; the source training of cross-task
learning (Tables 9–11): 800 cycles. ``quick`` keeps every table at about a quarter of those.

**toronto** (Tables 12–25). The paper gives no cycle counts for its Toronto experiments; ours
[default]: 800 cycles per adaptive run (the budget of §4.1.3's transfer learning), the same 800
as the fixed budget of Tables 22–23, and "until no improvement" =
:class:`~anmrehab.rehab.progressive.StopRule` (200 cycles, 1 %, at most 3,000 per stage).
``quick`` is about a quarter of that.

**compare** (the baselines): budgets in ANM cycles, turned into fitness evaluations
(:func:`anmrehab.experiments.compare.context.evals_per_cycle`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from anmrehab.anm import ANMParams
from anmrehab.errors import OptionError
from anmrehab.experiments.framework.scale import Scale, ScaleRegistry, reduced_anm
from anmrehab.experiments.world.movements import ALL4
from anmrehab.rehab.progressive import STAGE_INPUTS, StopRule

__all__ = ["PAPER_PAIRS", "SCALES", "CompareScale", "TorontoScale", "WorldScale"]


# ----------------------------------------------------------------------------- world
@dataclass(frozen=True)
class WorldScale(Scale):
    """Cycle counts, movements and ANM overrides of one Artificial World scale."""

    suite: ClassVar[str] = "world"

    name: str
    description: str
    #: Table 3: each perpetual run lasts this many cycles [paper: 2,000] ...
    perpetual_cycles: int
    #: ... and is reported at this cycle [paper: 600].
    report_cycle: int
    #: Tables 4–7: cycles of each adaptive stage [default: 600].
    adaptive_cycles: int
    #: Table 8: cycles the 4-DOF source learns before the transfer [default: 800] ...
    transfer_source_cycles: int
    #: ... and cycles on the target, the column "at cycle 800" [paper: 800].
    transfer_cycles: int
    #: Tables 9–11: cycles on the source movement before the switch [default: 800] ...
    cross_source_cycles: int
    #: ... and cycles after it: the paper reports the first.
    cross_cycles: int = 1
    #: The movements the experiments use (None: all 15).
    combos: tuple[str, ...] | None = None
    #: Overrides of :class:`~anmrehab.anm.ANMParams` fields (none at quick and paper scale).
    overrides: tuple[tuple[str, object], ...] = ()
    #: Seeds when ``--seeds`` is not given.
    default_seeds: int = 3

    def __post_init__(self):
        if self.report_cycle > self.perpetual_cycles:
            raise OptionError(f"scale {self.name}: report_cycle > perpetual_cycles")
        if self.transfer_source_cycles + self.transfer_cycles > self.perpetual_cycles:
            raise OptionError(
                f"scale {self.name}: the from-scratch baseline of Table 8 needs "
                "perpetual_cycles ≥ transfer_source_cycles + transfer_cycles"
            )

    def allowed(self) -> set[str] | None:
        return None if self.combos is None else set(self.combos)


#: The world suite's scales.
WORLD = (
    WorldScale(
        name="smoke",
        description="seconds, for tests: a reduced ANM (4 subnets of 8 neurons) for a few "
        "cycles on 7 of the 15 movements",
        perpetual_cycles=24,
        report_cycle=8,
        adaptive_cycles=6,
        transfer_source_cycles=8,
        transfer_cycles=8,
        cross_source_cycles=8,
        combos=(
            "shrug+swing+side-lift+up-lift",
            "shrug+swing+up-lift",
            "shrug+side-lift+up-lift",
            "shrug+up-lift",
            "side-lift+up-lift",
            "shrug",
            "up-lift",
        ),
        overrides=reduced_anm(8),
        default_seeds=2,
    ),
    WorldScale(
        name="quick",
        description="a few minutes on 2 cores: every table, at a quarter of the paper's "
        "cycle counts",
        perpetual_cycles=500,
        report_cycle=150,
        adaptive_cycles=150,
        transfer_source_cycles=200,
        transfer_cycles=200,
        cross_source_cycles=200,
    ),
    WorldScale(
        name="paper",
        description="the paper's cycle counts (600 and 2,000 for Table 3, 800 for Table 8); "
        "600 per adaptive stage and 800 of source training where the paper is silent",
        perpetual_cycles=2000,
        report_cycle=600,
        adaptive_cycles=600,
        transfer_source_cycles=800,
        transfer_cycles=800,
        cross_source_cycles=800,
    ),
)


# ----------------------------------------------------------------------------- toronto
@dataclass(frozen=True)
class TorontoScale(Scale):
    """Cycle counts, stopping rule and ANM overrides of one Toronto reproduction scale."""

    suite: ClassVar[str] = "toronto"

    name: str
    description: str
    #: Tables 12–19: cycles of each adaptive run (the representative's and each member's, with
    #: and without TL); also the fixed budget of Tables 22–23 [default: 800].
    adaptive_cycles: int
    #: Tables 24–25: "until no improvement" for every stage and single-stage run [default].
    stop: StopRule
    #: Intermediate trajectories of progressive learning [paper: 2].
    stages_k: int = 2
    #: What later stages take as input; the first is the paper's, the others are extra rows.
    stage_inputs: tuple[str, ...] = STAGE_INPUTS
    #: The arms of Tables 22–25 [paper: the left arm only].
    progressive_sides: tuple[str, ...] = ("L",)
    #: Overrides of the ANM parameters (only at smoke scale).
    overrides: tuple[tuple[str, object], ...] = ()
    default_seeds: int = 3

    def __post_init__(self):
        bad = [s for s in self.stage_inputs if s not in STAGE_INPUTS]
        if bad or not self.stage_inputs or self.stage_inputs[0] != "previous_output":
            raise OptionError(
                f"scale {self.name}: stage_inputs must start with the paper's "
                f"'previous_output' and use {STAGE_INPUTS}"
            )

    @property
    def direct_cycles(self) -> int:
        """Length of the direct run beside the progressive ones: as long as K + 1 stages that
        each ran to the cap, so any progressive total can be read off it."""
        return (self.stages_k + 1) * self.stop.max_cycles

    def base_params(self) -> ANMParams:
        """The Toronto configuration: 33 neurons, 3 groups (docs/model.md §1)."""
        return ANMParams(neurons_per_subnet=33)


#: The toronto suite's scales.
TORONTO = (
    TorontoScale(
        name="smoke",
        description="seconds, for tests: a reduced ANM (4 subnets of 9 neurons) for a few cycles",
        adaptive_cycles=6,
        stop=StopRule(patience=3, min_improvement=0.01, max_cycles=8),
        overrides=reduced_anm(9),
        default_seeds=2,
    ),
    TorontoScale(
        name="quick",
        description="a few minutes on 2 cores: a quarter of the paper-scale cycles",
        adaptive_cycles=200,
        stop=StopRule(patience=100, min_improvement=0.01, max_cycles=800),
    ),
    TorontoScale(
        name="paper",
        description="800 cycles per adaptive run and as the fixed budget (the paper gives "
        "no count; §4.1.3 uses 800); until no improvement: 1 % over 200 cycles, at most "
        "3,000 a stage",
        adaptive_cycles=800,
        stop=StopRule(patience=200, min_improvement=0.01, max_cycles=3000),
    ),
)


# ----------------------------------------------------------------------------- compare
@dataclass(frozen=True)
class CompareScale(Scale):
    """Budgets (in ANM cycles, turned into evaluations) and what to run at one scale."""

    suite: ClassVar[str] = "compare"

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

#: The compare suite's scales.
COMPARE = (
    CompareScale(
        "smoke",
        "seconds, for tests: a reduced ANM (4 subnets of 8 neurons) on 3 movements",
        source_cycles=6,
        target_cycles=6,
        progressive_cycles=6,
        combos=(ALL4, "shrug+up-lift", "up-lift"),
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
)


#: Every scale of every suite.
SCALES = ScaleRegistry([*WORLD, *TORONTO, *COMPARE])
