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

Suites. **Choosing** (settings may be chosen on them):

- ``world``: the design of ``anmrehab compare --suite world``: each of the 15 Artificial World
  movements is the target, the seed's random movement the input;
- ``cartesian``: Cartesian tasks between eight 3-D curves of our own (40 points; 16 ordered
  pairs), with one fixed box around all curves as bounds;
- ``toronto``: every healthy participant's lean-forward compensatory movement to their normal
  one (both movements, both arms) on the synthetic TRSP stand-in (seed 0), with the dataset's
  bounds.

**Held out** (only for checking; no setting is chosen on them):

- ``cross``: one preset movement as input, another as target (30 of the 210 ordered pairs);
- ``random``: one random movement as input, an independent random movement as target (5 pairs
  per seed, drawn from streams no experiment uses);
- ``trsp-heldout``: a synthetic TRSP stand-in from a seed no experiment uses (11): each
  healthy participant's trunk-rotation or shoulder-elevation compensation to their normal
  movement, and every other patient's movement to the normal movement of the healthy
  participant whose lean-forward compensation is nearest (the plan's match), with that
  dataset's bounds;
- ``reaches``: human-like movements of our own, 40 points: minimum-jerk point-to-point
  reaches of 10–30 cm, circles of 10–30 cm diameter and figure-eights 10–30 cm wide, in
  random planes and places (a stream no experiment uses); each is the target of one task
  from another movement of its kind and one of another kind; one box around all of them as
  bounds.

``--range`` gives every learner of every Cartesian task the same output range
(:class:`anmrehab.tasks.OutputRange`): ``bounds`` (the suite's box, the default), ``class``
(the box of the target's movement class: a TRSP movement and arm, or a kind of reach;
``bounds`` on ``cartesian``), ``subject`` (the box of the target participant's trajectories of
that movement and arm; ``around`` elsewhere), ``around[:MARGIN]``, ``residual:R`` or
``box:…``. A ``+in`` suffix also normalises the input with that box. Arm suites ignore it.

``--plugin FILE`` imports a Python file that registers more learners (research prototypes)
in :data:`anmrehab.baselines.REGISTRY` before the settings are read.

Usage:
    python scripts/compare_learners.py anm "anm:decode=time" ga cmaes \\
        --suite world --seeds 100:120 --evals 1600,4800 [--workers 2] [--cache FILE] [--by-task]
        [--range around] [--plugin scripts/research/prototypes.py]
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
from dataclasses import dataclass
from functools import cache, lru_cache
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before NumPy: pycma's small eigensolves
import numpy as np

SUITES = ("world", "cross", "random", "cartesian", "toronto", "trsp-heldout", "reaches")
CHOOSING = ("world", "cartesian", "toronto")
ARM_SUITES = ("world", "cross", "random")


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
    from anmrehab.baselines.base import learner_record

    if name in ("anm", "random"):
        return make_learner(name, params=ANMParams(**opts))
    from_options = getattr(learner_record(name).factory, "from_options", None)
    if from_options is not None:  # a plugin learner that reads its own options
        return from_options(**opts)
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


@dataclass(frozen=True)
class CartesianSuite:
    """A Cartesian suite's tasks: (input, target) per key, the suite's box (the bounds), and
    per key the box of the target's movement class and of its participants (or None)."""

    pairs: dict
    bounds: np.ndarray
    classes: dict
    subjects: dict


def _box(trajectories, margin: float = 0.1) -> np.ndarray:
    from anmrehab.data.trsp import coordinate_bounds

    b = coordinate_bounds(list(trajectories), margin=margin)
    return np.stack([b.lo, b.hi])


def _trsp_boxes(ds, cents, movement, side, subjects):
    """The class box (every central of this movement and arm) and the participants' box."""
    cls = [t for (_, m, sd, _), t in cents.items() if m == movement and sd == side]
    own = [
        t
        for (sub, m, sd, _), t in cents.items()
        if m == movement and sd == side and sub in subjects
    ]
    return _box(cls), _box(own)


@lru_cache(maxsize=1)
def _toronto() -> CartesianSuite:
    from anmrehab.data import trsp
    from anmrehab.data.trsp.synth import synthetic_dataset

    ds = synthetic_dataset(seed=0, profile="full")  # the user's cache, or made and kept there
    normal, comp = {}, {}
    for side in ("L", "R"):
        normal.update(trsp.centrals(ds, group="healthy", side=side, compensation=None))
        comp.update(trsp.centrals(ds, group="healthy", side=side, compensation="LnFwr"))
    cents = trsp.centrals(ds)
    b = trsp.dataset_bounds(ds)
    pairs, classes, subjects = {}, {}, {}
    for (subj, mov, side, _), traj in sorted(comp.items()):
        key = (subj, mov, side, None)
        if key in normal:
            name = f"{subj}_{mov}_{side}"
            pairs[name] = (np.array(traj.points), np.array(normal[key].points))
            classes[name], subjects[name] = _trsp_boxes(ds, cents, mov, side, {subj})
    return CartesianSuite(pairs, np.stack([b.lo, b.hi]), classes, subjects)


#: The synthetic TRSP seed of the held-out suite: no experiment or test uses it.
HELDOUT_TRSP_SEED = 11


@lru_cache(maxsize=1)
def _trsp_heldout() -> CartesianSuite:
    """Trunk-rotation / shoulder-elevation compensation → normal (healthy), and every other
    patient movement → the normal movement of the nearest healthy participant's lean-forward
    compensation (the plan's match, Euclidean on the 30 × 3 points)."""
    from anmrehab.data import trsp
    from anmrehab.data.trsp.synth import synthetic_dataset

    ds = synthetic_dataset(seed=HELDOUT_TRSP_SEED, profile="full")  # cached like seed 0's
    cents = trsp.centrals(ds)
    b = trsp.dataset_bounds(ds)
    pairs, classes, subjects = {}, {}, {}
    for (subj, mov, side, comp), traj in cents.items():
        if not subj.startswith("H") or comp not in ("TrRot", "ShElev"):
            continue
        normal = cents.get((subj, mov, side, None))
        if normal is not None:
            name = f"{subj}_{mov}_{side}_{comp}"
            pairs[name] = (np.array(traj.points), np.array(normal.points))
            classes[name], subjects[name] = _trsp_boxes(ds, cents, mov, side, {subj})
    patients = sorted(k for k in cents if k[0].startswith("P") and k[3] is None)
    for subj, mov, side, _ in patients[::2]:
        pts = cents[(subj, mov, side, None)].points
        best, near = np.inf, None
        for (h, m, sd, comp), traj in cents.items():
            if h.startswith("H") and m == mov and sd == side and comp == "LnFwr":
                d = float(np.linalg.norm(traj.points - pts))
                if d < best and (h, mov, side, None) in cents:
                    best, near = d, h
        if near is None:
            continue
        name = f"{subj}>{near}_{mov}_{side}"
        pairs[name] = (np.array(pts), np.array(cents[(near, mov, side, None)].points))
        classes[name], subjects[name] = _trsp_boxes(ds, cents, mov, side, {subj, near})
    return CartesianSuite(pairs, np.stack([b.lo, b.hi]), classes, subjects)


def _min_jerk(n: int) -> np.ndarray:
    """The minimum-jerk phase 10 s³ − 15 s⁴ + 6 s⁵ at n evenly spaced times."""
    s = np.linspace(0.0, 1.0, n)
    return 10 * s**3 - 15 * s**4 + 6 * s**5


def _plane(rng) -> np.ndarray:
    """Two orthonormal 3-D directions of a random plane."""
    q, _ = np.linalg.qr(rng.standard_normal((3, 3)))
    return q[:, :2].T


def _reach_movement(kind: str, rng, n: int = 40) -> np.ndarray:
    """One human-like movement (metres, around the origin), timed by a minimum-jerk phase."""
    size = rng.uniform(0.10, 0.30)
    centre = rng.uniform(-0.1, 0.1, 3)
    u, v = _plane(rng)
    ph = _min_jerk(n)
    if kind == "reach":  # point to point, `size` apart
        start = centre - 0.5 * size * u
        return start + np.outer(ph, size * u)
    a = 2 * np.pi * ph
    if kind == "circle":  # diameter `size`, starting and ending at the same point
        return centre + 0.5 * size * (np.outer(np.cos(a) - 1, u) + np.outer(np.sin(a), v))
    # figure-eight `size` wide, half as tall
    return centre + 0.5 * size * (np.outer(np.sin(a), u) + 0.5 * np.outer(np.sin(2 * a), v))


REACH_KINDS = ("reach", "circle", "figure8")


@lru_cache(maxsize=1)
def _reaches() -> CartesianSuite:
    """Six targets per kind; each learnt from another movement of its kind and (for the
    next target) from one of another kind."""
    rng = _stream_rng("heldout/reaches")
    moves = {(k, i): _reach_movement(k, rng) for k in REACH_KINDS for i in range(7)}
    pairs = {}
    for j, kind in enumerate(REACH_KINDS):
        other = REACH_KINDS[(j + 1) % 3]
        for i in range(6):
            src = (kind, 6) if i % 2 == 0 else (other, i)
            pairs[f"{src[0]}{src[1]}>{kind}{i}"] = (moves[src], moves[(kind, i)])
    every = _box(moves.values())
    classes = {
        key: _box([m for (k, _), m in moves.items() if key.split(">")[1].startswith(k)])
        for key in pairs
    }
    subjects = {key: None for key in pairs}
    return CartesianSuite(pairs, every, classes, subjects)


@lru_cache(maxsize=1)
def _cartesian() -> CartesianSuite:
    curves = _curves()
    both = np.vstack(list(curves.values()))
    lo, hi = both.min(0), both.max(0)
    bounds = np.stack([lo - 0.1 * (hi - lo), hi + 0.1 * (hi - lo)])
    pairs = {f"{a}>{b}": (curves[a], curves[b]) for a, b in _pairs(list(curves), 16, 1)}
    return CartesianSuite(pairs, bounds, dict.fromkeys(pairs), dict.fromkeys(pairs))


CARTESIAN = {
    "cartesian": _cartesian,
    "toronto": _toronto,
    "trsp-heldout": _trsp_heldout,
    "reaches": _reaches,
}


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
    if suite in CARTESIAN:
        return sorted(CARTESIAN[suite]().pairs)
    raise SystemExit(f"unknown suite {suite!r}; use one of {', '.join(SUITES)}")


def task_range(suite: str, key: str, text: str):
    """The (input bounds, OutputRange) of ``--range text`` for one task of a Cartesian suite."""
    from anmrehab.tasks import OutputRange

    cs = CARTESIAN[suite]()
    inp, tgt = cs.pairs[key]
    spec, plus, flag = text.partition("+")
    if plus and flag != "in":
        raise SystemExit(f"--range {text!r}: the only suffix is +in")
    named = {"class": cs.classes[key], "subject": cs.subjects[key]}
    if spec in named:
        box = named[spec]
        if box is None:  # no classes in this suite: the suite's box; no subjects: around
            box = (
                cs.bounds
                if spec == "class"
                else np.array(OutputRange().parse("around").resolve([inp, tgt]).box)
            )
        rng_ = OutputRange("box", box=(tuple(box[0]), tuple(box[1])), input_box=bool(plus))
    else:
        rng_ = OutputRange.parse(text).resolve([inp, tgt])
    return cs.bounds, rng_


def make_task(suite: str, key: str, seed: int, out_range: str = "bounds"):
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
    if suite in CARTESIAN:
        inp, tgt = CARTESIAN[suite]().pairs[key]
        bounds, rng_ = task_range(suite, key, out_range)
        return CartesianTask(inp, tgt, bounds, name=key, output_range=rng_)
    raise SystemExit(f"unknown suite {suite!r}")


def run_rng(suite: str, learner: str, key: str, seed: int) -> np.random.Generator:
    """The learner's random stream; on the world suite the one ``anmrehab compare`` uses."""
    from anmrehab.experiments.framework.spec import stable_hash

    stream = f"compare/world/{learner}/{key}" if suite == "world" else f"{suite}/{learner}/{key}"
    return np.random.Generator(
        np.random.PCG64(np.random.SeedSequence([int(seed), stable_hash(stream)]))
    )


# ----------------------------------------------------------------------------- one run
def load_plugin(path: str | None) -> None:
    """Import a file that registers more learners (once per process)."""
    if not path:
        return
    import importlib.util

    name = "compare_plugin_" + hashlib.sha256(str(Path(path).resolve()).encode()).hexdigest()[:8]
    if name in sys.modules:
        return
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise SystemExit(f"--plugin {path}: not a Python file")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)


@cache
def resolved(setting: str) -> str:
    """The setting with every option spelled out (the ANM's full parameters, or a plugin
    learner's ``key_options()``), so that a cached run is never reused after a default
    changed."""
    from anmrehab.anm import ANMParams

    name, opts = parse_setting(setting)
    if name in ("anm", "random"):
        full = ANMParams(**opts).key_dict()
    else:
        learner = build_learner(name, opts)
        full = learner.key_options() if hasattr(learner, "key_options") else opts
    return json.dumps([name, sorted(full.items())], default=str)


def job_key(setting: str, suite: str, key: str, seed: int, budget: int, out_range="bounds") -> str:
    parts = [resolved(setting), suite, key, seed, budget]
    if suite not in ARM_SUITES and out_range != "bounds":
        parts.append(out_range)  # the default range keeps the keys runs had before it existed
    blob = json.dumps(parts)
    return hashlib.sha256(blob.encode()).hexdigest()[:20]


def one(job) -> dict:
    setting, suite, key, seed, budget, evals, out_range, plugin = job
    load_plugin(plugin)
    name, opts = parse_setting(setting)
    task = make_task(suite, key, seed, out_range)
    learner = build_learner(name, opts)
    stream = getattr(learner, "stream_name", name)  # a prototype may share the ANM's streams
    h = learner.run(task, budget, run_rng(suite, stream, key, seed))
    return {
        "id": job_key(setting, suite, key, seed, budget, out_range),
        "setting": setting,
        "suite": suite,
        "range": out_range,
        "task": key,
        "seed": seed,
        "budget": budget,
        "best_constant": float(task.best_constant_dtw()),
        "at": {str(e): float(h.best_at([e])[0]) for e in evals},
        "n_evals": h.n_evals,
        "wall_s": round(h.wall_s, 4),
    }


def load_cache(path: Path) -> dict:
    """The cached runs by id. A run of budget B also answers for every shorter budget it was
    read at (a run of b evaluations is the first b evaluations of a longer one)."""
    out, longer = {}, []
    if path.exists():
        for line in path.read_text().splitlines():
            try:
                rec = json.loads(line)
            except json.JSONDecodeError:
                continue  # a line cut short by an interrupted run
            out[rec["id"]] = rec
            longer.append(rec)
    for rec in longer:
        args = (rec["setting"], rec["suite"], rec["task"], rec["seed"])
        try:  # a setting whose meaning changed since (a default changed) answers for nothing
            current = job_key(*args, int(rec["budget"]), rec.get("range", "bounds"))
        except Exception:  # a setting that no longer parses
            continue
        if current != rec["id"]:
            continue
        for e in rec["at"]:
            if int(e) < rec["budget"]:
                try:
                    alias = job_key(
                        rec["setting"],
                        rec["suite"],
                        rec["task"],
                        rec["seed"],
                        int(e),
                        rec.get("range", "bounds"),
                    )
                except Exception:  # a setting that no longer parses
                    break
                out.setdefault(alias, rec)
    return out


def run_all(
    settings, suite, seeds, evals, workers, cache_path: Path, out_range="bounds", plugin=None
) -> dict:
    budget = max(evals)
    cache = load_cache(cache_path)

    def missing(s, k, seed):
        rec = cache.get(job_key(s, suite, k, seed, budget, out_range))
        return rec is None or any(str(e) not in rec["at"] for e in evals)

    jobs = [
        (s, suite, k, seed, budget, evals, out_range, plugin)
        for s in settings
        for k in suite_tasks(suite)
        for seed in seeds
        if missing(s, k, seed)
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


def ratios(cache, setting, suite, tasks, seeds, budget, e, out_range="bounds") -> np.ndarray:
    """(tasks × seeds) DTW / best constant at ``e`` evaluations."""
    out = np.empty((len(tasks), len(seeds)))
    for i, k in enumerate(tasks):
        for j, seed in enumerate(seeds):
            rec = cache[job_key(setting, suite, k, seed, budget, out_range)]
            out[i, j] = rec["at"][str(e)] / rec["best_constant"]
    return out


# ----------------------------------------------------------------------------- report
def report(cache, settings, suite, seeds, evals, by_task: bool, out_range="bounds") -> str:
    from scipy.stats import wilcoxon

    tasks = suite_tasks(suite)
    budget = max(evals)
    role = "choosing" if suite in CHOOSING else "held out (checking only)"
    shown = "" if suite in ARM_SUITES else f", output range `{out_range}`"
    lines = [
        f"Suite `{suite}` ({role}{shown}): {len(tasks)} tasks × seeds {seeds[0]}–{seeds[-1]} "
        f"= {len(tasks) * len(seeds)} pairs. DTW / best-constant DTW, median [IQR]; "
        f"wins and Wilcoxon p against `{settings[0]}` (same task and seed).",
        "",
    ]
    head = "| setting | " + " | ".join(f"{e:,} evals | lower than first" for e in evals) + " |"
    lines += [head, "|---" + "|---:|---:" * len(evals) + "|"]
    first = {
        e: ratios(cache, settings[0], suite, tasks, seeds, budget, e, out_range).ravel()
        for e in evals
    }
    for s in settings:
        cells = []
        for e in evals:
            r = ratios(cache, s, suite, tasks, seeds, budget, e, out_range).ravel()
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
        per = {s: ratios(cache, s, suite, tasks, seeds, budget, e, out_range) for s in settings}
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
    ap.add_argument(
        "--range", default="bounds", help="output range of every Cartesian task (module doc)"
    )
    ap.add_argument("--plugin", default=None, help="a Python file registering more learners")
    args = ap.parse_args()
    load_plugin(args.plugin)
    lo, hi = (int(x) for x in args.seeds.split(":"))
    seeds = list(range(lo, hi))
    evals = [int(x) for x in args.evals.split(",")]
    for s in args.settings:
        build_learner(*parse_setting(s))  # fail fast on a bad setting
    if args.suite in CARTESIAN:
        task_range(args.suite, suite_tasks(args.suite)[0], args.range)  # fail fast
    cache = run_all(
        args.settings,
        args.suite,
        seeds,
        evals,
        args.workers,
        Path(args.cache),
        args.range,
        args.plugin,
    )
    text = report(cache, args.settings, args.suite, seeds, evals, args.by_task, args.range)
    print(text)
    if args.out:
        Path(args.out).write_text(text)


if __name__ == "__main__":
    main()
