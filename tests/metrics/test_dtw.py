"""Exact DTW (Eq. 3): the numba kernels against the reference and against dtaidistance's C DTW."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from anmrehab.data.trajectory import Trajectory
from anmrehab.errors import OptionError, ShapeError, TrajectoryError
from anmrehab.metrics import dtw, dtw3, dtw_axis, dtw_axis_reference, dtw_many

dtai = pytest.importorskip("dtaidistance.dtw")

LENGTHS = [(2, 2), (5, 5), (50, 50), (50, 37), (13, 61), (2, 40), (40, 2)]


def walk(rng: np.random.Generator, n: int) -> np.ndarray:
    """A 3-D random walk of n points, the shape of a trajectory."""
    return np.cumsum(rng.normal(size=(n, 3)), axis=0)


def dtai_dtw3(A: np.ndarray, B: np.ndarray) -> float:
    # inner_dist='euclidean' is |a − b| for 1-D series and its result step is the identity (no
    # square root; dtaidistance/innerdistance.py, class Euclidean): the per-axis term of Eq. 3.
    return sum(
        dtai.distance_fast(
            np.ascontiguousarray(A[:, k]), np.ascontiguousarray(B[:, k]), inner_dist="euclidean"
        )
        for k in range(3)
    )


def ref_dtw3(A: np.ndarray, B: np.ndarray) -> float:
    return sum(dtw_axis_reference(A[:, k], B[:, k]) for k in range(3))


# --- agreement ---------------------------------------------------------------------------------


def test_reference_small_example():
    # fastdtw's docstring example: [1..5] vs [2, 3, 4] has DTW 2 (|1-2| + |5-4|).
    assert dtw_axis_reference([1.0, 2, 3, 4, 5], [2.0, 3, 4]) == 2.0
    assert dtw_axis(np.array([1.0, 2, 3, 4, 5]), np.array([2.0, 3, 4])) == 2.0


@pytest.mark.parametrize(("n", "m"), LENGTHS)
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_exact_equals_dtaidistance(n, m, seed):
    rng = np.random.default_rng([seed, n, m])
    A, B = walk(rng, n), walk(rng, m)
    expected = dtai_dtw3(A, B)
    assert dtw(A, B) == pytest.approx(expected, abs=1e-9, rel=1e-12)
    assert dtw3(A, B) == pytest.approx(expected, abs=1e-9, rel=1e-12)


@pytest.mark.parametrize(("n", "m"), LENGTHS)
def test_kernels_equal_reference(n, m):
    rng = np.random.default_rng([7, n, m])
    A, B = walk(rng, n), walk(rng, m)
    ref = ref_dtw3(A, B)
    assert abs(dtw3(A, B) - ref) <= 1e-12 * max(1.0, ref)
    for k in range(3):
        a, b = np.ascontiguousarray(A[:, k]), np.ascontiguousarray(B[:, k])
        r = dtw_axis_reference(a, b)
        assert abs(dtw_axis(a, b) - r) <= 1e-12 * max(1.0, r)


finite = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)


@settings(max_examples=60, deadline=None)
@given(
    arrays(np.float64, st.tuples(st.integers(2, 25), st.just(3)), elements=finite),
    arrays(np.float64, st.tuples(st.integers(2, 25), st.just(3)), elements=finite),
)
def test_hypothesis_kernel_reference_dtaidistance(A, B):
    ref = ref_dtw3(A, B)
    tol = 1e-12 * max(1.0, ref)
    assert abs(dtw3(A, B) - ref) <= tol
    assert abs(dtai_dtw3(A, B) - ref) <= 1e-9 * max(1.0, ref)


# --- properties --------------------------------------------------------------------------------


@pytest.mark.parametrize("n", [2, 17, 50])
def test_identity_is_zero(n):
    A = walk(np.random.default_rng(n), n)
    assert dtw(A, A) == 0.0
    assert dtw3(A, A) == 0.0


@pytest.mark.parametrize(("n", "m"), LENGTHS)
def test_symmetric(n, m):
    rng = np.random.default_rng([11, n, m])
    A, B = walk(rng, n), walk(rng, m)
    assert dtw(A, B) == pytest.approx(dtw(B, A), rel=1e-12, abs=1e-12)


def test_sum_of_axes():
    rng = np.random.default_rng(3)
    A, B = walk(rng, 30), walk(rng, 20)
    per_axis = [
        dtw_axis(np.ascontiguousarray(A[:, k]), np.ascontiguousarray(B[:, k])) for k in range(3)
    ]
    assert dtw(A, B) == pytest.approx(sum(per_axis), rel=1e-12)


def test_accepts_trajectories_lists_and_non_contiguous():
    rng = np.random.default_rng(4)
    A, B = walk(rng, 20), walk(rng, 25)
    expected = dtw(A, B)
    assert dtw(Trajectory(A), Trajectory(B)) == expected
    assert dtw(A.tolist(), B.tolist()) == expected
    wide = np.zeros((20, 6))
    wide[:, ::2] = A  # a strided view
    assert dtw(wide[:, ::2], B) == expected
    assert dtw(np.asfortranarray(A), B) == expected


def test_dtw3_callable_from_numba():
    from numba import njit

    @njit
    def best_of(target, cands):  # how the learner calls it in its hot loop
        best = np.inf
        for k in range(cands.shape[0]):
            d = dtw3(target, cands[k])
            if d < best:
                best = d
        return best

    rng = np.random.default_rng(6)
    target = walk(rng, 20)
    cands = np.stack([walk(rng, 20) for _ in range(5)])
    assert best_of(target, cands) == min(dtw(target, c) for c in cands)


def test_dtw_returns_python_float():
    rng = np.random.default_rng(5)
    assert type(dtw(walk(rng, 5), walk(rng, 6))) is float


# --- dtw_many ----------------------------------------------------------------------------------


@pytest.mark.parametrize("m", [50, 33])
def test_dtw_many_equals_loop(m):
    rng = np.random.default_rng([12, m])
    target = walk(rng, 50)
    cands = np.stack([walk(rng, m) for _ in range(64)])
    loop = np.array([dtw(target, c) for c in cands])
    par = dtw_many(target, cands)
    ser = dtw_many(target, cands, parallel=False)
    assert par.shape == (64,)
    assert np.array_equal(par, loop)  # bit-identical: same kernel per candidate
    assert np.array_equal(ser, loop)


def test_dtw_many_empty_and_bad():
    target = walk(np.random.default_rng(0), 10)
    assert dtw_many(target, np.empty((0, 10, 3))).shape == (0,)
    with pytest.raises(ShapeError, match=r"\(K, M, 3\)"):
        dtw_many(target, np.zeros((4, 10, 2)))
    with pytest.raises(ShapeError):
        dtw_many(target, np.zeros((10, 3)))
    bad = np.zeros((3, 10, 3))
    bad[2, 5, 1] = np.nan
    with pytest.raises(TrajectoryError, match="candidate 2, row 5"):
        dtw_many(target, bad)
    with pytest.raises(TrajectoryError, match="at least 2"):
        dtw_many(target, np.zeros((3, 1, 3)))


# --- bad input ---------------------------------------------------------------------------------

GOOD = np.zeros((10, 3))


@pytest.mark.parametrize(
    "bad",
    [np.zeros(10), np.zeros((10, 2)), np.zeros((10, 4)), np.zeros((2, 10, 3)), np.zeros(())],
    ids=["1-D", "(N,2)", "(N,4)", "3-D", "scalar"],
)
def test_bad_shapes_refused(bad):
    with pytest.raises(ShapeError, match=r"\(N, 3\)"):
        dtw(bad, GOOD)
    with pytest.raises(ShapeError, match=r"\(N, 3\)"):
        dtw(GOOD, bad)


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_non_finite_refused(value):
    bad = np.zeros((10, 3))
    bad[4, 2] = value
    with pytest.raises(TrajectoryError, match="row 4"):
        dtw(bad, GOOD)
    with pytest.raises(TrajectoryError, match="second trajectory"):
        dtw(GOOD, bad)


def test_too_short_and_non_numeric_refused():
    with pytest.raises(TrajectoryError, match="at least 2"):
        dtw(np.zeros((1, 3)), GOOD)
    with pytest.raises(TrajectoryError, match="numbers"):
        dtw([["a", "b", "c"], ["d", "e", "f"]], GOOD)
    with pytest.raises((ShapeError, TrajectoryError)):
        dtw([[1.0, 2.0, 3.0], [1.0, 2.0]], GOOD)  # ragged


def test_radius_without_fast_refused():
    with pytest.raises(OptionError, match="fast=True"):
        dtw(GOOD, GOOD, radius=3)


def test_reference_refuses_bad_shapes():
    with pytest.raises(ShapeError):
        dtw_axis_reference(np.zeros((3, 3)), np.zeros(3))
    with pytest.raises(ShapeError):
        dtw_axis_reference(np.zeros(0), np.zeros(3))
