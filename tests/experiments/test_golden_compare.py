"""Golden values of the comparison's tables (final DTW, along the budget, per task, transfer,
progressive), from hand-built records: budgets of a few evaluations, 2 per ANM cycle. Every
expected number is worked out by hand in a comment; the histories fall at every evaluation."""

from pathlib import Path

import pytest

from anmrehab.anm import ANMParams
from anmrehab.experiments.compare.context import Comparison
from anmrehab.experiments.compare.sections import results
from anmrehab.experiments.framework.plan import RunPlan
from anmrehab.experiments.scales import CompareScale
from anmrehab.experiments.world import movements as world
from tests.experiments.golden import leg, records, row

ALL4 = world.ALL4
PAIR = f"{ALL4}>up-lift"
#: source 1 cycle, target 2, world runs 3 cycles (6 evaluations), progressive 3 cycles
SCALE = CompareScale(
    "golden",
    "hand-built records",
    source_cycles=1,
    target_cycles=2,
    progressive_cycles=3,
    combos=(ALL4, "up-lift"),
)
RECORDS = records(
    ("world", "anm/up-lift", 0, [leg([12, 10, 9, 7, 6, 5], best_constant=10, wall_s=1.0)]),
    ("world", "anm/up-lift", 1, [leg([20, 18, 15, 12, 11, 8], best_constant=10, wall_s=3.0)]),
    ("world", "random/up-lift", 0, [leg([14, 13, 11, 10, 9, 6], best_constant=10)]),
    ("world", "random/up-lift", 1, [leg([16, 15, 14, 13, 12, 7], best_constant=10)]),
    ("world", "constant/up-lift", 0, [leg([10], budget=6, best_constant=10)]),
    ("world", "constant/up-lift", 1, [leg([10], budget=6, best_constant=10)]),
    (
        "transfer",
        f"anm/from-{ALL4}",
        0,
        [
            leg([30, 25], label=ALL4),
            leg([9, 8, 6, 4], label="up-lift", carry_over=9.5, best_constant=10),
        ],
    ),
    ("direct", f"anm/{PAIR}", 0, [leg([15, 12, 10, 9, 8, 7], label="direct", best_constant=10)]),
    (
        "progressive",
        f"anm/{PAIR}",
        0,
        [
            leg([14, 13], label="path1", best_constant=9),
            leg([12, 11], label="path2", carry_over=12.5, best_constant=9.5),
            leg([10, 6], label="normal", carry_over=10.5, best_constant=10),
        ],
    ),
)


@pytest.fixture(scope="module")
def tables():
    ctx = Comparison("world", per_cycle=2, pairs=[{"name": PAIR}])
    plan = RunPlan("test", Path("unused"), SCALE, [0, 1], ANMParams(), context=ctx)
    return {t.id: t for sec in results(plan, RECORDS) for t in sec.tables}


def test_the_final_dtw_of_every_learner(tables):
    t = tables["compare_world_summary"]
    a = row(t.per_seed, learner="anm", seed=0)
    # ANM seed 0: 6 evaluations down to 5; at the target's budget (2 cycles = 4 evaluations) 7
    assert (a["final"], a["at_target_budget"], a["n_evals"], a["budget"]) == (5, 7, 6, 6)
    assert a["final_over_constant"] == 0.5  # 5 / 10
    r = row(t.per_seed, learner="random", seed=1)
    # random search ends at 7, the ANM (seed 1) at 8: the ANM is not lower; ANM / it = 8 / 7
    assert not r["anm_lower"] and r["anm_over_learner"] == pytest.approx(8 / 7)
    s = t.summary
    anm, rnd, const = (row(s, learner=n) for n in ("anm", "random", "constant"))
    assert (anm["final"], anm["final_over_constant"], anm["evals"]) == (6.5, 0.65, 6)  # 5, 8
    assert anm["anm_wins"] == "" and anm["wall_s"] == 2.0  # wall times 1 and 3
    # random: ends at 6 (seed 0, above the ANM's 5) and 7 (below its 8)
    assert (rnd["anm_wins"], rnd["anm_seed_wins"]) == ("1/2", "1/2")
    assert rnd["anm_over_learner"] == pytest.approx((5 / 6 + 8 / 7) / 2)
    # the best constant (one evaluation, 10): the ANM is lower in both seeds; 5/10 and 8/10
    assert (const["anm_wins"], const["evals"]) == ("2/2", 1)
    assert const["anm_over_learner"] == pytest.approx(0.65)
    assert list(s["learner"]) == ["anm", "random", "constant"]


def test_the_best_dtw_along_the_budget(tables):
    t = tables["compare_world_budgets"]
    # 6 evaluations × (1/200, 1/100, 1/40, 1/20, 1/10, 1/4, 1/2, 1), rounded, at least 1:
    # 1, 1, 1, 1, 1, 2 (round(1.5)), 3, 6
    assert [c.ours for c in t.columns] == ["e1", "e2", "e3", "e6"]
    a0 = row(t.per_seed, learner="anm", seed=0)
    assert (a0["e1"], a0["e2"], a0["e3"], a0["e6"]) == (1.2, 1.0, 0.9, 0.5)  # 12, 10, 9, 5 / 10
    a = row(t.summary, learner="anm")
    assert a["e3"] == pytest.approx(1.2)  # seeds 0.9 and 15 / 10 = 1.5
    # the ANM against random search (of 2): after 1 evaluation 12 < 14 but 20 > 16 → 1; after
    # 2: 10 < 13, 18 > 15 → 1; after 3: 9 < 11, 15 > 14 → 1; after 6: 5 < 6, 8 > 7 → 1
    assert t.findings[0] == (
        "Against random search, the ANM is lower in this many of the 2 (task, seed) pairs: "
        "1 after 1, 1 after 2, 1 after 3, 1 after 6 evaluations."
    )


def test_the_final_dtw_per_task(tables):
    s = row(tables["compare_world_tasks"].summary, task="up-lift")
    assert (s["anm"], s["random"], s["constant"], s["best_constant"]) == (6.5, 6.5, 10, 10)
    assert (s["anm_q25"], s["anm_q75"]) == (5.75, 7.25)  # 5 + 0.25 · 3, 5 + 0.75 · 3


def test_transfer_reads_the_cold_run_at_the_target_and_the_total_budget(tables):
    t = tables["compare_transfer"]
    a = row(t.per_seed, learner="anm", target="up-lift", seed=0)
    # warm: 9 → 4 from the source's state (carry-over 9.5); cold: the world run of up-lift at
    # 4 evaluations (2 cycles) 7, and at 6 (source + target) 5
    assert (a["warm"], a["carry_over"], a["cold"], a["cold_total"]) == (4, 9.5, 7, 5)
    assert (a["warm_c"], a["cold_c"], a["cold_total_c"]) == (0.4, 0.7, 0.5)
    assert a["carry_over_c"] == pytest.approx(0.95)
    assert bool(a["warm_wins"]) and bool(a["warm_wins_total"])
    assert (row(t.summary, learner="anm")["warm_wins"], len(t.summary)) == ("1/1", 1)


def test_progressive_against_direct(tables):
    t = tables["compare_world_progressive"]
    a = row(t.per_seed, learner="anm", pair=PAIR, seed=0)
    # direct: 6 evaluations to 7; progressive: 3 stages of 2, ending at 6; the direct task's
    # best constant 10; the last stage's carry-over 10.5
    assert (a["direct"], a["progressive"], a["direct_c"], a["progressive_c"]) == (7, 6, 0.7, 0.6)
    assert a["last_carry_over_c"] == pytest.approx(1.05)
    assert (a["evals_direct"], a["evals_progressive"], bool(a["progressive_wins"])) == (6, 6, True)
    assert row(t.summary, learner="anm")["wins"] == "1/1"
