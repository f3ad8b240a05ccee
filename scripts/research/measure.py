"""Search dynamics and decoding density of the ANM and the baselines (docs/learner-screen.md,
"What the search does").

For each suite, learner and seed, one instrumented run per task; per evaluated offspring (a
mutated copy or a mutated mask; for the GA and CMA-ES every candidate) the RMS change of its
output from the elite's, in units of each group's output range; whether it is *neutral*
(output identical to the elite's); whether it improves. At the end of each ANM run, the
elite's decoding: how many interval values fall into each control cell.

Usage:
    python scripts/research/measure.py --suite toronto --seeds 100:103 [--evals 1600]
        [--range bounds] [--setting "xanm:counts=1"] ... [--out FILE.md]
"""

from __future__ import annotations

import argparse
import os
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import numpy as np

HERE = Path(__file__).resolve().parent
sys.path[:0] = [str(HERE), str(HERE.parent)]

import prototypes as P  # noqa: E402

import compare_learners as cl  # noqa: E402


class Recorder:
    """A task seen through a recorder: every fitness call's sequences and value, with the
    change from the best output so far (the GA's elite; CMA-ES's best)."""

    def __init__(self, task):
        self._task = task
        self.best, self.best_seqs, self.rows = np.inf, None, []
        self.span = np.diff(np.asarray(task.output_bounds, float), axis=1)[:, 0]

    def __getattr__(self, name):
        return getattr(self._task, name)

    def fitness(self, seqs):
        f = float(self._task.fitness(seqs))
        if self.best_seqs is not None:
            d = (np.asarray(seqs) - self.best_seqs) / self.span[:, None]
            same = bool(np.array_equal(seqs, self.best_seqs))
            self.rows.append(
                (len(self.rows), "x", -1, float(np.sqrt(np.mean(d**2))), same, f, self.best)
            )
        if f < self.best:
            self.best, self.best_seqs = f, np.array(seqs, copy=True)
        return f


def cell_counts(anm: P.XANM) -> np.ndarray:
    """(G, K) interval values per control cell of the elite under its mask (time decoding,
    today's cells unless the prototype says otherwise)."""
    st, p, x = anm.state, anm.params, anm.proto
    raster = anm._elite_eff()
    m, t_steps = raster.shape
    g_n = int(anm.task.n_groups)
    per = m // g_n
    k = p.n_controls
    n_in = int(np.asarray(anm.task.input_points).shape[0])
    span = t_steps - 1 if x.lag < 0 else (n_in - 1) * p.delta_in + x.lag
    out = np.zeros((g_n, k))
    for g in range(g_n):
        trains = []
        idx = [n for n in range(g * per, (g + 1) * per) if st.mask[n]]
        if x.trains == "neuron":
            trains = [np.flatnonzero(raster[n]) for n in idx]
        else:
            merged = np.sort(np.concatenate([np.flatnonzero(raster[n]) for n in idx] or [[]]))
            trains = [merged]
        for tr in trains:
            if tr.size < 2:
                continue
            pos = (tr[:-1] + tr[1:]) / 2 / span * (k - 1)
            if x.cells == "hat":
                for q in pos:
                    i0 = min(int(q), k - 1)
                    f = q - i0 if i0 < k - 1 else 0.0
                    out[g, i0] += 1 - f
                    if i0 < k - 1:
                        out[g, i0 + 1] += f
            else:
                for q in pos:
                    out[g, min(int(np.floor(q + 0.5)), k - 1)] += 1
    return out


def spikes_per_group(anm: P.XANM) -> float:
    st = anm.state
    raster = anm._elite_eff()
    g_n = int(anm.task.n_groups)
    per = raster.shape[0] // g_n
    return float(
        np.mean(
            [
                sum(raster[n].sum() for n in range(g * per, (g + 1) * per) if st.mask[n])
                for g in range(g_n)
            ]
        )
    )


def one(job):
    setting, suite, key, seed, budget, out_range, plugin = job
    cl.load_plugin(plugin)
    name, opts = cl.parse_setting(setting)
    task = cl.make_task(suite, key, seed, out_range)
    rng = cl.run_rng(suite, "anm" if name == "xanm" else name, key, seed)
    res = {"task": key, "seed": seed}
    if name in ("anm", "xanm"):
        log = []
        learner = P.XANMLearner(log=log, **opts)
        h = learner.run(task, budget, rng)
        anm = P.XANM.__new__(P.XANM)  # a view of the end state for the decoding figures
        anm.__dict__.update(
            state=h.state,
            params=P.params_for(learner.params, task),
            proto=learner.proto,
            task=task,
            _buf=np.empty((0, 0), np.uint8),
            _ebuf=np.empty((0, 0), np.uint8),
        )
        res["cells"] = cell_counts(anm).tolist()
        res["spikes"] = spikes_per_group(anm)
        rows = log
        res["cycles"] = h.info["cycles"]
    else:
        rec = Recorder(task)
        h = cl.build_learner(name, opts).run(rec, budget, rng)
        rows = rec.rows
    res["rows"] = [(r[0], r[1], r[2], r[3], r[4], r[5] < r[6]) for r in rows]
    res["final"] = h.final / task.best_constant_dtw()
    res["box_ratio"] = (
        float(
            np.median(
                np.diff(np.asarray(task.reach()), axis=0)[0]
                / np.maximum(np.ptp(task.target, axis=0), 1e-9)
            )
        )
        if hasattr(task, "reach")
        else float("nan")
    )
    return res


def summarise(results, label: str) -> dict:
    rows = [r for res in results for r in res["rows"]]
    change = np.array([r[3] for r in rows])
    neutral = np.array([r[4] for r in rows])
    better = np.array([r[5] for r in rows])
    # the second half of each run, by the order of its records
    late = []
    for res in results:
        n = len(res["rows"])
        late += [r[5] for r in res["rows"][n // 2 :]]
    out = {
        "setting": label,
        "offspring": len(rows),
        "change (median, non-neutral)": np.median(change[~neutral]) if (~neutral).any() else np.nan,
        "change q25–q75": (
            f"{np.percentile(change[~neutral], 25):.3f}–{np.percentile(change[~neutral], 75):.3f}"
            if (~neutral).any()
            else ""
        ),
        "change < 1 %": float(np.mean(change[~neutral] < 0.01)) if (~neutral).any() else np.nan,
        "improving change (median)": np.median(change[better]) if better.any() else np.nan,
        "neutral": float(neutral.mean()) if rows else np.nan,
        "improving, 2nd half": float(np.mean(late)) if late else np.nan,
        "final / b.c. (median)": float(np.median([r["final"] for r in results])),
        "output range / target range": float(np.median([r["box_ratio"] for r in results])),
    }
    cells = [np.asarray(r["cells"]) for r in results if "cells" in r]
    if cells:
        c = np.stack(cells)  # runs × G × K
        out.update(
            {
                "intervals per cell (median)": float(np.median(c)),
                "empty cells": float(np.mean(c == 0)),
                "single-interval cells": float(np.mean(c == 1)),
                "last cell empty": float(np.mean(c[:, :, -1] == 0)),
                "first cell empty": float(np.mean(c[:, :, 0] == 0)),
                "spikes per group (median)": float(np.median([r["spikes"] for r in results])),
            }
        )
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--suite", default="toronto")
    ap.add_argument("--seeds", default="100:103")
    ap.add_argument("--evals", type=int, default=1600)
    ap.add_argument("--range", default="bounds")
    ap.add_argument("--setting", action="append", default=None)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    lo, hi = (int(v) for v in args.seeds.split(":"))
    settings = args.setting or ["anm", "ga", "cmaes"]
    plugin = str(HERE / "prototypes.py")
    table = []
    with ProcessPoolExecutor(args.workers) as pool:
        for s in settings:
            jobs = [
                (s, args.suite, k, seed, args.evals, args.range, plugin)
                for k in cl.suite_tasks(args.suite)
                for seed in range(lo, hi)
            ]
            table.append(summarise(list(pool.map(one, jobs)), s))
            print(f"  {s} done", file=sys.stderr, flush=True)
    keys = list(dict.fromkeys(k for t in table for k in t if k != "setting"))

    def fmt(v):
        return f"{v:.3f}" if isinstance(v, float | np.floating) else str(v)

    lines = ["| quantity | " + " | ".join(f"`{t['setting']}`" for t in table) + " |"]
    lines.append("|---" + "|---:" * len(table) + "|")
    lines += [f"| {k} | " + " | ".join(fmt(t.get(k, "")) for t in table) + " |" for k in keys]
    text = (
        f"Suite `{args.suite}`, output range `{args.range}`, seeds {lo}–{hi - 1}, "
        f"{args.evals:,} evaluations\n\n" + "\n".join(lines) + "\n"
    )
    print(text)
    if args.out:
        Path(args.out).write_text(text)


if __name__ == "__main__":
    main()
