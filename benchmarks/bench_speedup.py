"""Learning cycles per second, this tree against a reference revision, in one run.

The reference (``--reference``, default ``3d3ec64``: the code before the learner's speed work)
is checked out into a temporary ``git worktree`` (removed afterwards). Each side runs in fresh
child processes of this script, with ``PYTHONPATH`` pointing at that side's ``src/`` (so each
side keeps numba's cache beside its own sources), pinned to one core (as
``benchmarks/bench_anm.py`` is). Both sides are warmed first (numba compiles or loads its
cache), then the timed children alternate A/B, B/A, A/B, … for ``--repeats`` rounds. A child
learns each task from seed 1 for ``--cycles`` cycles and times ``run()`` (building the learner
is not timed, as in ``bench_anm.py``), in the paper's configuration (8 subnets × 32 neurons,
8 × 8 grids) with the **earlier settings** on both sides, so that both do the same work: the
reference's defaults, which are this tree's ``ANMParams(**EARLIER)`` (nearest-knot decoding
cells, no timing mutation, p = 0.6; :data:`anmrehab.anm.params.EARLIER`). The new side then
also runs with this tree's own defaults (and a Cartesian task with the default output range),
reported against the reference's defaults as a second, separate table: different settings,
so not the same work, and not checked for equal runs.

- ``arm``: the 50-point Artificial World task of ``bench_anm.py`` (shrug, swing, side-lift,
  up-lift; motors 1–4 → forward kinematics → DTW);
- ``cartesian``: a Toronto-like task: 30 points (as the TRSP tasks are resampled), outputs
  x, y, z scored by DTW, fixed dataset-style bounds, 33 neurons per subnet (three output
  groups need a multiple of 3, as in the Toronto experiments).

It reports the best and the median cycles/s per side and their ratio, and checks that both
sides give the same run (with the earlier settings) for the same seed: every cycle's best DTW
(by its exact bits), the levels, the elite's genome and spike trains, the masks, the
generator's state and the learned output, hashed. With ``--profile`` (or when the arm task's
ratio is under 3×) it adds, per side, where a cycle's time goes (cProfile over the arm task
with the earlier settings, grouped by stage: each function's own time, a numba kernel's
included).

    python benchmarks/bench_speedup.py                      # 3,000 cycles, 5 rounds
    python benchmarks/bench_speedup.py --cycles 500 --repeats 2 --profile   # a quick check

Each run is timed twice: wall-clock, and the CPU time of its thread (``time.thread_time``: the
time it actually held the core). On a shared machine the wall time includes the spells when
the neighbours held the core; the best of the repeats measures the learner, the slower ones
its neighbours. The CPU time leaves those spells out (not the neighbours' effect on the caches),
so its ratio is the steadier figure; the wall-clock ratio of the bests stands beside it, and the
medians beside both.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from pinning import pin_one_core  # benchmarks/pinning.py

ROOT = Path(__file__).resolve().parents[1]
TASKS = ("arm", "cartesian")

# ----------------------------------------------------------------------------- the child


def _task(name: str, settings: str = "earlier"):
    import numpy as np

    from anmrehab.arm.movements import world_trajectory
    from anmrehab.tasks import ArmTask, CartesianTask

    if name == "arm":
        tr = world_trajectory(("shrug", "swing", "side-lift", "up-lift"))
        return ArmTask(tr.points, tr.points, name=tr.name)
    t = np.linspace(0.0, 1.0, 30)
    inp = np.stack([0.3 * np.sin(np.pi * t), 0.1 * t, 0.05 * np.cos(3 * t)], axis=1)
    tgt = np.stack([0.25 * np.sin(np.pi * t + 0.4), 0.15 * t**2, 0.05 * np.cos(2 * t)], axis=1)
    bounds = np.array([[-0.5, -0.3, -0.3], [0.5, 0.5, 0.3]])
    if settings == "defaults":  # the output range a Cartesian task gets where none is given
        from anmrehab.tasks import CARTESIAN_RANGE

        return CartesianTask(inp, tgt, bounds, name="toronto-like", output_range=CARTESIAN_RANGE)
    return CartesianTask(inp, tgt, bounds, name="toronto-like")


def _params(name: str, settings: str = "earlier"):
    """``"earlier"``: the settings the reference learner runs with (its defaults; this tree's
    ``anmrehab.anm.params.EARLIER``); ``"defaults"``: this tree's defaults."""
    from anmrehab.anm import ANMParams

    kw: dict = {}
    if settings == "earlier":
        try:
            from anmrehab.anm.params import EARLIER
        except ImportError:  # the reference: its defaults are the earlier settings
            EARLIER = {}
        kw.update(EARLIER)
    # three output groups need a multiple of 3 neurons (the Toronto experiments use 33)
    if name != "arm":
        kw["neurons_per_subnet"] = 33
    return ANMParams(**kw)


def _digest(anm) -> str:
    """SHA-256 (20 hex digits) of what a run learned; the fields both revisions have."""
    import numpy as np

    st, h = anm.state, hashlib.sha256()

    def put(name, value):
        h.update(name.encode())
        if isinstance(value, np.ndarray):
            a = np.ascontiguousarray(value)
            h.update(f"{a.dtype}{a.shape}".encode() + a.tobytes())
        else:
            h.update(json.dumps(value, sort_keys=True, default=str).encode())

    put("history", [float(x).hex() for x in st.history_fitness])
    put("levels", list(st.history_level))
    put("elite_fitness", float(st.elite_fitness).hex())
    for f, a in zip(("ctype", "map_h", "map_v", "readin", "readout"), st.elite.arrays()):
        put(f"elite.{f}", a)
    put("elite_raster", st.elite_raster)
    put("raster", st.raster)
    put("masks", st.masks)
    put("mask", st.mask)
    put("rng", st.rng.bit_generator.state)
    put("output", np.asarray(anm.best_output(), np.float64))
    return h.hexdigest()[:20]


_STAGES = (  # (module file names, stage); a function's own time goes to its module's stage
    (("cytoskeleton.py", "cytoskeleton_bits.py", "incremental.py", "simulation.py"),
     "cellular automaton"),
    (("decoder.py", "encoding.py", "decoding.py"), "decoding spikes to sequences"),
    (("tasks.py", "dtw.py", "kinematics.py"), "arm kinematics + DTW (task.fitness)"),
    (("mutation.py",), "mutation (genomes and masks)"),
)  # fmt: skip
_REST = "everything else (evolution.py's Python, NumPy calls, copies)"


def _profile(cycles: int) -> dict:
    import cProfile
    import pstats

    from anmrehab.anm import ANM

    anm = ANM(_task("arm"), _params("arm"), seed=2)
    prof = cProfile.Profile()
    prof.enable()
    anm.run(cycles)
    prof.disable()
    shares: dict[str, float] = {label: 0.0 for _, label in _STAGES}
    shares[_REST] = 0.0
    top = []
    for (file, _line, fn), (_cc, ncalls, tottime, *_) in pstats.Stats(prof).stats.items():
        base = os.path.basename(file)
        label = next((lab for files, lab in _STAGES if base in files), _REST)
        shares[label] += tottime
        top.append((tottime, f"{base}:{fn}", ncalls))
    total = sum(shares.values())
    top.sort(reverse=True)
    return {
        "cycles": cycles,
        "profiled_s": total,
        "shares": {k: v / total for k, v in shares.items()},
        "top": [
            {"function": name, "share": t / total, "calls_per_cycle": n / cycles}
            for t, name, n in top[:8]
        ],
    }


def child(cycles: int, profile: bool, defaults: bool = False) -> dict:
    """One side's measurement (run with that side's ``src`` on ``PYTHONPATH``): every task
    with the earlier settings, and with ``defaults`` also with this side's own defaults
    (keyed ``"<task>/defaults"``)."""
    pinned = pin_one_core()
    import anmrehab
    from anmrehab.anm import ANM

    out = {"anmrehab": anmrehab.__file__, "affinity": pinned, "tasks": {}}
    cases = [(name, "earlier") for name in TASKS]
    if defaults:
        cases += [(name, "defaults") for name in TASKS]
    for name, settings in cases:
        task, params = _task(name, settings), _params(name, settings)
        ANM(task, params, seed=0).run(40)  # compile or load every kernel
        anm = ANM(task, params, seed=1)
        t0, c0 = time.perf_counter(), time.thread_time()
        anm.run(cycles)
        wall, cpu = time.perf_counter() - t0, time.thread_time() - c0
        out["tasks"][name if settings == "earlier" else f"{name}/defaults"] = {
            "wall_s": wall,
            "cpu_s": cpu,
            "cycles_per_s": cycles / wall,
            "cycles_per_cpu_s": cycles / cpu,
            "final_dtw": float(anm.state.elite_fitness),
            "digest": _digest(anm),
        }
    if profile:
        out["profile"] = _profile(min(cycles, 2000))
    return out


# ----------------------------------------------------------------------------- the parent


def _run_child(src: Path, cycles: int, profile: bool = False, defaults: bool = False) -> dict:
    env = dict(os.environ, PYTHONPATH=str(src), NUMBA_NUM_THREADS="1", OMP_NUM_THREADS="1")
    env.pop("NUMBA_CACHE_DIR", None)  # numba's cache beside each side's own sources
    argv = [sys.executable, __file__, "--child", "--cycles", str(cycles)]
    if profile:
        argv.append("--profile")
    if defaults:
        argv.append("--defaults")
    res = subprocess.run(argv, env=env, capture_output=True, text=True, cwd=src.parent)
    if res.returncode != 0:
        sys.exit(f"the child on {src} failed:\n{res.stderr}")
    got = json.loads(res.stdout.strip().splitlines()[-1])
    if not Path(got["anmrehab"]).resolve().is_relative_to(src.resolve()):
        sys.exit(f"the child imported {got['anmrehab']}, not the code under {src}")
    return got


def _worktree(reference: str, where: Path) -> None:
    subprocess.run(
        ["git", "-C", str(ROOT), "worktree", "add", "--detach", str(where), reference],
        check=True,
        capture_output=True,
    )


def _remove_worktree(where: Path) -> None:
    subprocess.run(
        ["git", "-C", str(ROOT), "worktree", "remove", "--force", str(where)], capture_output=True
    )


def _summary(runs: list[dict], name: str, key: str = "cycles_per_s") -> dict:
    rates = [r["tasks"][name][key] for r in runs]
    return {"best": max(rates), "median": statistics.median(rates), "all": rates}


def _print_profile(side: str, prof: dict) -> None:
    print(f"\nwhere a cycle's time goes, {side} (cProfile, arm task, {prof['cycles']} cycles):")
    for label, share in prof["shares"].items():
        print(f"  {share * 100:5.1f} %  {label}")
    print("  largest single functions (own time):")
    for t in prof["top"]:
        print(
            f"    {t['share'] * 100:5.1f} %  {t['function']} "
            f"({t['calls_per_cycle']:.2f} calls per cycle)"
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reference", default="3d3ec64", help="git revision to compare with")
    ap.add_argument("--cycles", type=int, default=3000)
    ap.add_argument("--repeats", type=int, default=5, help="rounds of one run per side")
    ap.add_argument("--profile", action="store_true", help="profile both sides by stage")
    ap.add_argument("--json", default=None)
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--defaults", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.child:
        print(json.dumps(child(a.cycles, a.profile, a.defaults)))
        return
    rev = subprocess.run(
        ["git", "-C", str(ROOT), "rev-parse", "--short", a.reference],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()
    head = subprocess.run(
        ["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()
    dirty = subprocess.run(
        ["git", "-C", str(ROOT), "status", "--porcelain", "src"], capture_output=True, text=True
    ).stdout.strip()
    tmp = Path(tempfile.mkdtemp(prefix="bench_speedup_"))
    ref_tree = tmp / "reference"
    t_start = time.perf_counter()
    try:
        _worktree(a.reference, ref_tree)
        srcs = {"reference": ref_tree / "src", "new": ROOT / "src"}
        for src in srcs.values():  # warm: compile (the reference) or load numba's cache
            _run_child(src, 50)
        runs: dict[str, list[dict]] = {"reference": [], "new": []}
        for i in range(a.repeats):
            order = ("reference", "new") if i % 2 == 0 else ("new", "reference")
            for side in order:
                runs[side].append(_run_child(srcs[side], a.cycles, defaults=side == "new"))
                r = runs[side][-1]["tasks"]
                print(
                    f"round {i + 1}/{a.repeats} {side:9s} "
                    + ", ".join(
                        f"{t} {r[t]['cycles_per_s']:,.0f} cycles/s "
                        f"({r[t]['cycles_per_cpu_s']:,.0f} per CPU-second)"
                        for t in TASKS
                    ),
                    file=sys.stderr,
                    flush=True,
                )
        ratio_arm = (
            _summary(runs["new"], "arm")["best"] / _summary(runs["reference"], "arm")["best"]
        )
        profiles = {}
        if a.profile or ratio_arm < 3.0:
            for side, src in srcs.items():
                profiles[side] = _run_child(src, min(a.cycles, 2000), profile=True)["profile"]
    finally:
        _remove_worktree(ref_tree)
        try:
            tmp.rmdir()
        except OSError:
            pass
    wall = time.perf_counter() - t_start
    try:
        load = os.getloadavg()
    except OSError:
        load = None
    res = {
        "reference": rev,
        "new": head + (" (src modified)" if dirty else ""),
        "cycles": a.cycles,
        "repeats": a.repeats,
        "python": platform.python_version(),
        "machine": platform.platform(),
        "cpus": os.cpu_count(),
        "load_average_at_end": load,
        "bench_wall_s": wall,
        "tasks": {},
        "profiles": profiles,
    }
    print(
        f"cycles/s on one core, the earlier settings on both sides (the reference's defaults, "
        f"this tree's ANMParams(**EARLIER); 8 subnets × 32 neurons, 8 × 8 grids), "
        f"{a.cycles:,} cycles from seed 1, best (median) of {a.repeats} runs per side, "
        f"alternating; reference {rev}, new {res['new']}"
    )
    print("\n| task | measure | reference | new | new ÷ reference (best) | (median) | same run |")
    print("|---|---|---:|---:|---:|---:|---|")
    identical = True
    for name in TASKS:
        digests = {side: {r["tasks"][name]["digest"] for r in runs[side]} for side in runs}
        dtw = {side: {r["tasks"][name]["final_dtw"] for r in runs[side]} for side in runs}
        same = len(digests["reference"] | digests["new"]) == 1
        identical &= same
        res["tasks"][name] = {
            "digests": {k: sorted(v) for k, v in digests.items()},
            "final_dtw": {k: sorted(v) for k, v in dtw.items()},
            "identical": same,
        }
        verdict = (
            f"yes (final DTW {next(iter(dtw['new'])):.6g}, digest {next(iter(digests['new']))})"
            if same
            else f"NO: {res['tasks'][name]['digests']}"
        )
        for key, what in (
            ("cycles_per_s", "cycles/s (wall)"),
            ("cycles_per_cpu_s", "cycles per CPU-second"),
        ):
            ref, new = _summary(runs["reference"], name, key), _summary(runs["new"], name, key)
            res["tasks"][name][key] = {
                "reference": ref,
                "new": new,
                "ratio_best": new["best"] / ref["best"],
                "ratio_median": new["median"] / ref["median"],
            }
            print(
                f"| {name} | {what} | {ref['best']:,.0f} ({ref['median']:,.0f}) | "
                f"{new['best']:,.0f} ({new['median']:,.0f}) | "
                f"**{new['best'] / ref['best']:.2f}×** | {new['median'] / ref['median']:.2f}× | "
                f"{verdict} |"
            )
            verdict = "″"
    print(
        "\nthis tree's own defaults, against the reference's defaults (different settings, "
        "so different runs: not the same work)"
    )
    print(
        "\n| task | measure | reference (its defaults) | new (its defaults) "
        "| ratio (best) | (median) |"
    )
    print("|---|---|---:|---:|---:|---:|")
    for name in TASKS:
        mine = f"{name}/defaults"
        res["tasks"][mine] = {
            "final_dtw": sorted({r["tasks"][mine]["final_dtw"] for r in runs["new"]}),
            "digests": sorted({r["tasks"][mine]["digest"] for r in runs["new"]}),
        }
        for key, what in (
            ("cycles_per_s", "cycles/s (wall)"),
            ("cycles_per_cpu_s", "cycles per CPU-second"),
        ):
            ref, new = _summary(runs["reference"], name, key), _summary(runs["new"], mine, key)
            res["tasks"][mine][key] = {
                "reference": ref,
                "new": new,
                "ratio_best": new["best"] / ref["best"],
                "ratio_median": new["median"] / ref["median"],
            }
            print(
                f"| {name} | {what} | {ref['best']:,.0f} ({ref['median']:,.0f}) | "
                f"{new['best']:,.0f} ({new['median']:,.0f}) | "
                f"{new['best'] / ref['best']:.2f}× | {new['median'] / ref['median']:.2f}× |"
            )
    for side, prof in profiles.items():
        _print_profile(side, prof)
    load_s = ", ".join(f"{x:.2f}" for x in load) if load else "unknown"
    print(f"\nload average at the end: {load_s}; the benchmark took {wall:.0f} s")
    if a.json:
        Path(a.json).write_text(json.dumps(res, indent=2))
    sys.exit(0 if identical else 1)


if __name__ == "__main__":
    main()
