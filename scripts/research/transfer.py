"""Warm against cold start at equal target budget and at equal total budget
(docs/learner-screen.md, "Transfer").

Two designs:

- ``toronto`` (Tables 13–19's): per movement and arm of the synthetic TRSP stand-in (seed 0),
  the healthy participants' clusters (Fig. 12); each cluster's representative learns its
  compensatory → normal movement from scratch with B evaluations (the source); each other
  member learns its own compensatory → normal movement from the representative's end state
  (*warm*, B evaluations) and from scratch (*cold*, read at B and at 2B = the total of source
  and target). The chain's tasks share one output range (an ``around`` is resolved over every
  trajectory of the movement and arm) and the movement-and-arm bounds.
- ``world`` (Table 8's, as ``anmrehab compare``): the 4-DOF movement learned from the seed's
  random movement with B evaluations, then each of the other 14 from its end state; cold the
  same, from scratch.

Usage:
    python scripts/research/transfer.py anm "xanm:counts=1" ga cmaes --design toronto \\
        --seeds 100:105 --budget 1600 [--range around] [--cache FILE] [--out FILE.md]
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed
from functools import lru_cache
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import numpy as np

HERE = Path(__file__).resolve().parent
sys.path[:0] = [str(HERE.parent)]

import compare_learners as cl  # noqa: E402

PLUGIN = str(HERE / "prototypes.py")


@lru_cache(maxsize=1)
def toronto_chains():
    """[(movement_side, representative, [members]), ...] and the trajectories."""
    from anmrehab.experiments.toronto.data import load_or_synthesize, prepare

    ds, info = load_or_synthesize(None, synth_seed=0)
    data = prepare(ds, info)
    chains, traj, bounds = [], {}, {}
    for name, td in sorted(data.tasks.items()):
        bounds[name] = td.bounds
        for s in td.compensatory:
            traj[(name, s)] = (td.compensatory[s], td.normal[s])
        for _, (rep, members) in sorted(td.members().items()):
            if members:
                chains.append((name, rep, tuple(members)))
    return chains, traj, bounds


def _range_for(name: str, out_range: str, traj, bounds):
    from anmrehab.tasks import OutputRange

    if out_range == "class":
        b = bounds[name]
        return OutputRange("box", box=(tuple(b[0]), tuple(b[1])))
    every = [t for (n, _), pair in traj.items() if n == name for t in pair]
    return OutputRange.parse(out_range).resolve(every)


def run_chain(job) -> dict:
    setting, design, chain, seed, budget, out_range, plugin = job
    from anmrehab.experiments.framework.spec import stable_hash
    from anmrehab.experiments.world import movements as world
    from anmrehab.tasks import CartesianTask

    cl.load_plugin(plugin)
    name, opts = cl.parse_setting(setting)
    learner = cl.build_learner(name, opts)
    stream = getattr(learner, "stream_name", name)

    def rng(*parts):
        key = "/".join(["transfer", design, stream, *map(str, parts)])
        return np.random.Generator(
            np.random.PCG64(np.random.SeedSequence([seed, stable_hash(key)]))
        )

    if design == "toronto":
        mv, rep, members = chain
        _, traj, bounds = toronto_chains()
        rng_ = _range_for(mv, out_range, traj, bounds)

        def task(s):
            inp, tgt = traj[(mv, s)]
            return CartesianTask(inp, tgt, bounds[mv], name=f"{mv}/{s}", output_range=rng_)

        source, targets = task(rep), [(m, task(m)) for m in members]
    else:
        source = world.task(world.RANDOM, chain[0], seed=seed)
        targets = [(c, world.task(world.RANDOM, c, seed=seed)) for c in chain[1]]
    src = learner.run(source, budget, rng("source", chain[0] if design == "world" else rep))
    rows = []
    for m, t in targets:
        bc = float(t.best_constant_dtw())
        warm = learner.run(t, budget, rng("warm", m), start=src)
        cold = learner.run(t, 2 * budget, rng("cold", m))
        rows.append(
            {
                "target": m,
                "carry": float(warm.carry_over) / bc,
                "warm": warm.final / bc,
                "cold": float(cold.best_at([budget])[0]) / bc,
                "cold2": cold.final / bc,
            }
        )
    return {"setting": setting, "seed": seed, "chain": list(map(str, chain)), "rows": rows}


def chains_of(design: str):
    if design == "toronto":
        return [(mv, rep, members) for mv, rep, members in toronto_chains()[0]]
    from anmrehab.experiments.world import movements as world

    src = world.combos()[0]  # the 4-DOF movement
    return [(src, tuple(c for c in world.combos() if c != src))]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("settings", nargs="+")
    ap.add_argument("--design", default="toronto", choices=("toronto", "world"))
    ap.add_argument("--seeds", default="100:105")
    ap.add_argument("--budget", type=int, default=1600)
    ap.add_argument("--range", default="class")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--cache", default=".cache/transfer.jsonl")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    cl.load_plugin(PLUGIN)
    lo, hi = (int(v) for v in args.seeds.split(":"))
    rng_text = "bounds" if args.design == "world" else args.range
    cache_path = Path(args.cache)
    cache = {}
    if cache_path.exists():
        for line in cache_path.read_text().splitlines():
            try:
                rec = json.loads(line)
            except json.JSONDecodeError:
                continue
            cache[rec["id"]] = rec

    def key(s, chain, seed):
        blob = json.dumps(
            [cl.resolved(s), args.design, list(map(str, chain)), seed, args.budget, rng_text]
        )
        return hashlib.sha256(blob.encode()).hexdigest()[:20]

    jobs = [
        (s, args.design, c, seed, args.budget, rng_text, PLUGIN)
        for s in args.settings
        for c in chains_of(args.design)
        for seed in range(lo, hi)
        if key(s, c, seed) not in cache
    ]
    if jobs:
        cache_path.parent.mkdir(parents=True, exist_ok=True)
        with open(cache_path, "a") as fh, ProcessPoolExecutor(args.workers) as pool:
            futs = {pool.submit(run_chain, j): j for j in jobs}
            for i, fut in enumerate(as_completed(futs), 1):
                j = futs[fut]
                rec = fut.result()
                rec["id"] = key(j[0], j[2], j[3])
                cache[rec["id"]] = rec
                fh.write(json.dumps(rec) + "\n")
                fh.flush()
                print(f"  {i}/{len(jobs)} chains", file=sys.stderr, flush=True)
    b = args.budget
    lines = [
        f"Design `{args.design}`, output range `{rng_text}`, seeds {lo}–{hi - 1}, B = {b:,} "
        f"evaluations; medians of DTW / best constant; wins: pairs where warm is lower.",
        "",
        f"| setting | pairs | carry-over | cold {b:,} | warm {b:,} | cold {2 * b:,} | "
        f"warm < cold | warm < cold {2 * b:,} |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for s in args.settings:
        rows = [
            r
            for c in chains_of(args.design)
            for seed in range(lo, hi)
            for r in cache[key(s, c, seed)]["rows"]
        ]
        col = {k: np.array([r[k] for r in rows]) for k in ("carry", "warm", "cold", "cold2")}
        n = len(rows)
        lines.append(
            f"| `{s}` | {n} | {np.median(col['carry']):.3f} | {np.median(col['cold']):.3f} | "
            f"{np.median(col['warm']):.3f} | {np.median(col['cold2']):.3f} | "
            f"{int((col['warm'] < col['cold']).sum())}/{n} | "
            f"{int((col['warm'] < col['cold2']).sum())}/{n} |"
        )
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        Path(args.out).write_text(text)


if __name__ == "__main__":
    main()
