"""FastDTW, the paper's DTW (§3, Eq. 3 computed with the ``fastdtw`` package): an APPROXIMATION.

FastDTW (Salvador & Chan 2007) restricts DTW to a band of ``radius`` cells around a path found
on coarsened copies of the sequences. Its result is the cost of *a* warping path, so it is never
below the exact DTW (:func:`anmrehab.metrics.dtw.dtw3`), and at the paper's lengths it is both
slower and less accurate than exact DTW. Everything this module returns must be reported as
approximate, with its radius.

``fastdtw`` is an optional extra. ``pip install fastdtw`` can silently give the pure-Python
build, about 40× slower than the compiled (Cython) one, and the two builds choose different
paths on ties, so their values can differ; :func:`fastdtw_build` says which one is installed.
See docs/metrics.md ("The compiled FastDTW build") for how to get the compiled build.
"""

from __future__ import annotations

import numpy as np

from anmrehab.errors import MissingExtraError
from anmrehab.metrics.inputs import as_points, check_radius

__all__ = ["fastdtw_build", "fastdtw_distance"]

_INSTALL_HINT = (
    'FastDTW needs the optional fastdtw package: pip install "anmrehab[fastdtw]"; for the '
    "compiled build (about 40x faster than the pure-Python one pip may give you) see the README "
    'section "FastDTW" or docs/metrics.md. Exact DTW (the default, without --fast / fast=True) '
    "needs nothing extra."
)


def _import_fastdtw():
    try:
        import fastdtw
    except ImportError:
        raise MissingExtraError(_INSTALL_HINT) from None
    return fastdtw


def fastdtw_build() -> str | None:
    """Which ``fastdtw`` build is installed: ``"compiled"``, ``"pure-python"`` or ``None``."""
    try:
        import fastdtw
    except ImportError:
        return None
    # fastdtw/__init__.py imports from the Cython module ``fastdtw._fastdtw`` and falls back to
    # the pure-Python ``fastdtw.fastdtw`` when the extension is missing.
    module = getattr(fastdtw.fastdtw, "__module__", "")
    return "compiled" if module == "fastdtw._fastdtw" else "pure-python"


def fastdtw_distance(A, B, radius: int = 1) -> float:
    """APPROXIMATE DTW of the paper (Eq. 3 with FastDTW): Σ over x, y, z of 1-D FastDTW.

    Per axis this is ``fastdtw.fastdtw(a, b, radius=radius, dist=None)[0]``. With ``dist=None``
    and 1-D float64 arrays the compiled build computes the local cost |a − b| in C; a Python
    ``dist`` (such as ``lambda x, y: abs(x - y)``, the same cost) would call back into Python for
    every cell. The pure-Python build also uses |a − b| for ``dist=None``.

    ``A`` (N, 3) and ``B`` (M, 3) are trajectories or arrays; ``radius`` is an integer ≥ 1.
    The result is ≥ the exact DTW and equals 0 for identical inputs. Raises
    :class:`~anmrehab.errors.MissingExtraError` when ``fastdtw`` is not installed.
    """
    radius = check_radius(radius)
    a = as_points(A, name="first trajectory")
    b = as_points(B, name="second trajectory")
    fastdtw = _import_fastdtw()
    total = 0.0
    for k in range(3):
        ak = np.ascontiguousarray(a[:, k])
        bk = np.ascontiguousarray(b[:, k])
        total += float(fastdtw.fastdtw(ak, bk, radius=radius, dist=None)[0])
    return total
