"""Named scales of the Artificial World reproduction: ``smoke``, ``quick`` and ``paper``.

``paper`` uses the paper's cycle counts where it gives them: Table 3 is read at cycle 600 and
its runs continue to 2,000 (§4.1.1), Table 8 at cycles 1 and 800 (§4.1.3), and Tables 9–11 at
the first cycle after the switch (§4.1.4). Where the paper is silent it is our choice [default]:

- the cycles of each adaptive stage (Tables 4–7): 600, the cycle Table 3 reports;
- the source of transfer learning (Table 8): the 4-DOF movement learned for 800 cycles, the
  same budget as the target, so that the from-scratch run of equal total cycles (1,600) is
  inside the 2,000-cycle perpetual runs;
- the source training of cross-task learning (Tables 9–11): 800 cycles.

``quick`` keeps every table at about a quarter of those counts; ``smoke`` is for tests: a few
cycles of a reduced ANM on a subset of the movements.
"""

from __future__ import annotations

from dataclasses import dataclass

from anmrehab.errors import OptionError
from anmrehab.experiments.framework.scale import Scale, ScaleRegistry, reduced_anm

__all__ = ["SCALES", "WorldScale", "get_scale"]


@dataclass(frozen=True)
class WorldScale(Scale):
    """Cycle counts, movements and ANM overrides of one Artificial World scale."""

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


SCALES = ScaleRegistry(
    [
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
    ]
)

#: The world scale called ``name`` (:class:`OptionError` naming the closest for a typo).
get_scale = SCALES.get_scale
