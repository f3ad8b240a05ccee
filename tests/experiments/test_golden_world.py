"""Golden values of the Artificial World tables (3–11), from hand-built records.

Every expected number is worked out by hand in a comment. Histories fall at every cycle, so a
table that read a stage one cycle early or late would show another number.
"""

import math

import numpy as np
import pytest

from anmrehab.experiments.scales import WorldScale
from anmrehab.experiments.world import adaptive, cross_task, perpetual, transfer
from anmrehab.experiments.world import movements as world
from anmrehab.metrics import dtw
from anmrehab.report.tables import display_frame
from tests.experiments.golden import records, row, stage

ALL4 = world.ALL4
T, P = "shrug+side-lift+up-lift", "shrug+up-lift"
SCALE = WorldScale(
    "golden",
    "hand-built records",
    perpetual_cycles=6,
    report_cycle=3,
    adaptive_cycles=4,
    transfer_source_cycles=2,
    transfer_cycles=3,
    cross_source_cycles=2,
    combos=(ALL4, T, P, "shrug", "up-lift"),
)
SEEDS = [0, 1]
UP = world.points("up-lift")


def _snap(dtw_, r2):
    return {"dtw": dtw_, "r2": r2, "output": UP.tolist()}


PERPETUAL = records(
    (
        "perpetual",
        "up-lift",
        0,
        [
            stage(
                [10, 9, 7, 6, 4, 3],
                target="up-lift",
                best_constant=5,
                snapshots={"3": _snap(7, 0.5), "6": _snap(3, 0.8)},
            )
        ],
    ),
    (
        "perpetual",
        "up-lift",
        1,
        [
            stage(
                [20, 16, 12, 10, 9, 8],
                target="up-lift",
                best_constant=5,
                snapshots={"3": _snap(12, 0.1), "6": _snap(8, 0.3)},
            )
        ],
    ),
)


# ----------------------------------------------------------------------------- Table 3
def test_table3_reads_the_report_cycle_and_the_end():
    t3 = perpetual.tables(PERPETUAL, SCALE, SEEDS).tables[0]
    ps = row(t3.per_seed, target="up-lift", seed=0)
    # seed 0: first 10, at cycle 3 (snapshot) 7, at cycle 6 3, best constant 5
    assert ps["dtw_first"] == 10 and ps["dtw_report"] == 7 and ps["dtw_final"] == 3
    assert ps["rate_report"] == pytest.approx(30.0)  # (10 − 7) / 10 × 100
    assert ps["rate_final"] == pytest.approx(70.0)  # (10 − 3) / 10 × 100
    assert ps["report_over_constant"] == pytest.approx(1.4)  # 7 / 5
    assert (ps["r2_report"], ps["r2_final"]) == (0.5, 0.8)
    assert ps["r2_axes_report"] == pytest.approx(1.0)  # the output is the target itself
    s = row(t3.summary, target="up-lift")
    # seeds: report 7 and 12 → median 9.5, q25 = 7 + 0.25 · 5 = 8.25, q75 = 10.75
    assert (s["dtw_report"], s["dtw_report_q25"], s["dtw_report_q75"]) == (9.5, 8.25, 10.75)
    assert s["rate_report"] == pytest.approx(35.0)  # rates 30 and (20 − 12) / 20 = 40
    assert s["rate_final"] == pytest.approx(65.0)  # 70 and (20 − 8) / 20 = 60
    assert s["report_over_constant"] == pytest.approx(1.9)  # 1.4 and 12 / 5 = 2.4
    assert (s["n_seeds"], s["best_constant"], s["movement"]) == (2, 5.0, "Up-lift")
    # the paper's Table 3, row Up-lift: 2.9 at cycle 600, 73.2 %, R² 0.80
    assert (s["paper_dtw_600"], s["paper_improvement_rate_pct"], s["paper_r2"]) == (2.9, 73.2, 0.8)
    shown = display_frame(t3).iloc[0]
    # shown as its ratio to the best constant (5): 9.5 / 5 = 1.90, the IQR 1.65–2.15
    assert shown["DTW at cycle 3 (× b.c.; raw m)"] == "1.90× [1.65–2.15]"
    assert shown["DTW at cycle 600 (paper)"] == "2.90"


def test_r2_per_axis_by_hand():
    target = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 2.0], [2.0, 0.0, 4.0]])
    pred = target + np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    # x and z are matched exactly: R² 1 each; y does not move (variance 0) and is missed: 0
    assert perpetual.r2_per_axis(target, pred) == pytest.approx(2 / 3)
    # x alone off by 1 at one point: ss_res 1, ss_tot = 1 + 0 + 1 = 2 → 0.5; (0.5 + 1 + 1) / 3
    assert perpetual.r2_per_axis(target, target + np.array([[0, 0, 0], [0, 0, 0], [1, 0, 0]])) == (
        pytest.approx(2.5 / 3)
    )


# ----------------------------------------------------------------------------- Table 8
TRANSFER = {
    **PERPETUAL,
    **records(
        (
            "transfer",
            f"from-{ALL4}",
            0,
            [
                stage([9, 8], target=ALL4),
                stage([6, 5, 2], target="up-lift", after=0, carry_over=6.5, best_constant=5),
            ],
        ),
        (
            "transfer",
            f"from-{ALL4}",
            1,
            [
                stage([9, 8], target=ALL4),
                stage([25, 15, 10], target="up-lift", after=0, carry_over=30, best_constant=5),
            ],
        ),
    ),
}


def test_table8_reads_the_perpetual_run_at_1_n_and_source_plus_n():
    t8 = transfer.tables(TRANSFER, SCALE, SEEDS).tables[0]
    assert t8.title.startswith("Table 8") and "after 2 cycles" in t8.title
    a = row(t8.per_seed, target="up-lift", seed=0)
    # without TL: the perpetual run of seed 0 ([10, 9, 7, 6, 4, 3]) at cycle 1 → 10, at
    # n = 3 → 7, at source + n = 5 → 4; with TL: first 6, final 2
    assert (a["without_1"], a["without_n"], a["scratch_total"]) == (10, 7, 4)
    assert (a["with_1"], a["with_n"], a["carry_over"]) == (6, 2, 6.5)
    assert a["rate_1"] == pytest.approx(40.0)  # (10 − 6) / 10
    assert a["rate_n"] == pytest.approx(500 / 7)  # (7 − 2) / 7 = 71.43 %
    assert a["rate_total"] == pytest.approx(50.0)  # (4 − 2) / 4
    assert a["with_n_over_constant"] == pytest.approx(0.4)  # 2 / 5
    assert bool(a["wins_1"]) and bool(a["wins_n"]) and bool(a["wins_total"])
    b = row(t8.per_seed, target="up-lift", seed=1)
    # seed 1: [20, 16, 12, 10, 9, 8] at 1, 3, 5 → 20, 12, 9; with TL 25 → 10
    assert (b["without_1"], b["without_n"], b["scratch_total"]) == (20, 12, 9)
    assert b["rate_1"] == pytest.approx(-25.0)  # (20 − 25) / 20
    assert b["rate_n"] == pytest.approx(50 / 3)  # (12 − 10) / 12 = 16.67 %
    assert b["rate_total"] == pytest.approx(-100 / 9)  # (9 − 10) / 9
    assert not b["wins_1"] and b["wins_n"] and not b["wins_total"]
    s = row(t8.summary, target="up-lift")
    assert (s["wins_1"], s["wins_n"], s["wins_total"]) == ("1/2", "2/2", "1/2")
    assert s["rate_1"] == pytest.approx(7.5)  # median of 40 and −25
    assert s["without_1"] == 15 and s["carry_over"] == pytest.approx(18.25)  # (6.5 + 30) / 2
    assert s["target_distance"] == pytest.approx(dtw(world.points(ALL4), UP))
    # the paper's Table 8, row Up-lift: 10.8 → 4.9 at cycle 1 (54.6 %), 2.9 → 2.7 at 800
    assert (s["paper_without_tl_1"], s["paper_with_tl_1"], s["paper_with_tl_800"]) == (
        10.8,
        4.9,
        2.7,
    )


# ----------------------------------------------------------------------------- Tables 4–7
def _adaptive_run(seed, values):
    """The six stages below T (adaptive.stages_for): (first, final, carry-over, best const)."""
    labels = [
        f"{ALL4}>{T}",
        f"{ALL4}>{T}>{P}",
        f"{ALL4}>{T}>shrug",
        f"{ALL4}>{T}>up-lift",
        f"{ALL4}>{T}>{P}>shrug",
        f"{ALL4}>{T}>{P}>up-lift",
    ]
    io = [(ALL4, T), (T, P), (T, "shrug"), (T, "up-lift"), (P, "shrug"), (P, "up-lift")]
    after = [None, 0, 0, 0, 1, 1]
    stages = []
    for lab, (inp, tgt), a, (first, final, carry, bc) in zip(labels, io, after, values):
        hist = [first, first - (first - final) / 3, first - 2 * (first - final) / 3, final]
        stages.append(
            stage(
                hist, label=lab, input=inp, target=tgt, after=a, carry_over=carry, best_constant=bc
            )
        )
    return ("adaptive", T, seed, stages)


ADAPTIVE = records(
    _adaptive_run(
        0,
        [
            (10, 4, None, 8),
            (9, 3, 12, 6),
            (8, 2, 9, 4),
            (7, 5, 7.5, 5),
            (6, 1, 6.5, 4),
            (5, 4, 5.5, 5),
        ],
    ),
    _adaptive_run(
        1,
        [
            (20, 6, None, 8),
            (12, 4, 14, 6),
            (10, 3, 11, 4),
            (9, 6, 9.5, 5),
            (8, 2, 8.5, 4),
            (7, 5, 7.5, 5),
        ],
    ),
)


def test_the_adaptive_stages_are_those_the_records_hold():
    labels = [st.label for st in adaptive.stages_for(T, SCALE)]
    assert labels == [st["label"] for st in ADAPTIVE[f"adaptive/{T}.s0"]["stages"]]


def _tables():
    return {t.id: t for t in adaptive.tables(ADAPTIVE, SCALE, SEEDS).tables}


def test_table4_the_first_stage_from_scratch():
    s = row(_tables()["table4"].summary, to=T)
    # first 10 and 20 → 15; after 4 and 6 → 5; rates 60 % and 70 % → 65 %
    assert (s["first"], s["after"], s["rate"]) == (15.0, 5.0, pytest.approx(65.0))
    assert s["after_over_constant"] == pytest.approx(0.625)  # 4 / 8 = 0.5, 6 / 8 = 0.75
    assert math.isnan(s["carry_over"])  # from scratch
    # the paper's Table 4, 4 DOF → Shrug, Side-Lift, Up-Lift: 28.6 → 2.1, 92.7 %
    assert (s["paper_first"], s["paper_after"], s["paper_improvement_rate_pct"]) == (
        28.6,
        2.1,
        92.7,
    )


def test_table6_each_cell_one_stage_from_the_triple():
    t6 = _tables()["table6"].summary
    # the second stages: T → P after 3 and 4, T → shrug 2 and 3, T → up-lift 5 and 6
    assert row(t6, to=P)["after"] == 3.5 and row(t6, to=P)["carry_over"] == 13  # (12 + 14) / 2
    assert row(t6, to="shrug")["after"] == 2.5 and row(t6, to="up-lift")["after"] == 5.5
    assert row(t6, to="shrug")["rate"] == pytest.approx(72.5)  # (8−2)/8 = 75, (10−3)/10 = 70
    assert t6["subset"].all() and list(t6["to"]) == [P, "shrug", "up-lift"]


def test_table7_the_third_stages_pooled_per_pair():
    t7 = _tables()["table7"].summary
    # P → shrug after 1 and 2, P → up-lift 4 and 5 (one triple, so one chain a seed)
    assert row(t7, to="shrug")["after"] == 1.5 and row(t7, to="up-lift")["after"] == 4.5
    assert (t7["chains_per_seed"] == 1).all() and (t7["from"] == P).all()
    # the paper's Table 7, Shrug, Up-lift → Shrug: 1.1
    assert row(t7, to="shrug")["paper_after"] == 1.1


def test_table5_triples_and_pairs_follow_the_chain():
    t5 = _tables()["table5"].summary
    assert (t5["from"] == ALL4).all()
    assert row(t5, to=T)["after"] == 5.0  # the first stage
    assert row(t5, to=P)["after"] == 3.5  # 4 → T → P: after 3 and 4


def test_table5_a_single_is_the_third_stage_of_its_chains():
    t5 = _tables()["table5"].summary
    # 4 → T → P → shrug: after 1 (seed 0) and 2 (seed 1) → 1.5; the second stage T → shrug
    # (2 and 3) is not a chain from four to three, two and one
    assert row(t5, to="shrug")["after"] == 1.5


# ----------------------------------------------------------------------------- Tables 9–11
CROSS = records(
    (
        "cross_task",
        "shrug",
        0,
        [
            stage([9, 7], target="shrug"),
            stage([6], target="up-lift", after=0, carry_over=6.5, best_constant=4),
        ],
    ),
    (
        "cross_task",
        "up-lift",
        0,
        [
            stage([8, 6], target="up-lift"),
            stage([3], target="shrug", after=0, carry_over=3.5, best_constant=2),
        ],
    ),
)


def test_table9_the_first_cycle_after_the_switch():
    res = cross_task.tables(CROSS, SCALE, [0])
    assert [t.id for t in res.tables] == ["table9"]  # one pair and one triple: no switch
    t9 = res.tables[0]
    a = row(t9.summary, **{"from": "shrug", "to": "up-lift"})
    # source learned to 7; first cycle on up-lift 6 (carry-over 6.5); best constant 4
    assert (a["source_final"], a["carry_over"], a["first"]) == (7, 6.5, 6)
    assert a["first_over_constant"] == pytest.approx(1.5)  # 6 / 4
    assert a["target_distance"] == pytest.approx(dtw(world.points("shrug"), UP))
    assert a["paper_first_cycle_dtw"] == 11.6  # the paper's Table 9, Shrug → Up-lift
    b = row(t9.summary, **{"from": "up-lift", "to": "shrug"})
    assert (b["first"], b["first_over_constant"], b["paper_first_cycle_dtw"]) == (3, 1.5, 10.9)
    # the heat map ranks the cells both tables have (raw DTWs are in different units):
    # ours 6 (shrug → up-lift) and 3 (up-lift → shrug), the paper's 11.6 and 10.9
    heat = res.figures[0]
    ours, paper = (g.values for g in heat.grids)  # rows: from shrug, up-lift; columns: to
    assert ours[0, 1] == 2 and ours[1, 0] == 1 and np.isnan(ours[0, 0])
    assert paper[0, 1] == 2 and paper[1, 0] == 1 and np.isnan(paper[1, 1])
    assert heat.shared and (heat.vmin, heat.vmax) == (1, 2) and heat.table == "table9"
