"""The checks of a verdict: within our seeds' spread (a binomial test), ranks, who wins."""

import numpy as np
import pandas as pd
import pytest
from scipy.stats import binom

from anmrehab.experiments.verdicts import (
    expected_inside,
    ranks_agree,
    same_winner,
    spearman,
    verdict,
    within_spread,
)


def frame(inside: int, rows: int) -> pd.DataFrame:
    """``rows`` rows of our range [0, 1]; the paper's value inside in the first ``inside``."""
    paper = [0.5] * inside + [2.0] * (rows - inside)
    return pd.DataFrame({"m_min": 0.0, "m_max": 1.0, "m": 0.5, "paper_m": paper})


def test_expected_share_inside_the_range_of_n_draws():
    assert expected_inside(2) == pytest.approx(1 / 3)
    assert expected_inside(3) == pytest.approx(0.5)
    assert expected_inside(10) == pytest.approx(9 / 11)
    # by simulation: a fourth draw falls inside the range of three half the time
    rng = np.random.default_rng(0)
    x = rng.normal(size=(20000, 4))
    lo, hi = x[:, :3].min(1), x[:, :3].max(1)
    assert np.mean((x[:, 3] >= lo) & (x[:, 3] <= hi)) == pytest.approx(0.5, abs=0.02)


def test_within_spread_passes_as_expected_fails_below_and_cannot_decide_between():
    # 3 seeds, 10 rows: about 5 inside are expected
    ok = within_spread(frame(5, 10), "m", "paper_m", 3, "rate")
    assert ok.passed and "in 5 of 10 rows" in ok.text and "about 5" in ok.text
    bad = within_spread(frame(1, 10), "m", "paper_m", 3, "rate")
    assert bad.passed is False and binom.cdf(1, 10, 0.5) < 0.05  # p = 0.011
    assert "p = 0.011" in bad.text
    # 3 of 10: fewer than expected, but chance gives so few 17 % of the time: undecided
    between = within_spread(frame(3, 10), "m", "paper_m", 3, "rate")
    assert between.passed is None and "p = 0.17" in between.text and "undecided" in between.text
    # 1 of 6 with 3 seeds (3 expected; p = 0.11): undecided, never "reproduces"
    assert within_spread(frame(1, 6), "m", "paper_m", 3, "rate").passed is None
    # 3 rows cannot tell with 3 seeds: even none inside happens 1 time in 8
    assert within_spread(frame(0, 3), "m", "paper_m", 3, "rate").passed is None
    # one seed has no spread; a missing column, no check
    assert within_spread(frame(2, 4), "m", "paper_m", 1, "rate") is None
    assert within_spread(frame(2, 4), "q", "paper_m", 3, "rate") is None


def test_rows_without_both_values_are_not_counted():
    f = frame(6, 10)
    f.loc[0, "paper_m"] = np.nan  # a row only we have
    f.loc[9, "m_min"] = np.nan  # a row only the paper has
    assert "in 5 of 8 rows" in within_spread(f, "m", "paper_m", 3, "rate").text


def test_ranks_decide_only_beyond_chance():
    f = pd.DataFrame({"a": [1.0, 2.0, 3.0, 4.0], "b": [10.0, 20.0, 40.0, 30.0]})
    assert spearman(f["a"], f["b"]) == pytest.approx(0.8)
    # 4 cells at 0.8: chance gives that too often (p ≈ 0.1): undecided
    c = ranks_agree(f, "a", "b", "DTWs")
    assert c.passed is None and "4 cells" in c.text and "0.80" in c.text
    assert ranks_agree(f.assign(b=-f["b"]), "a", "b", "DTWs").passed is False  # below 0.5
    assert ranks_agree(f.head(2), "a", "b", "DTWs") is None  # fewer than 3 cells: no check
    assert ranks_agree(f.head(3), "a", "b", "DTWs").passed is None  # 3 cells cannot tell
    g = pd.DataFrame({"a": np.arange(10.0), "b": np.arange(10.0) ** 2})
    assert ranks_agree(g, "a", "b", "DTWs").passed  # 10 cells in the same order


def test_winners_decide_only_beyond_chance():
    w = same_winner([1.0, -2.0, 3.0], [2.0, -1.0, -5.0], "TL wins or loses", "rows")
    assert w.passed is None and "2 of 3 rows" in w.text and "too few" in w.text
    # 4 of 4 happens 1 time in 16 by chance: still too few to tell
    assert same_winner([1.0] * 4, [1.0] * 4, "x").passed is None
    assert same_winner([1.0] * 5, [1.0] * 5, "x").passed  # 1 in 32
    assert same_winner([1.0] * 5 + [-1.0] * 3, [1.0] * 8, "x").passed is None  # 5 of 8, p 0.36
    assert same_winner([1.0] * 3 + [-1.0] * 3, [1.0] * 6, "x").passed is False  # half
    assert same_winner([np.nan], [1.0], "x") is None


def test_verdict_drops_the_checks_it_could_not_make():
    v = verdict("rates", None, within_spread(frame(5, 10), "m", "paper_m", 3, "rate"))
    assert len(v.checks) == 1 and v.status == "reproduces"
    assert verdict("rates", None).status == "undecided"
