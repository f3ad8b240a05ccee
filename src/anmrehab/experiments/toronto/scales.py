"""Named scales of the Toronto reproduction: ``smoke``, ``quick`` and ``paper``.

The paper gives no cycle counts for its Toronto experiments; ours [default]: 800 cycles per
adaptive run (the budget of §4.1.3's transfer learning), the same 800 as the fixed budget of
Tables 22–23, and "until no improvement" = :class:`~anmrehab.rehab.progressive.StopRule`
(200 cycles, 1 %, at most 3,000 per stage). ``quick`` is about a quarter of that; ``smoke``
is for tests: a few cycles of a reduced ANM.
"""

from __future__ import annotations

from dataclasses import dataclass

from anmrehab.anm import ANMParams
from anmrehab.errors import OptionError
from anmrehab.experiments.framework.scale import Scale, ScaleRegistry, reduced_anm
from anmrehab.rehab.progressive import STAGE_INPUTS, StopRule

__all__ = ["SCALES", "TorontoScale", "get_scale"]


@dataclass(frozen=True)
class TorontoScale(Scale):
    """Cycle counts, stopping rule and ANM overrides of one Toronto reproduction scale."""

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


SCALES = ScaleRegistry(
    [
        TorontoScale(
            name="smoke",
            description="seconds, for tests: a reduced ANM (4 subnets of 9 neurons) for a few "
            "cycles",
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
    ]
)

#: The Toronto scale called ``name`` (:class:`OptionError` naming the closest for a typo).
get_scale = SCALES.get_scale
