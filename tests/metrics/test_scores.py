"""Improvement rate (Eq. 4), R² and the best-constant baseline."""

from __future__ import annotations

import math

import numpy as np
import pytest

from anmrehab.data.trajectory import Trajectory
from anmrehab.errors import OptionError, ShapeError, TrajectoryError
from anmrehab.metrics import best_constant, best_constant_dtw, dtw, improvement_rate, r2_score


def walk(rng: np.random.Generator, n: int) -> np.ndarray:
    return np.cumsum(rng.normal(size=(n, 3)), axis=0)


# --- improvement rate, Eq. 4 -------------------------------------------------------------------


@pytest.mark.parametrize(
    ("v1", "v2", "rate"),
    [(10.0, 5.0, 50.0), (4.0, 0.0, 100.0), (2.0, 2.0, 0.0), (2.0, 3.0, -50.0), (1, 0.25, 75.0)],
)
def test_improvement_rate(v1, v2, rate):
    assert improvement_rate(v1, v2) == pytest.approx(rate)
    assert type(improvement_rate(v1, v2)) is float


@pytest.mark.parametrize(
    ("v1", "v2"),
    [
        (0.0, 1.0),
        (-1.0, 1.0),
        (math.nan, 1.0),
        (math.inf, 1.0),
        (1.0, math.nan),
        (1.0, math.inf),
        (1.0, -0.5),
        ("x", 1.0),
        (None, 1.0),
    ],
)
def test_improvement_rate_refuses(v1, v2):
    with pytest.raises(OptionError, match="improvement_rate"):
        improvement_rate(v1, v2)


# --- R² ----------------------------------------------------------------------------------------


def r2_by_hand(t: np.ndarray, p: np.ndarray) -> float:
    y, f = t.ravel(), p.ravel()
    return 1.0 - ((y - f) ** 2).sum() / ((y - y.mean()) ** 2).sum()


def test_r2_perfect_and_mean():
    t = walk(np.random.default_rng(0), 30)
    assert r2_score(t, t) == 1.0
    # Predicting the mean of all flattened values scores exactly 0.
    assert r2_score(t, np.full_like(t, t.mean())) == pytest.approx(0.0, abs=1e-12)


def test_r2_matches_formula_and_is_unbounded_below():
    rng = np.random.default_rng(1)
    t, p = walk(rng, 40), walk(rng, 40)
    assert r2_score(t, p) == pytest.approx(r2_by_hand(t, p), rel=1e-12)
    far = t + 100.0
    assert r2_score(t, far) < -1.0  # no clipping at 0 (the paper's Table 3 reaches −17)


def test_r2_flattens_over_axes():
    # docs/model.md §9: one R² over the 3N flattened values, with the mean of all of them; not
    # the average of three per-axis R² values (scikit-learn's default for (N, 3) arrays).
    t = np.column_stack([np.arange(5.0), np.arange(5.0) + 10, np.arange(5.0) + 20])
    p = t + 0.5
    flat = r2_by_hand(t, p)
    per_axis = np.mean([r2_by_hand(t[:, k], p[:, k]) for k in range(3)])
    assert per_axis == pytest.approx(0.875)
    assert r2_score(t, p) == pytest.approx(flat, rel=1e-12)
    assert r2_score(t, p) > 0.99


def test_r2_constant_target():
    t = np.full((6, 3), 2.5)
    assert r2_score(t, t.copy()) == 1.0
    assert r2_score(t, t + 1e-3) == -math.inf


def test_r2_refuses_mismatch():
    with pytest.raises(ShapeError, match="resample"):
        r2_score(np.zeros((5, 3)), np.zeros((6, 3)))
    with pytest.raises(ShapeError):
        r2_score(np.zeros((5, 2)), np.zeros((5, 2)))
    bad = np.zeros((5, 3))
    bad[1, 1] = np.nan
    with pytest.raises(TrajectoryError):
        r2_score(np.zeros((5, 3)), bad)


# --- best constant -----------------------------------------------------------------------------


@pytest.mark.parametrize("n", [2, 7, 50])
def test_best_constant_is_median_and_matches_dtw(n):
    t = walk(np.random.default_rng(n), n)
    c = best_constant(t)
    assert c.shape == t.shape and c.dtype == np.float64 and c.flags.c_contiguous
    assert np.array_equal(c, np.broadcast_to(np.median(t, axis=0), t.shape))
    by_dtw = dtw(t, c)
    assert best_constant_dtw(t) == pytest.approx(by_dtw, rel=1e-12)
    assert best_constant_dtw(t) == pytest.approx(np.abs(t - np.median(t, axis=0)).sum())


def test_best_constant_is_best():
    rng = np.random.default_rng(3)
    t = walk(rng, 25)
    best = best_constant_dtw(t)
    med = np.median(t, axis=0)
    for _ in range(20):
        other = np.broadcast_to(med + rng.normal(scale=0.5, size=3), t.shape)
        assert dtw(t, other) >= best - 1e-12


def test_best_constant_accepts_trajectory():
    t = walk(np.random.default_rng(4), 10)
    assert best_constant_dtw(Trajectory(t)) == best_constant_dtw(t)
    assert np.array_equal(best_constant(Trajectory(t)), best_constant(t))
