"""Scales: the paper's cycle counts, and the code's current ANM defaults."""

import pytest

from anmrehab.anm import ANMParams
from anmrehab.errors import OptionError
from anmrehab.experiments.scales import SCALES, WorldScale
from anmrehab.experiments.world import reproduce

get_scale = SCALES.suite("world").get_scale


def test_paper_scale_uses_the_papers_counts():
    p = get_scale("paper")
    assert (p.perpetual_cycles, p.report_cycle) == (2000, 600)  # §4.1.1, Table 3
    assert p.transfer_cycles == 800 and p.cross_cycles == 1  # Table 8, Tables 9-11
    assert p.combos is None and p.overrides == ()
    assert p.params() == ANMParams()  # the code's defaults, read when the run starts


def test_every_scale_plans_every_experiment():
    for name in SCALES.suite("world"):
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


def test_one_registry_holds_every_suites_scales():
    assert SCALES.suites == ("world", "toronto", "compare")
    for suite in SCALES.suites:
        names = list(SCALES.suite(suite))
        assert names == ["smoke", "quick", "paper"], suite
        assert all(SCALES.get_scale(suite, n).suite == suite for n in names)
    # a scale of one suite is refused by another
    with pytest.raises(OptionError, match="no scale of the toronto suite"):
        SCALES.get_scale("toronto", get_scale("quick"))
    assert SCALES.get_scale("world", get_scale("quick")) is get_scale("quick")
    # the suite is a class attribute: a run folder's record of the scale is unchanged
    assert "suite" not in get_scale("quick").to_dict()
