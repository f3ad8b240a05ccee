"""Scores reported beside the DTW: improvement rate (Eq. 4), R² and the best-constant baseline."""

from __future__ import annotations

import math

import numpy as np

from anmrehab.errors import OptionError, ShapeError
from anmrehab.metrics.inputs import as_points

__all__ = ["best_constant", "best_constant_dtw", "improvement_rate", "r2_score"]


def improvement_rate(v1: float, v2: float) -> float:
    """Eq. 4: the improvement rate (v1 − v2) / v1 × 100, in percent.

    ``v1`` is the initial DTW, ``v2`` the later one. ``v1`` must be finite and > 0 and ``v2``
    finite and ≥ 0 (both are DTW distances); otherwise :class:`OptionError`. A negative rate
    means the later DTW is worse.
    """
    v1 = _finite_float(v1, "v1")
    v2 = _finite_float(v2, "v2")
    if v1 <= 0.0:
        raise OptionError(
            f"improvement_rate: v1 (the initial DTW) must be > 0, got {v1!r}; a rate relative "
            f"to a zero distance is undefined"
        )
    if v2 < 0.0:
        raise OptionError(f"improvement_rate: v2 (a DTW distance) must be ≥ 0, got {v2!r}")
    return (v1 - v2) / v1 * 100.0  # Eq. 4


def r2_score(target, pred) -> float:
    """The ordinary coefficient of determination R² = 1 − SS_res / SS_tot (§4.1.1, Table 3).

    Computed over the flattened (x, y, z) values of ``target`` and ``pred``, both (N, 3) with
    the same N (point-to-point, no warping): SS_res = Σ (target − pred)², SS_tot =
    Σ (target − mean)², where the mean is that of all 3N target values. R² is unbounded below
    (the paper's Table 3 goes down to −17), although the paper's text says "from 0 to 1".

    Edge case: if SS_tot == 0 (every target value equal), R² is 1.0 when the prediction is
    exact (SS_res == 0) and −inf otherwise, the limit of 1 − SS_res / SS_tot. (scikit-learn
    returns 0.0 there by default; its ``force_finite=False`` gives the same as here.)
    """
    t = as_points(target, name="target")
    p = as_points(pred, name="prediction")
    if t.shape != p.shape:
        raise ShapeError(
            f"r2_score: target and prediction must have the same shape (R² compares them point "
            f"by point), got {t.shape} and {p.shape}; resample one of them first"
        )
    y = t.ravel()
    ss_res = float(np.sum((y - p.ravel()) ** 2))
    ss_tot = float(np.sum((y - y.mean()) ** 2))
    if ss_tot == 0.0:
        return 1.0 if ss_res == 0.0 else -math.inf
    return 1.0 - ss_res / ss_tot


def best_constant(target) -> np.ndarray:
    """The best constant trajectory under DTW: every point is the per-axis median of ``target``.

    Returns an (N, 3) float64 array (N = len(target)). A constant c against a target a has
    DTW Σ_i |a_i − c| per axis (Eq. 3: every warping path visits each target point at least
    once, and the diagonal visits each once), which the median minimises. It is the baseline a
    learned trajectory must beat: see :func:`best_constant_dtw`.
    """
    t = as_points(target, name="target")
    med = np.median(t, axis=0)
    return np.ascontiguousarray(np.broadcast_to(med, t.shape), dtype=np.float64)


def best_constant_dtw(target) -> float:
    """DTW (Eq. 3) between ``target`` and :func:`best_constant` of it: Σ |target − per-axis median|.

    Equal to ``dtw(target, best_constant(target))`` and computed directly in O(N).
    """
    t = as_points(target, name="target")
    return float(np.sum(np.abs(t - np.median(t, axis=0))))


def _finite_float(v, name: str) -> float:
    try:
        f = float(v)
    except (TypeError, ValueError):
        raise OptionError(f"improvement_rate: {name} must be a number, got {v!r}") from None
    if not math.isfinite(f):
        raise OptionError(f"improvement_rate: {name} must be finite, got {f!r}")
    return f
