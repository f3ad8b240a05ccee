"""Experiment tables at smoke scale: the paper's columns, the best constant, the baselines."""

import numpy as np
import pytest

from anmrehab.experiments.world import reproduce
from anmrehab.parallel import SerialExecutor
from anmrehab.report.tables import display_frame


@pytest.fixture(scope="module")
def sections(tmp_path_factory):
    p = reproduce.plan("smoke", 2, tmp_path_factory.mktemp("smoke"))
    records = p.run(SerialExecutor())
    return {t.id: t for sec in reproduce.results(p, records) for t in sec.tables}


def test_every_table_is_there(sections):
    assert set(sections) == {f"table{i}" for i in range(3, 12)}


@pytest.mark.parametrize(
    ("table", "paper_cols"),
    [
        ("table3", ["paper_dtw_600", "paper_improvement_rate_pct", "paper_r2"]),
        ("table4", ["paper_first", "paper_after", "paper_improvement_rate_pct"]),
        ("table5", ["paper_after"]),
        ("table6", ["paper_after"]),
        ("table7", ["paper_after"]),
        (
            "table8",
            [
                "paper_without_tl_1",
                "paper_with_tl_1",
                "paper_improvement_rate_1_pct",
                "paper_without_tl_800",
                "paper_with_tl_800",
                "paper_improvement_rate_800_pct",
            ],
        ),
        ("table9", ["paper_first_cycle_dtw"]),
        ("table10", ["paper_first_cycle_dtw"]),
        ("table11", ["paper_first_cycle_dtw"]),
    ],
)
def test_paper_and_best_constant_columns(sections, table, paper_cols):
    t = sections[table]
    assert set(paper_cols) <= set(t.summary.columns)
    assert "best_constant" in t.summary.columns and (t.summary["best_constant"] > 0).all()
    shown = display_frame(t).columns
    assert any(h.endswith("(paper)") for h in shown)
    assert any("best-constant" in h for h in shown)
    assert not t.summary[paper_cols].isna().all().any()  # the paper's numbers are joined
    assert set(t.per_seed["seed"]) == {0, 1}


def test_spread_columns(sections):
    s = sections["table3"].summary
    for m in ("dtw_report", "rate_report", "r2_report"):
        assert (s[f"{m}_q25"] <= s[m]).all() and (s[m] <= s[f"{m}_q75"]).all()
        assert (s[f"{m}_min"] <= s[f"{m}_q25"]).all()


def test_transfer_table_has_what_a_transfer_is_worth(sections):
    s = sections["table8"].summary
    for col in (
        "carry_over",
        "scratch_total",
        "rate_total",
        "wins_1",
        "wins_n",
        "wins_total",
        "target_distance",
    ):
        assert col in s.columns
    assert all(w.endswith("/2") for w in s["wins_n"])
    ps = sections["table8"].per_seed
    # with TL at cycle 1 can only improve on the carry-over (the elite is kept)
    assert (ps["with_1"] <= ps["carry_over"] + 1e-12).all()


def test_cross_task_tables(sections):
    for t in ("table9", "table10", "table11"):
        s = sections[t].summary
        assert (s["from"] != s["to"]).all()
        assert np.all(s["first"] <= s["carry_over"] + 1e-12)
        assert "target_distance" in s.columns
