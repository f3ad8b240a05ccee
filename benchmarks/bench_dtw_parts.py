"""Time the DTW implementations on 50-point 3-D pairs and on one target against 1000 candidates.

Compared (every one sums a 1-D DTW with cost |a − b| over x, y and z, Eq. 3):

- ``dtw3``: our numba kernel (exact), the learner's hot path; ``dtw``: the same with input checks.
- compiled ``fastdtw`` (radius 1, ``dist=None``; approximate), per axis.
- ``dtaidistance.dtw.distance_fast(..., inner_dist="euclidean")`` (exact, C), per axis.
- one vs many: ``dtw_many`` (parallel and serial), a Python loop of ``dtw3``, a loop of
  dtaidistance, dtaidistance's ``distance_matrix_fast`` on the one-vs-all block, a loop of fastdtw.

Run ``python benchmarks/bench_dtw_parts.py [repeats]``; :func:`measure_dtw` returns the numbers.
Times are the median over ``repeats`` rounds of the mean time per call in a round.
"""

from __future__ import annotations

import statistics
import sys
import time
from collections.abc import Callable

import numpy as np

N_POINTS = 50  # the paper's trajectories are resampled to tens of points
N_PAIRS = 200  # distinct pairs per round, cycled through
N_CANDIDATES = 1000
SEED = 20240901


def _walks(rng: np.random.Generator, k: int, n: int) -> np.ndarray:
    return np.ascontiguousarray(np.cumsum(rng.normal(size=(k, n, 3)), axis=1))


def _per_call(fn: Callable[[int], object], calls: int, repeats: int) -> float:
    """Median over ``repeats`` rounds of the mean seconds per call of ``fn(i)``, i < calls."""
    fn(0)  # warm up: numba dispatch, caches
    rounds = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for i in range(calls):
            fn(i)
        rounds.append((time.perf_counter() - t0) / calls)
    return statistics.median(rounds)


def _once(fn: Callable[[], object], repeats: int) -> float:
    """Median seconds of ``fn()`` over ``repeats`` runs (after one warm-up run)."""
    fn()
    rounds = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        rounds.append(time.perf_counter() - t0)
    return statistics.median(rounds)


def measure_dtw(repeats: int = 5) -> dict:
    """Time every DTW variant; return seconds per call, ratios and the settings used.

    Keys: ``pair_s`` (per 50-point pair: ``dtw3``, ``dtw``, ``fastdtw_compiled_r1``,
    ``dtaidistance``), ``many_s`` (one target vs 1000 candidates, whole batch), ``ratios``
    (how many times slower each competitor is than ``dtw3`` / ``dtw_many``), ``info``.
    Missing optional packages give ``None`` entries.
    """
    import numba

    from anmrehab.metrics import dtw, dtw3, dtw_many, fastdtw_build

    rng = np.random.default_rng(SEED)
    A = _walks(rng, N_PAIRS, N_POINTS)
    B = _walks(rng, N_PAIRS, N_POINTS)
    axA = [[np.ascontiguousarray(A[i, :, k]) for k in range(3)] for i in range(N_PAIRS)]
    axB = [[np.ascontiguousarray(B[i, :, k]) for k in range(3)] for i in range(N_PAIRS)]
    target = A[0]
    cands = _walks(rng, N_CANDIDATES, N_POINTS)
    ax_t = [np.ascontiguousarray(target[:, k]) for k in range(3)]
    ax_c = [[np.ascontiguousarray(cands[j, :, k]) for j in range(N_CANDIDATES)] for k in range(3)]

    pair: dict[str, float | None] = {}
    many: dict[str, float | None] = {}
    pair["dtw3"] = _per_call(lambda i: dtw3(A[i], B[i]), N_PAIRS, repeats)
    pair["dtw"] = _per_call(lambda i: dtw(A[i], B[i]), N_PAIRS, repeats)
    many["dtw_many_parallel"] = _once(lambda: dtw_many(target, cands), repeats)
    many["dtw_many_serial"] = _once(lambda: dtw_many(target, cands, parallel=False), repeats)
    many["loop_dtw3"] = _once(lambda: [dtw3(target, c) for c in cands], repeats)

    build = fastdtw_build()
    pair["fastdtw_compiled_r1"] = None
    many["loop_fastdtw_compiled_r1"] = None
    if build == "compiled":
        from fastdtw import fastdtw

        def fd(i):
            return sum(fastdtw(axA[i][k], axB[i][k], radius=1, dist=None)[0] for k in range(3))

        pair["fastdtw_compiled_r1"] = _per_call(fd, N_PAIRS, repeats)

        def fd_many():
            return [
                sum(fastdtw(ax_t[k], ax_c[k][j], radius=1, dist=None)[0] for k in range(3))
                for j in range(N_CANDIDATES)
            ]

        many["loop_fastdtw_compiled_r1"] = _once(fd_many, max(1, repeats // 2))

    try:
        from dtaidistance import dtw as dtai
    except ImportError:
        dtai = None
    pair["dtaidistance"] = None
    many["loop_dtaidistance"] = None
    many["dtaidistance_matrix_block"] = None
    if dtai is not None:

        def dd(i):
            return sum(
                dtai.distance_fast(axA[i][k], axB[i][k], inner_dist="euclidean") for k in range(3)
            )

        pair["dtaidistance"] = _per_call(dd, N_PAIRS, repeats)

        def dd_many():
            return [
                sum(
                    dtai.distance_fast(ax_t[k], ax_c[k][j], inner_dist="euclidean")
                    for k in range(3)
                )
                for j in range(N_CANDIDATES)
            ]

        many["loop_dtaidistance"] = _once(dd_many, repeats)
        series = [[ax_t[k], *ax_c[k]] for k in range(3)]

        def dd_block():
            # Row 0 (the target) against columns 1..K, the C library's one-vs-many path.
            return sum(
                np.asarray(
                    dtai.distance_matrix_fast(
                        series[k],
                        block=((0, 1), (1, N_CANDIDATES + 1)),
                        compact=True,
                        inner_dist="euclidean",
                    )
                )
                for k in range(3)
            )

        many["dtaidistance_matrix_block"] = _once(dd_block, repeats)
        # Sanity: the exact methods agree.
        ours = dtw_many(target, cands)
        if not (np.allclose(dd_block(), ours, rtol=1e-12) and np.allclose(dd_many(), ours)):
            raise AssertionError("dtaidistance and dtw_many disagree")

    def ratio(num, den):
        return None if num is None or den is None else num / den

    ratios = {
        "fastdtw_over_dtw3": ratio(pair["fastdtw_compiled_r1"], pair["dtw3"]),
        "dtaidistance_over_dtw3": ratio(pair["dtaidistance"], pair["dtw3"]),
        "fastdtw_over_dtw": ratio(pair["fastdtw_compiled_r1"], pair["dtw"]),
        "dtaidistance_over_dtw": ratio(pair["dtaidistance"], pair["dtw"]),
        "loop_dtaidistance_over_dtw_many": ratio(
            many["loop_dtaidistance"], many["dtw_many_parallel"]
        ),
        "dtaidistance_block_over_dtw_many": ratio(
            many["dtaidistance_matrix_block"], many["dtw_many_parallel"]
        ),
        "loop_fastdtw_over_dtw_many": ratio(
            many["loop_fastdtw_compiled_r1"], many["dtw_many_parallel"]
        ),
        "serial_over_parallel": ratio(many["dtw_many_serial"], many["dtw_many_parallel"]),
    }
    info = {
        "n_points": N_POINTS,
        "n_pairs": N_PAIRS,
        "n_candidates": N_CANDIDATES,
        "repeats": repeats,
        "seed": SEED,
        "fastdtw_build": build,
        "numba_threads": numba.get_num_threads(),
        "numba": numba.__version__,
        "numpy": np.__version__,
    }
    return {"pair_s": pair, "many_s": many, "ratios": ratios, "info": info}


def _fmt(seconds: float | None) -> str:
    if seconds is None:
        return "n/a"
    if seconds < 1e-3:
        return f"{seconds * 1e6:9.2f} µs"
    return f"{seconds * 1e3:9.2f} ms"


def main(argv: list[str]) -> None:
    repeats = int(argv[1]) if len(argv) > 1 else 5
    res = measure_dtw(repeats)
    info = res["info"]
    print(
        f"DTW timings: {info['n_points']}-point 3-D random walks, median of {repeats} rounds, "
        f"fastdtw build {info['fastdtw_build']}, numba threads {info['numba_threads']}"
    )
    print("per pair:")
    for k, v in res["pair_s"].items():
        print(f"  {k:28s} {_fmt(v)}")
    print(f"one target vs {info['n_candidates']} candidates (whole batch):")
    for k, v in res["many_s"].items():
        print(f"  {k:28s} {_fmt(v)}")
    print("ratios (competitor time / ours):")
    for k, v in res["ratios"].items():
        print(f"  {k:34s} {'n/a' if v is None else f'{v:7.1f}x'}")


if __name__ == "__main__":
    main(sys.argv)
