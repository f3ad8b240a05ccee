"""FastDTW (approximate): an upper bound of exact DTW; a clear error when the extra is missing."""

from __future__ import annotations

import builtins

import numpy as np
import pytest

from anmrehab.errors import MissingExtraError, OptionError, ShapeError
from anmrehab.metrics import dtw, fastdtw_build, fastdtw_distance


def walk(rng: np.random.Generator, n: int) -> np.ndarray:
    return np.cumsum(rng.normal(size=(n, 3)), axis=0)


def test_build_reported():
    assert fastdtw_build() in {"compiled", "pure-python", None}


def test_upper_bound_of_exact_on_random_walks():
    fastdtw = pytest.importorskip("fastdtw")
    rng = np.random.default_rng(2024)
    for _ in range(40):
        n, m = (int(v) for v in rng.integers(10, 60, size=2))
        A, B = walk(rng, n), walk(rng, m)
        exact = dtw(A, B)
        for radius in (1, 2):
            approx = fastdtw_distance(A, B, radius=radius)
            assert approx >= exact - 1e-9
            assert dtw(A, B, fast=True, radius=radius) == approx
        # Same value as the paper's call with a Python |a − b| (the slow callback path).
        slow = sum(
            fastdtw.fastdtw(A[:, k], B[:, k], radius=1, dist=lambda x, y: abs(x - y))[0]
            for k in range(3)
        )
        assert fastdtw_distance(A, B) == pytest.approx(slow, rel=1e-12, abs=1e-12)


def test_identical_inputs_give_zero():
    pytest.importorskip("fastdtw")
    A = walk(np.random.default_rng(1), 50)
    assert fastdtw_distance(A, A) == 0.0


def test_large_radius_is_exact():
    pytest.importorskip("fastdtw")
    rng = np.random.default_rng(9)
    A, B = walk(rng, 20), walk(rng, 15)
    assert fastdtw_distance(A, B, radius=40) == pytest.approx(dtw(A, B), rel=1e-12)


@pytest.mark.parametrize("radius", [0, -1, 1.5, True, "1"])
def test_bad_radius(radius):
    A = np.zeros((5, 3))
    with pytest.raises(OptionError, match="radius"):
        fastdtw_distance(A, A, radius=radius)


def test_bad_shape():
    with pytest.raises(ShapeError):
        fastdtw_distance(np.zeros((5, 2)), np.zeros((5, 3)))


def test_missing_extra(monkeypatch):
    real_import = builtins.__import__

    def fake_import(name, *args, **kwargs):
        if name == "fastdtw" or name.startswith("fastdtw."):
            raise ImportError("No module named 'fastdtw'")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", fake_import)
    assert fastdtw_build() is None
    A = np.zeros((5, 3))
    with pytest.raises(MissingExtraError, match=r'pip install "anmrehab\[fastdtw\]"'):
        fastdtw_distance(A, A)
    with pytest.raises(MissingExtraError, match="README"):
        dtw(A, A, fast=True)
