"""Exact dynamic time warping, per axis and summed over x, y and z (Eq. 3).

The paper (§3, Eq. 3) splits both trajectories into their x, y and z sequences, takes a 1-D DTW
per axis with the local cost |a − b| summed along the warping path (no square root), and adds
the three distances. The paper computed each 1-D DTW with FastDTW, an approximation; here the
default is exact DTW and FastDTW is an option (:mod:`anmrehab.metrics.fast`).

Three implementations compute the same numbers:

- :func:`dtw_axis_reference` — the readable specification (full cost matrix, NumPy).
- :func:`dtw_axis` — a numba kernel for one axis, two rows of memory.
- :func:`dtw3` — the hot-path numba kernel for (N, 3) against (M, 3), the three axes fused in one
  pass over the grid. It does no checks; :func:`dtw` is the checked entry point.

Tests assert that the kernels equal the reference (and dtaidistance's C DTW) on random inputs.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from anmrehab.errors import OptionError, ShapeError, TrajectoryError
from anmrehab.metrics.fast import fastdtw_distance
from anmrehab.metrics.inputs import as_points

__all__ = [
    "DTW_LIMIT",
    "as_points",
    "check_dtw_range",
    "dtw",
    "dtw3",
    "dtw_axis",
    "dtw_axis_reference",
    "dtw_bound",
    "dtw_many",
]


# --- the specification ---------------------------------------------------------------------------


def dtw_axis_reference(a, b) -> float:
    """Exact DTW distance between two 1-D sequences ``a`` (length n) and ``b`` (length m).

    The cost matrix ``D`` has one extra row and column for the empty prefixes::

        D[0, 0] = 0,   D[i, 0] = D[0, j] = +inf        (i, j ≥ 1)
        D[i, j] = |a[i-1] − b[j-1]| + min(D[i-1, j], D[i, j-1], D[i-1, j-1])

    and the distance is ``D[n, m]``: the sum of |a − b| along the cheapest warping path, with no
    square root (the per-axis term of Eq. 3). ``n`` and ``m`` may differ; both must be ≥ 1.

    This is the readable reference; :func:`dtw_axis` and :func:`dtw3` must give the same numbers.
    """
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    if a.ndim != 1 or b.ndim != 1 or a.size == 0 or b.size == 0:
        raise ShapeError(
            f"dtw_axis_reference: expected two non-empty 1-D sequences, got shapes "
            f"{a.shape} and {b.shape}"
        )
    n, m = a.size, b.size
    D = np.full((n + 1, m + 1), np.inf)
    D[0, 0] = 0.0
    for i in range(1, n + 1):
        for j in range(1, m + 1):
            cost = abs(a[i - 1] - b[j - 1])
            D[i, j] = cost + min(D[i - 1, j], D[i, j - 1], D[i - 1, j - 1])
    return float(D[n, m])


# --- numba kernels -------------------------------------------------------------------------------
# Each kernel keeps one row of D (the row above) in a buffer and walks the current row left to
# right, holding D[i, j-1] ("left") and D[i-1, j-1] ("diag") in registers. The order of
# additions is the reference's, so the results are bit-identical to it.


@njit(cache=True, nogil=True)
def dtw_axis(a, b):
    """Exact 1-D DTW of float64 sequences ``a`` (n) and ``b`` (m): see :func:`dtw_axis_reference`.

    numba kernel, O(m) memory. No checks: both must be non-empty 1-D float arrays.
    """
    n = a.shape[0]
    m = b.shape[0]
    row = np.empty(m, dtype=np.float64)  # row[j] = D[i, j+1] of the reference, for current i
    # First row (i = 1 in the reference): only moves to the right are possible.
    ai = a[0]
    acc = 0.0
    for j in range(m):
        acc = abs(ai - b[j]) + acc
        row[j] = acc
    for i in range(1, n):
        ai = a[i]
        diag = row[0]
        left = abs(ai - b[0]) + diag  # first column: only the move from above
        row[0] = left
        for j in range(1, m):
            up = row[j]
            best = up if up < diag else diag  # off the loop-carried chain (see dtw3)
            if left < best:
                best = left
            left = abs(ai - b[j]) + best
            diag = up
            row[j] = left
    return row[m - 1]


@njit(cache=True, nogil=True)
def dtw3(A, B):
    """Eq. 3: the sum over x, y, z of the exact 1-D DTW of ``A`` (N, 3) and ``B`` (M, 3).

    The hot-path kernel (callable from numba and from Python): the three axes run fused in one
    pass over the N × M grid, with one buffer of 3·M floats. No checks at all: pass validated,
    finite float64 arrays of shape (N, 3) and (M, 3), N, M ≥ 1 (see :func:`dtw` for the checked
    version).
    """
    n = A.shape[0]
    m = B.shape[0]
    row = np.empty(3 * m, dtype=np.float64)  # row[3j + k]: axis k, column j, previous row
    x = A[0, 0]
    y = A[0, 1]
    z = A[0, 2]
    sx = 0.0
    sy = 0.0
    sz = 0.0
    for j in range(m):
        sx = abs(x - B[j, 0]) + sx
        sy = abs(y - B[j, 1]) + sy
        sz = abs(z - B[j, 2]) + sz
        row[3 * j] = sx
        row[3 * j + 1] = sy
        row[3 * j + 2] = sz
    for i in range(1, n):
        x = A[i, 0]
        y = A[i, 1]
        z = A[i, 2]
        dx = row[0]
        dy = row[1]
        dz = row[2]
        lx = abs(x - B[0, 0]) + dx
        ly = abs(y - B[0, 1]) + dy
        lz = abs(z - B[0, 2]) + dz
        row[0] = lx
        row[1] = ly
        row[2] = lz
        for j in range(1, m):
            k = 3 * j
            ux = row[k]
            uy = row[k + 1]
            uz = row[k + 2]
            # min(up, left, diag) per axis. min(up, diag) first: it does not depend on the
            # previous column, so the loop-carried chain is one compare and one add per axis.
            bx = ux if ux < dx else dx
            by = uy if uy < dy else dy
            bz = uz if uz < dz else dz
            if lx < bx:
                bx = lx
            if ly < by:
                by = ly
            if lz < bz:
                bz = lz
            lx = abs(x - B[j, 0]) + bx
            ly = abs(y - B[j, 1]) + by
            lz = abs(z - B[j, 2]) + bz
            dx = ux
            dy = uy
            dz = uz
            row[k] = lx
            row[k + 1] = ly
            row[k + 2] = lz
    k = 3 * (m - 1)
    return row[k] + row[k + 1] + row[k + 2]


@njit(cache=True, nogil=True)
def _dtw_many_serial(target, candidates):
    K = candidates.shape[0]
    out = np.empty(K, dtype=np.float64)
    for k in range(K):
        out[k] = dtw3(target, candidates[k])
    return out


@njit(cache=True, nogil=True, parallel=True)
def _dtw_many_parallel(target, candidates):
    K = candidates.shape[0]
    out = np.empty(K, dtype=np.float64)
    for k in prange(K):
        out[k] = dtw3(target, candidates[k])
    return out


# --- checked entry points ------------------------------------------------------------------------

#: Largest DTW bound accepted: far above any real trajectory's DTW, far below float64's
#: largest number (1.8e308), which the sum would otherwise overflow to inf.
DTW_LIMIT = 1e300


def dtw_bound(A: np.ndarray, B: np.ndarray) -> float:
    """An upper bound of the DTW of ``A`` (N, 3) and ``B`` (M, 3): a warping path has at most
    N + M − 1 steps, each costing at most the spread of both trajectories, per axis."""
    with np.errstate(over="ignore", invalid="ignore"):
        both = np.vstack([A, B])
        spread = both.max(axis=0) - both.min(axis=0)
        return float((A.shape[0] + B.shape[0] - 1) * spread.sum())


def check_dtw_range(A: np.ndarray, B: np.ndarray, *, what: str = "the trajectories") -> None:
    """Refuse, with :class:`TrajectoryError`, coordinates so large that their DTW could
    overflow float64 (:data:`DTW_LIMIT`); NaN-free (N, 3) arrays are expected."""
    bound = dtw_bound(A, B)
    if not bound < DTW_LIMIT:
        big = max(float(np.abs(A).max()), float(np.abs(B).max()))
        raise TrajectoryError(
            f"{what}: coordinates up to {big:.3g} are too large for DTW (its sum could "
            f"overflow to inf); rescale them, e.g. to metres"
        )


def dtw(A, B, *, fast: bool = False, radius: int = 1) -> float:
    """DTW between trajectories ``A`` (N, 3) and ``B`` (M, 3), summed over x, y, z (Eq. 3).

    ``A`` and ``B`` are :class:`~anmrehab.data.trajectory.Trajectory` objects or arrays; N and M
    may differ. By default the per-axis DTW is exact (:func:`dtw3`). With ``fast=True`` it is
    the paper's FastDTW with the given ``radius`` (≥ 1), an *approximation* that is never below
    the exact value; it needs the ``fastdtw`` extra (see :mod:`anmrehab.metrics.fast`).

    Raises :class:`ShapeError` for arrays that are not (N, 3), :class:`TrajectoryError` for
    NaN/inf or fewer than 2 points, :class:`OptionError` for a bad radius (or a radius given
    without ``fast=True``).
    """
    a = as_points(A, name="first trajectory")
    b = as_points(B, name="second trajectory")
    names = [getattr(x, "name", "") for x in (A, B)]
    check_dtw_range(a, b, what=" and ".join(names) if all(names) else "the trajectories")
    if fast:
        return fastdtw_distance(a, b, radius=radius)
    if radius != 1:
        raise OptionError(f"radius={radius!r} applies only to FastDTW; pass fast=True or drop it")
    return float(dtw3(a, b))


def dtw_many(target, candidates, *, parallel: bool = True) -> np.ndarray:
    """Exact DTW (Eq. 3) of one ``target`` (N, 3) against each of K ``candidates`` (K, M, 3).

    Returns a (K,) float64 array with ``out[k] == dtw(target, candidates[k])``. With
    ``parallel=True`` the candidates are split over numba threads; each result is computed by
    the same serial kernel, so the numbers are identical to ``parallel=False``.
    """
    t = as_points(target, name="target")
    try:
        c = np.asarray(candidates, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise TrajectoryError(
            f"candidates: cannot be read as a (K, M, 3) array of numbers ({exc})"
        ) from None
    if c.ndim != 3 or c.shape[2] != 3:
        raise ShapeError(
            f"candidates: expected a (K, M, 3) array of K trajectories of x, y, z points, "
            f"got shape {c.shape}"
        )
    if c.shape[0] == 0:
        return np.empty(0, dtype=np.float64)
    if c.shape[1] < 2:
        raise TrajectoryError(f"candidates: have {c.shape[1]} point(s); at least 2 are needed")
    bad = ~np.isfinite(c)
    if bad.any():
        k, row = (int(v) for v in np.argwhere(bad)[0][:2])
        raise TrajectoryError(f"candidates: candidate {k}, row {row} holds NaN or inf")
    c = np.ascontiguousarray(c)
    kernel = _dtw_many_parallel if parallel else _dtw_many_serial
    return kernel(t, c)
