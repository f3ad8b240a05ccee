"""Scales: the paper's cycle counts, and the code's current ANM defaults."""

import pytest

from anmrehab.anm import ANMParams
from anmrehab.errors import OptionError
from anmrehab.experiments import reproduce
from anmrehab.experiments.scales import SCALES, WorldScale, get_scale


def test_paper_scale_uses_the_papers_counts():
    p = get_scale("paper")
    assert (p.perpetual_cycles, p.report_cycle) == (2000, 600)  # §4.1.1, Table 3
    assert p.transfer_cycles == 800 and p.cross_cycles == 1  # Table 8, Tables 9-11
    assert p.combos is None and p.overrides == ()
    assert p.params() == ANMParams()  # the code's defaults, read when the run starts


def test_every_scale_plans_every_experiment():
    for name in SCALES:
        plan = reproduce.plan(name, 1, "unused")
        assert {s.experiment for s in plan.specs} == {
            "perpetual",
            "adaptive",
            "transfer",
            "cross_task",
        }
        assert len({s.name for s in plan.specs}) == len(plan.specs)


def test_unknown_scale_suggests_the_closest():
    with pytest.raises(OptionError, match="did you mean 'paper'"):
        get_scale("papr")


def test_transfer_baseline_must_fit_in_the_perpetual_runs():
    with pytest.raises(OptionError, match="perpetual_cycles"):
        WorldScale(
            "x",
            "",
            perpetual_cycles=100,
            report_cycle=50,
            adaptive_cycles=10,
            transfer_source_cycles=80,
            transfer_cycles=80,
            cross_source_cycles=10,
        )
