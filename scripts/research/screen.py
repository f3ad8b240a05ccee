"""One screen: settings × suites through ``scripts/compare_learners.py``, in one table.

A setting is a ``compare_learners.py`` setting with an optional output range after ``@``
(``xanm:counts=1@around``; default ``bounds``); the range applies to the Cartesian suites
(``compare_learners.py --range``) and is ignored on the arm's. Every setting is paired with
the first (same task and seed): wins (lower final DTW) and the Wilcoxon signed-rank p.
Runs are cached as ``compare_learners.py`` caches them, so a setting shared between screens
runs once.

Usage:
    python scripts/research/screen.py anm "xanm:counts=1" ga --suites world,cartesian,toronto \\
        --seeds 100:103 --evals 1600 [--cache FILE] [--out FILE.md] [--ga-ratio]
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import numpy as np

HERE = Path(__file__).resolve().parent
sys.path[:0] = [str(HERE.parent)]

import compare_learners as cl  # noqa: E402

PLUGIN = str(HERE / "prototypes.py")


def split(setting: str) -> tuple[str, str]:
    s, _, r = setting.partition("@")
    return s, (r or "bounds")


def medians(cache, setting, suite, seeds, evals):
    s, r = split(setting)
    r = "bounds" if suite in cl.ARM_SUITES else r
    tasks = cl.suite_tasks(suite)
    return {e: cl.ratios(cache, s, suite, tasks, seeds, max(evals), e, r).ravel() for e in evals}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("settings", nargs="+")
    ap.add_argument("--suites", default="world,cartesian,toronto")
    ap.add_argument("--seeds", default="100:103")
    ap.add_argument("--evals", default="1600")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--cache", default=".cache/compare_learners.jsonl")
    ap.add_argument("--out", default=None)
    ap.add_argument(
        "--ga-ratio",
        action="store_true",
        help="also each setting's median over the GA's median with the same range",
    )
    args = ap.parse_args()
    from scipy.stats import wilcoxon

    cl.load_plugin(PLUGIN)
    lo, hi = (int(v) for v in args.seeds.split(":"))
    seeds = list(range(lo, hi))
    evals = [int(v) for v in args.evals.split(",")]
    suites = args.suites.split(",")
    settings = list(args.settings)
    if args.ga_ratio:
        for s in list(settings):
            ga = "ga@" + split(s)[1]
            if ga not in settings:
                settings.append(ga)
    cache: dict = {}
    for suite in suites:
        by_range: dict[str, list[str]] = {}
        for s in settings:
            name, r = split(s)
            r = "bounds" if suite in cl.ARM_SUITES else r
            by_range.setdefault(r, [])
            if name not in by_range[r]:
                by_range[r].append(name)
        for r, names in by_range.items():
            print(f"{suite} @ {r}: {len(names)} settings", file=sys.stderr, flush=True)
            cache.update(
                cl.run_all(names, suite, seeds, evals, args.workers, Path(args.cache), r, PLUGIN)
            )
    head = ["setting"]
    for suite in suites:
        for e in evals:
            head += [f"{suite} {e:,}", "wins", "p"] + (["/ GA"] if args.ga_ratio else [])
    lines = ["| " + " | ".join(head) + " |", "|---" + "|---:" * (len(head) - 1) + "|"]
    ref = {suite: medians(cache, settings[0], suite, seeds, evals) for suite in suites}
    for s in settings:
        cells = [f"`{s}`"]
        for suite in suites:
            m = medians(cache, s, suite, seeds, evals)
            ga = medians(cache, "ga@" + split(s)[1], suite, seeds, evals) if args.ga_ratio else None
            for e in evals:
                r, f = m[e], ref[suite][e]
                cells.append(f"{np.median(r):.3f}")
                if s == settings[0]:
                    cells += ["–", "–"]
                else:
                    d = r - f
                    p = wilcoxon(r, f).pvalue if np.any(d != 0) else math.nan
                    cells += [f"{int((r < f).sum())}/{r.size}", f"{p:.1g}"]
                if ga is not None:
                    cells.append(f"{np.median(r) / np.median(ga[e]):.2f}")
        lines.append("| " + " | ".join(cells) + " |")
    text = (
        f"Seeds {lo}–{hi - 1}; median final DTW / best constant; wins and Wilcoxon p against "
        f"`{settings[0]}` (same task and seed).\n\n" + "\n".join(lines) + "\n"
    )
    print(text)
    if args.out:
        Path(args.out).write_text(text)


if __name__ == "__main__":
    main()
