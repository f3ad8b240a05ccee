"""Compare learners and ANM settings at equal fitness evaluations, paired over tasks and seeds.

Every setting learns every task of a suite from every seed with the largest budget asked for;
the best DTW is read at each budget (a run of b evaluations is the first b evaluations of a
longer one, for every learner here). The figure compared is DTW / best-constant DTW (lower is
better), with paired wins and a Wilcoxon signed-rank test against the first setting (pairs:
same task and seed). This is how the ANM's decoding default was chosen (docs/deviations.md,
"The decoding, chosen by measurement").

A setting is ``anm`` (ANMParams() as it stands), ``anm:NAME=VALUE,NAME=VALUE`` (ANM parameters
changed), ``ga`` / ``cmaes`` / ``random`` (the baselines with their defaults) or
``ga:n_controls=6`` (a baseline option changed).

Suites. **Choosing** (settings may be chosen on it):

- ``world``: the design of ``anmrehab compare --suite world``: each of the 15 Artificial World
  movements is the target, the seed's random movement the input.

**Held out** (only for checking; no setting is chosen on them):

- ``cross``: one preset movement as input, another as target (30 of the 210 ordered pairs);
- ``random``: one random movement as input, an independent random movement as target (5 pairs
  per seed, drawn from streams no experiment uses);
- ``cartesian``: Cartesian tasks between eight 3-D curves of our own (40 points; 16 ordered
  pairs), with one fixed box around all curves as bounds;
- ``toronto``: every healthy participant's lean-forward compensatory movement to their normal
  one (both movements, both arms) on the synthetic TRSP stand-in, with the dataset's bounds.

Usage:
    python scripts/compare_learners.py anm "anm:decode=time" ga cmaes \\
        --suite world --seeds 100:120 --evals 1600,4800 [--workers 2] [--cache FILE] [--by-task]
Runs are cached in ``--cache`` (JSON lines; default ``.cache/compare_learners.jsonl``), so a
setting shared by several invocations runs once.
"""

from __future__ import annotations

import argparse
import hashlib
import itertools
import json
import math
import os
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed
from functools import cache, lru_cache
from pathlib import Path

import numpy as np

SUITES = ("world", "cross", "random", "cartesian", "toronto")
CHOOSING = ("world",)


# ----------------------------------------------------------------------------- settings
def parse_value(raw: str):
    if raw.lower() in ("none", "null"):
        return None
    for cast in (int, float):
        try:
            return cast(raw)
        except ValueError:
            pass
    return raw


def parse_setting(text: str) -> tuple[str, dict]:
    name, _, rest = text.partition(":")
    opts = {}
    if rest:
        for pair in rest.split(","):
            key, _, raw = pair.partition("=")
            opts[key.strip()] = parse_value(raw.strip())
    return name.strip(), opts


def build_learner(name: str, opts: dict):
    from anmrehab.anm import ANMParams
    from anmrehab.baselines import make_learner

    if name in ("anm", "random"):
        return make_learner(name, params=ANMParams(**opts))
    return make_learner(name, **opts)


# ----------------------------------------------------------------------------- suites
def _stream_rng(*parts) -> np.random.Generator:
    from anmrehab.experiments.framework.spec import stable_hash

    ss = np.random.SeedSequence([stable_hash("/".join(str(p) for p in parts))])
    return np.random.Generator(np.random.PCG64(ss))


def _curves(n: int = 40) -> dict[str, np.ndarray]:
    """Eight 3-D curves (metres), all inside a 0.4 m box around the origin."""
    s = np.linspace(0.0, 1.0, n)
    bump = np.sin(np.pi * s)  # out and back
    two = 2 * np.pi * s
    z0 = np.zeros(n)
    return {
        "reach": np.stack([0.3 * bump, 0.05 * bump, 0.1 * bump], 1),
        "line": np.stack([0.3 * s - 0.15, 0.1 * s, z0], 1),
        "circle": np.stack([0.15 * np.cos(two), 0.15 * np.sin(two), z0], 1),
        "figure8": np.stack([0.15 * np.sin(two), 0.1 * np.sin(2 * two), 0.05 * s], 1),
        "helix": np.stack([0.1 * np.cos(2 * two), 0.1 * np.sin(2 * two), 0.3 * s - 0.15], 1),
        "s-curve": np.stack([0.3 * s - 0.15, 0.12 * np.sin(two), 0.1 * np.cos(np.pi * s)], 1),
        "zigzag": np.stack(
            [0.3 * s - 0.15, 0.1 * (2 * np.abs((4 * s) % 2 - 1) - 1), 0.05 * bump], 1
        ),
        "lift": np.stack([0.05 * bump, z0, 0.3 * bump**2 - 0.1], 1),
    }


def _pairs(names, count, offset):
    every = [(a, b) for a, b in itertools.permutations(names, 2)]
    step = max(1, len(every) // count)
    return every[offset::step][:count]


@lru_cache(maxsize=1)
def _toronto():
    import tempfile

    from anmrehab.data import trsp
    from anmrehab.data.trsp.synth import write_synthetic

    with tempfile.TemporaryDirectory() as tmp:
        ds = trsp.load_dataset(write_synthetic(tmp, seed=0, profile="full"))
        normal, comp = {}, {}
        for side in ("L", "R"):
            normal.update(trsp.centrals(ds, group="healthy", side=side, compensation=None))
            comp.update(trsp.centrals(ds, group="healthy", side=side, compensation="LnFwr"))
        b = trsp.dataset_bounds(ds)
    pairs = {}
    for (subj, mov, side, _), traj in sorted(comp.items()):
        key = (subj, mov, side, None)
        if key in normal:
            pairs[f"{subj}_{mov}_{side}"] = (np.array(traj.points), np.array(normal[key].points))
    return pairs, np.stack([b.lo, b.hi])


def suite_tasks(suite: str) -> list[str]:
    """The task keys of a suite (the same for every seed)."""
    from anmrehab.experiments.world import movements as world

    if suite == "world":
        return world.combos()
    if suite == "cross":
        return [f"{a}>{b}" for a, b in _pairs(world.combos(), 30, 3)]
    if suite == "random":
        return [f"random{k}" for k in range(5)]
    if suite == "cartesian":
        return [f"{a}>{b}" for a, b in _pairs(list(_curves()), 16, 1)]
    if suite == "toronto":
        return sorted(_toronto()[0])
    raise SystemExit(f"unknown suite {suite!r}; use one of {', '.join(SUITES)}")


def make_task(suite: str, key: str, seed: int):
    from anmrehab.arm import movements
    from anmrehab.experiments.world import movements as world
    from anmrehab.tasks import ArmTask, CartesianTask

    if suite == "world":
        return world.task(world.RANDOM, key, seed=seed)
    if suite == "cross":
        a, b = key.split(">")
        return world.task(a, b)
    if suite == "random":
        _, _, inp = movements.random_movement(_stream_rng("heldout/random", key, "in", seed))
        _, _, tgt = movements.random_movement(_stream_rng("heldout/random", key, "out", seed))
        return ArmTask(inp.points, tgt.points, name=f"random:{key}")
    if suite == "cartesian":
        curves = _curves()
        both = np.vstack(list(curves.values()))
        lo, hi = both.min(0), both.max(0)
        bounds = np.stack([lo - 0.1 * (hi - lo), hi + 0.1 * (hi - lo)])
        a, b = key.split(">")
        return CartesianTask(curves[a], curves[b], bounds, name=key)
    if suite == "toronto":
        pairs, bounds = _toronto()
        inp, tgt = pairs[key]
        return CartesianTask(inp, tgt, bounds, name=key)
    raise SystemExit(f"unknown suite {suite!r}")


def run_rng(suite: str, learner: str, key: str, seed: int) -> np.random.Generator:
    """The learner's random stream; on the world suite the one ``anmrehab compare`` uses."""
    from anmrehab.experiments.framework.spec import stable_hash

    stream = f"compare/world/{learner}/{key}" if suite == "world" else f"{suite}/{learner}/{key}"
    return np.random.Generator(
        np.random.PCG64(np.random.SeedSequence([int(seed), stable_hash(stream)]))
    )


# ----------------------------------------------------------------------------- one run
@cache
def resolved(setting: str) -> str:
    """The setting with every option spelled out (the ANM's full parameters), so that a cached
    run is never reused after a default changed."""
    from anmrehab.anm import ANMParams

    name, opts = parse_setting(setting)
    full = ANMParams(**opts).to_dict() if name in ("anm", "random") else opts
    return json.dumps([name, sorted(full.items())], default=str)


def job_key(setting: str, suite: str, key: str, seed: int, budget: int) -> str:
    blob = json.dumps([resolved(setting), suite, key, seed, budget])
    return hashlib.sha256(blob.encode()).hexdigest()[:20]


def one(job) -> dict:
    setting, suite, key, seed, budget, evals = job
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    name, opts = parse_setting(setting)
    task = make_task(suite, key, seed)
    h = build_learner(name, opts).run(task, budget, run_rng(suite, name, key, seed))
    return {
        "id": job_key(setting, suite, key, seed, budget),
        "setting": setting,
        "suite": suite,
        "task": key,
        "seed": seed,
        "budget": budget,
        "best_constant": float(task.best_constant_dtw()),
        "at": {str(e): float(h.best_at([e])[0]) for e in evals},
        "wall_s": round(h.wall_s, 4),
    }


def load_cache(path: Path) -> dict:
    out = {}
    if path.exists():
        for line in path.read_text().splitlines():
            try:
                rec = json.loads(line)
            except json.JSONDecodeError:
                continue  # a line cut short by an interrupted run
            out[rec["id"]] = rec
    return out


def run_all(settings, suite, seeds, evals, workers, cache_path: Path) -> dict:
    budget = max(evals)
    cache = load_cache(cache_path)
    jobs = [
        (s, suite, k, seed, budget, evals)
        for s in settings
        for k in suite_tasks(suite)
        for seed in seeds
        if job_key(s, suite, k, seed, budget) not in cache
        or any(str(e) not in cache[job_key(s, suite, k, seed, budget)]["at"] for e in evals)
    ]
    if jobs:
        cache_path.parent.mkdir(parents=True, exist_ok=True)
        with open(cache_path, "a") as fh, ProcessPoolExecutor(workers) as pool:
            futs = [pool.submit(one, j) for j in jobs]
            for i, fut in enumerate(as_completed(futs), 1):
                rec = fut.result()
                cache[rec["id"]] = rec
                fh.write(json.dumps(rec) + "\n")
                fh.flush()
                if i % 50 == 0 or i == len(jobs):
                    print(f"  {i}/{len(jobs)} runs", file=sys.stderr, flush=True)
    return cache


def ratios(cache, setting, suite, tasks, seeds, budget, e) -> np.ndarray:
    """(tasks × seeds) DTW / best constant at ``e`` evaluations."""
    out = np.empty((len(tasks), len(seeds)))
    for i, k in enumerate(tasks):
        for j, seed in enumerate(seeds):
            rec = cache[job_key(setting, suite, k, seed, budget)]
            out[i, j] = rec["at"][str(e)] / rec["best_constant"]
    return out


# ----------------------------------------------------------------------------- report
def report(cache, settings, suite, seeds, evals, by_task: bool) -> str:
    from scipy.stats import wilcoxon

    tasks = suite_tasks(suite)
    budget = max(evals)
    role = "choosing" if suite in CHOOSING else "held out (checking only)"
    lines = [
        f"Suite `{suite}` ({role}): {len(tasks)} tasks × seeds {seeds[0]}–{seeds[-1]} "
        f"= {len(tasks) * len(seeds)} pairs. DTW / best-constant DTW, median [IQR]; "
        f"wins and Wilcoxon p against `{settings[0]}` (same task and seed).",
        "",
    ]
    head = "| setting | " + " | ".join(f"{e:,} evals | lower than first" for e in evals) + " |"
    lines += [head, "|---" + "|---:|---:" * len(evals) + "|"]
    first = {e: ratios(cache, settings[0], suite, tasks, seeds, budget, e).ravel() for e in evals}
    for s in settings:
        cells = []
        for e in evals:
            r = ratios(cache, s, suite, tasks, seeds, budget, e).ravel()
            q1, med, q3 = np.percentile(r, [25, 50, 75])
            cell = f"{med:.3f} [{q1:.3f}–{q3:.3f}]"
            if s == settings[0]:
                win = "–"
            else:
                lower = int((r < first[e]).sum())
                diff = r - first[e]
                p = wilcoxon(r, first[e]).pvalue if np.any(diff != 0) else math.nan
                win = f"{lower}/{r.size} (p {p:.1g})"
            cells += [cell, win]
        lines.append(f"| `{s}` | " + " | ".join(cells) + " |")
    if by_task:
        e = evals[-1]
        lines += ["", f"Per task, median at {e:,} evaluations:", ""]
        lines += ["| task | " + " | ".join(f"`{s}`" for s in settings) + " |"]
        lines += ["|---" + "|---:" * len(settings) + "|"]
        per = {s: ratios(cache, s, suite, tasks, seeds, budget, e) for s in settings}
        for i, k in enumerate(tasks):
            lines.append(
                f"| {k} | " + " | ".join(f"{np.median(per[s][i]):.3f}" for s in settings) + " |"
            )
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("settings", nargs="+")
    ap.add_argument("--suite", default="world", choices=SUITES)
    ap.add_argument("--seeds", default="100:120", help="LO:HI (HI excluded)")
    ap.add_argument("--evals", default="1600,4800", help="budgets to read, comma-separated")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--cache", default=".cache/compare_learners.jsonl")
    ap.add_argument("--by-task", action="store_true", help="also a per-task table")
    ap.add_argument("--out", default=None, help="also write the table to this Markdown file")
    args = ap.parse_args()
    lo, hi = (int(x) for x in args.seeds.split(":"))
    seeds = list(range(lo, hi))
    evals = [int(x) for x in args.evals.split(",")]
    for s in args.settings:
        build_learner(*parse_setting(s))  # fail fast on a bad setting
    cache = run_all(args.settings, args.suite, seeds, evals, args.workers, Path(args.cache))
    text = report(cache, args.settings, args.suite, seeds, evals, args.by_task)
    print(text)
    if args.out:
        Path(args.out).write_text(text)


if __name__ == "__main__":
    main()
