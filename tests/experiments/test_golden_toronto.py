"""Golden values of the Toronto tables (12–19, 22–25 and the extra ones), from hand-built
records on a one-cluster stand-in of the data. Every expected number is worked out by hand in
a comment; histories fall at every cycle, so a one-cycle slip in what a table reads shows."""

from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from anmrehab.experiments.scales import TorontoScale
from anmrehab.experiments.toronto import adaptive, progressive
from anmrehab.experiments.toronto.data import TaskData, TorontoData
from anmrehab.experiments.toronto.runs import rep_key
from anmrehab.rehab.progressive import StopRule
from tests.experiments.golden import records, row, stage

TASK = "Fwr_Bck_L"
SCALE = TorontoScale(
    "golden",
    "hand-built records",
    adaptive_cycles=3,
    stop=StopRule(patience=2, min_improvement=0.01, max_cycles=6),
    stage_inputs=("previous_output", "compensatory"),
)
ZERO = np.zeros((30, 3))
SHIFTED = ZERO + np.array([0.1, 0.0, 0.0])  # 0.1 m along x at every point


def _data() -> TorontoData:
    clusters = SimpleNamespace(
        table=lambda: pd.DataFrame({"subject": ["H01", "H05"], "cluster": [1, 1]}),
        representatives={1: "H05"},
        subjects=("H01", "H05"),
        k=1,
        method="average",
        metric="euclidean",
    )
    bounds = np.array([[-1.0, -1.0, -1.0], [1.0, 1.0, 1.0]])
    td = TaskData(
        "Fwr_Bck",
        "L",
        bounds,
        bounds,
        clusters,
        normal={"H05": ZERO, "H01": SHIFTED},
        compensatory={"H05": ZERO, "H01": ZERO},
    )
    return TorontoData({TASK: td}, {"synthetic": True}, "movement_side")


ADAPTIVE = records(
    (
        "toronto_adaptive",
        rep_key(TASK, 1, "H05"),
        0,
        [
            stage([10, 8, 5], label="H05", best_constant=4),
            stage([7, 6, 4], label="H01", after=0, carry_over=7.5, best_constant=2),
        ],
    ),
    ("toronto_adaptive", f"{TASK}.H05-dataset-bounds", 0, [stage([11, 9, 6], label="H05")]),
    ("toronto_adaptive", f"{TASK}.H01-scratch", 0, [stage([12, 11, 9, 8, 6, 5], label="H01")]),
)


def _adaptive():
    return {t.id: t for t in adaptive.tables(ADAPTIVE, _data(), SCALE, [0]).tables}


def test_tables_12_and_13_the_representative_and_its_member():
    tabs = _adaptive()
    assert list(tabs) == ["toronto_adaptive_summary", "table12", "table13", "toronto_bounds"]
    r = row(tabs["table12"].summary, cluster="1")
    # the representative: 10 → 5 in 3 cycles, best constant 4
    assert (r["first"], r["after"], r["rate"]) == (10, 5, pytest.approx(50.0))  # (10 − 5) / 10
    assert r["after_over_constant"] == pytest.approx(1.25)  # 5 / 4
    assert r["after_dataset_bounds"] == 6 and r["dataset_bounds_over_constant"] == 1.5  # 6 / 4
    assert (r["members"], r["task_bounds_wins"], r["representative"]) == (1, "1/1", "H05")
    # the paper's Table 12, cluster 1: H5, 73.3 → 7.1, 90.3 %
    assert (r["paper_first"], r["paper_after"], r["paper_representative"]) == (73.3, 7.1, "H05")
    m = row(tabs["table13"].summary, subject="H01")
    # from scratch ([12, 11, 9, 8, 6, 5]) at cycle 1 → 12, at N = 3 → 9, at 2N = 6 → 5;
    # with TL (from H05's state): 7 → 4
    assert (m["without_1"], m["without_n"], m["scratch_total"]) == (12, 9, 5)
    assert (m["with_1"], m["with_n"], m["carry_over"]) == (7, 4, 7.5)
    assert m["rate_1"] == pytest.approx(500 / 12)  # (12 − 7) / 12 = 41.67 %
    assert m["rate_n"] == pytest.approx(500 / 9)  # (9 − 4) / 9 = 55.56 %
    assert m["rate_total"] == pytest.approx(20.0)  # (5 − 4) / 5
    assert m["with_n_over_constant"] == pytest.approx(2.0)  # 4 / 2
    assert (m["wins_1"], m["wins_n"], m["wins_total"]) == ("1/1", "1/1", "1/1")
    # the normal movements differ by 0.1 m along x at each of 30 points: DTW 30 · 0.1
    assert m["target_distance"] == pytest.approx(3.0)
    assert (m["paper_without_tl_1"], m["paper_with_tl_1"]) == (91.0, 20.2)  # Table 13, H1


def test_the_summary_and_the_bounds_table():
    tabs = _adaptive()
    s = row(tabs["toronto_adaptive_summary"].summary, task=TASK)
    assert s["rate"] == pytest.approx(50.0) and s["after_over_constant"] == pytest.approx(1.25)
    assert s["rate_1"] == pytest.approx(500 / 12) and s["rate_n"] == pytest.approx(500 / 9)
    assert s["carry_over_over_constant"] == pytest.approx(3.75)  # 7.5 / 2
    # the paper's medians: Table 12's rates 90.3, 88.4, 82.4 → 88.4; Table 13's seven rates
    # 52.2, 59.6, 61.3, 65.4, 77.8, 78.5, 80.1 → 65.4
    assert (s["paper_rate"], s["paper_rate_1"]) == (88.4, 65.4)
    b = row(tabs["toronto_bounds"].summary, task=TASK)
    assert (b["after"], b["after_dataset_bounds"], b["task_bounds_wins"]) == (5, 6, "1/1")


# ----------------------------------------------------------------------------- 22–25
#: The long direct run (3 stages × 6 = 18 cycles). It is read at N = 3 (15), where the stop
#: rule (2 cycles, 1 %) stops it: at cycle 8, 8.93 is within 1 % of cycle 6's 9 (0.07 ≤ 0.09),
#: while at cycle 7, 8.95 against cycle 5's 10 is not; and at 12 cycles (8.89).
DIRECT = [
    20,
    18,
    15,
    12,
    10,
    9,
    8.95,
    8.93,
    8.92,
    8.91,
    8.9,
    8.89,
    8.88,
    8.87,
    8.86,
    8.85,
    8.84,
    8.83,
]
KEY = f"{TASK}.H05-progressive"
PROGRESSIVE = records(
    ("toronto_progressive", f"{TASK}.H05-direct", 0, [stage(DIRECT, best_constant=4)], [1.8]),
    (
        "toronto_progressive",
        f"{KEY}-previous_output-fixed",
        0,
        [
            stage([9], label="path1", best_constant=3),
            stage([7], label="path2", after=0, carry_over=8, best_constant=2.5),
            stage([6], label="normal", after=1, carry_over=6.5, best_constant=2),
        ],
        [0.1, 0.1, 0.1],
    ),
    (
        "toronto_progressive",
        f"{KEY}-previous_output-until",
        0,
        [
            stage([9, 8.5, 8.2, 8.1], label="path1", best_constant=3, stopped="no_improvement"),
            stage(
                [7.9, 7.5, 7.4],
                label="path2",
                after=0,
                carry_over=8,
                best_constant=2.5,
                stopped="no_improvement",
            ),
            stage(
                [7.3, 7.0, 6.8, 6.7, 6.65],
                label="normal",
                after=1,
                carry_over=7.35,
                best_constant=2,
                stopped="max_cycles",
            ),
        ],
        [0.4, 0.3, 0.5],
    ),
    (
        "toronto_progressive",
        f"{KEY}-compensatory-fixed",
        0,
        [
            stage([9], label="path1", best_constant=3),
            stage([5], label="path2", after=0, carry_over=5.5, best_constant=2.5),
            stage([4], label="normal", after=1, carry_over=4.5, best_constant=2),
        ],
        [0.1, 0.1, 0.1],
    ),
)


def _progressive():
    return progressive.tables(PROGRESSIVE, _data(), SCALE, [0])


def test_the_direct_run_is_read_at_n_where_it_stops_and_at_equal_cycles():
    ps = progressive.per_seed(PROGRESSIVE, _data(), SCALE, [0])
    fixed = row(ps, method="adaptive", mode="fixed")
    until = row(ps, method="adaptive", mode="until")
    assert (fixed["first"], fixed["after"], fixed["cycles"]) == (20, 15, 3)
    assert fixed["wall_time_s"] == pytest.approx(0.3)  # 1.8 s × 3 / 18 cycles
    assert (until["after"], until["cycles"], until["stopped"]) == (8.93, 8, "no_improvement")
    assert until["wall_time_s"] == pytest.approx(0.8)  # 1.8 × 8 / 18
    p = row(ps, method="progressive", mode="until", stage_input="previous_output")
    # stages of 4 + 3 + 5 = 12 cycles: 9 → … → 6.65; the direct run at cycle 12: 8.89
    assert (p["first"], p["after"], p["cycles"], p["stage_cycles"]) == (9, 6.65, 12, "4/3/5")
    assert p["direct_same_cycles"] == 8.89 and p["wall_time_s"] == pytest.approx(1.2)
    assert p["stopped"] == "no_improvement,no_improvement,max_cycles"
    assert p["carry_over_2"] == 8 and p["carry_over_3_over_constant"] == pytest.approx(3.675)
    assert bool(p["wins_vs_adaptive"]) and bool(p["wins_vs_same_cycles"])  # 6.65 < 8.93, 8.89


def test_tables_22_and_24():
    tabs = {t.id: t for t in _progressive().tables}
    assert {"table22", "table24", "toronto_stage_inputs"} <= set(tabs)
    t22 = tabs["table22"].summary  # the paper's clusters 2 and 3 are joined too (outer)
    assert sorted(t22["cluster"]) == ["1", "1", "2", "2", "3", "3"]
    a, p = row(t22, cluster="1", method="adaptive"), row(t22, cluster="1", method="progressive")
    assert (a["first"], a["after"], a["rate"]) == (20, 15, pytest.approx(25.0))  # (20−15)/20
    # progressive, 3 cycles over 3 stages: first 9 (path1), after 6 (normal), best const 4
    assert (p["first"], p["after"], p["cycles"]) == (9, 6, 3)
    assert p["rate"] == pytest.approx(100 / 3)  # (9 − 6) / 9
    assert p["after_over_constant"] == pytest.approx(1.5)  # 6 / 4 (the direct task's)
    assert p["carry_over_2"] == 8 and p["carry_over_3"] == 6.5
    assert p["wins_vs_adaptive"] == "1/1"  # 6 < 15
    # the paper's Table 22, cluster 1: adaptive 73.3 → 18.3, progressive 76.5 → 20.5
    assert (a["paper_after"], p["paper_after"]) == (18.3, 20.5)
    t24 = tabs["table24"].summary
    a, p = row(t24, cluster="1", method="adaptive"), row(t24, cluster="1", method="progressive")
    assert (a["after"], a["cycles"], p["after"], p["cycles"]) == (8.93, 8, 6.65, 12)
    assert p["direct_same_cycles"] == 8.89 and p["wins_vs_same_cycles"] == "1/1"
    assert (a["paper_after"], p["paper_after"]) == (7.1, 14.2)  # Table 24, cluster 1


def test_the_stage_input_table():
    t = {t.id: t for t in _progressive().tables}["toronto_stage_inputs"].summary
    po = row(t, mode="fixed", stage_input="previous_output")
    co = row(t, mode="fixed", stage_input="compensatory")
    assert (po["after"], co["after"]) == (6, 4)
    # carry-over at stage 2 over its best constant: 8 / 2.5 = 3.2 and 5.5 / 2.5 = 2.2
    assert po["carry_over_2_over_constant"] == pytest.approx(3.2)
    assert co["carry_over_2_over_constant"] == pytest.approx(2.2)
    assert row(t, mode="until", stage_input="previous_output")["cycles"] == 12
