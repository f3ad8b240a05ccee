"""How the learner's cost grows: cycles/s against trajectory length, neurons and subnets.

From the paper's configuration (the 50-point arm task of ``benchmarks/bench_anm.py``,
default :class:`~anmrehab.anm.ANMParams`: 8 subnets × 32 neurons, 8 × 8 grids) one factor at a
time is changed: the trajectory's length (25, 50, 100, 200, 400 points; the world trajectory
resampled, input = target), the neurons per subnet (16, 32, 64) and the subnets (4, 8, 16).
For every row, in one process pinned to one core:

1. **speed and work**: ``--repeats`` runs of ``--cycles`` cycles from seed 1 (``run()`` timed,
   building the learner not), in rounds over the rows (so that a spell of load on the shared
   machine falls on every row alike), each stage counted and timed (a few timer calls per
   cycle, under 1 % of it): the automaton (neuron-steps it actually simulates, as the
   incremental kernel reports them, and those of the elite's record; beside them the steps of
   the mutated neurons were each simulated from rest), decoding (the candidates' neuron-steps
   decoded), fitness (DTW cells: evaluations × n_out × n_target, per axis), mutation (neurons
   drawn for) and the rest (Python per cycle). Cycles/s are the best (and the median) of the
   runs, and beside them the best per second of the thread's CPU time (the spells when the
   shared core was the neighbours' left out); a stage's time is its least over the runs, and
   µs/cycle their sum;
2. **growth**: each stage's cost per unit of its work is what must stay flat: a stage whose
   ns per unit rises from row to row grows faster than its work. ``expected`` is the base
   row's stage times scaled by each stage's work (the rest by cycles alone); measured ÷
   expected near 1 (or under) means nothing grows faster than its work;
3. **memory**: the learner's state (every array of :class:`~anmrehab.anm.state.ANMState`,
   which a checkpoint holds, plus the automaton's record of the elite's states, which a
   checkpoint rebuilds) and the peak of Python/NumPy allocations over building the learner and
   ``--mem-cycles`` cycles (tracemalloc; numba's own scratch is not traced). The process's
   peak RSS is printed at the end.

    python benchmarks/bench_growth.py                       # 1,000 cycles, 5 rounds (~2 min)
    python benchmarks/bench_growth.py --cycles 200 --repeats 1 --json /tmp/g.json  # a check
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import platform
import resource
import statistics
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

from anmrehab import __version__
from anmrehab.anm import ANM, ANMParams, evolution
from anmrehab.arm.movements import world_trajectory
from anmrehab.tasks import ArmTask, resample
from pinning import pin_one_core  # benchmarks/pinning.py

BASE = {"points": 50, "neurons": 32, "subnets": 8}
AXES = {"points": (25, 50, 100, 200, 400), "neurons": (16, 32, 64), "subnets": (4, 8, 16)}


def rows() -> list[dict]:
    """The configurations: the base, then one factor changed at a time (the base once)."""
    out = [dict(BASE)]
    for axis, values in AXES.items():
        out += [{**BASE, axis: v} for v in values if v != BASE[axis]]
    return out


def make(cfg: dict) -> tuple[ArmTask, ANMParams]:
    tr = world_trajectory(("shrug", "swing", "side-lift", "up-lift"))
    pts = resample(tr.points, cfg["points"])
    params = ANMParams(n_subnets=cfg["subnets"], neurons_per_subnet=cfg["neurons"])
    return ArmTask(pts, pts, name=f"arm{cfg['points']}"), params


def nbytes(obj, seen: set | None = None) -> int:
    """Bytes of every NumPy array reachable through ``obj``'s fields, tuples and lists."""
    seen = set() if seen is None else seen
    if id(obj) in seen:
        return 0
    seen.add(id(obj))
    if isinstance(obj, np.ndarray):
        return obj.nbytes
    if isinstance(obj, list | tuple):
        return sum(nbytes(x, seen) for x in obj)
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return sum(nbytes(getattr(obj, f.name), seen) for f in dataclasses.fields(obj))
    return 0


def state_bytes(anm: ANM) -> dict:
    st = anm.state
    history = 8 * len(st.history_fitness)  # float64 each in a checkpoint
    arrays = nbytes(st) + history
    auto = anm._auto
    record = sum(nbytes(getattr(auto, k, None)) for k in ("record", "summary", "record_raster"))
    record += nbytes(getattr(auto, "tables", None)) + nbytes(getattr(auto, "differs", None))
    return {"state": arrays, "record": record}


class _Meter:
    """Wrap a callable: add up its time, and the work ``units(*args, result)`` says it did."""

    def __init__(self, fn, units):
        self.fn, self.units = fn, units
        self.time = 0.0
        self.work = 0.0

    def __call__(self, *a, **kw):
        t0 = time.perf_counter()
        r = self.fn(*a, **kw)
        self.time += time.perf_counter() - t0
        self.work += self.units(*a, r)
        return r


def combine(runs: list[dict], cycles: int) -> dict:
    """Rows' metered runs → cycles/s (best and median) and each stage's least time (on a shared
    machine the least is the stage's own cost; the rest is the neighbours')."""
    totals = [r["us_per_cycle"] for r in runs]
    out = dict(runs[0])
    out["cycles_per_s"] = 1e6 / min(totals)
    out["median_cycles_per_s"] = 1e6 / statistics.median(totals)
    out["cycles_per_cpu_s"] = 1e6 / min(r["cpu_us_per_cycle"] for r in runs)
    out["stages"] = {
        k: {
            "us_per_cycle": min(r["stages"][k]["us_per_cycle"] for r in runs),
            "work_per_cycle": runs[0]["stages"][k]["work_per_cycle"],
        }
        for k in runs[0]["stages"]
    }
    out["us_per_cycle"] = sum(v["us_per_cycle"] for v in out["stages"].values())
    return out


def _work(cfg: dict, cycles: int) -> dict:
    task, params = make(cfg)
    anm = ANM(task, params, seed=1)
    m, n = params.neurons_per_subnet, cfg["points"]
    steps = params.window(n)
    auto = anm._auto
    nominal = [0]  # the mutated neurons' steps, were each simulated from rest

    def simulated(*a):  # offspring(genome, touched, ...) returns the neuron-steps simulated
        nominal[0] += int(a[1].sum()) * steps
        return a[-1]

    off = _Meter(auto.offspring, simulated)
    fol = _Meter(auto.follow, lambda *a: a[-1] * steps)  # returns the neurons recorded
    auto.offspring, auto.follow = off, fol

    dec = anm._decoder
    cand = _Meter(
        dec.candidates, lambda rasters, masks, *rest: max(len(rasters), len(masks)) * m * steps
    )
    dec.candidates = cand
    fit = _Meter(task.fitness, lambda *a: 3 * n * n)  # one DTW per axis, n × n cells
    task.fitness = fit
    breed = _Meter(evolution.breed, lambda *a: a[0].shape[0] * a[0].shape[1])
    masks = _Meter(evolution.mutate_masks, lambda *a: a[0].size)
    old = evolution.breed, evolution.mutate_masks
    evolution.breed, evolution.mutate_masks = breed, masks
    try:
        t0, c0 = time.perf_counter(), time.thread_time()
        anm.run(cycles)
        total, cpu = time.perf_counter() - t0, time.thread_time() - c0
    finally:
        evolution.breed, evolution.mutate_masks = old
    stages = {
        "automaton": (off.time + fol.time, off.work + fol.work),
        "decoding": (cand.time, cand.work),
        "fitness": (fit.time, fit.work),
        "mutation": (breed.time + masks.time, breed.work + masks.work),
    }
    stages["rest"] = (total - sum(t for t, _ in stages.values()), float(cycles))
    return {
        "final_dtw": float(anm.state.elite_fitness),
        "window_steps": steps,
        "us_per_cycle": 1e6 * total / cycles,
        "cpu_us_per_cycle": 1e6 * cpu / cycles,
        "evals_per_cycle": fit.work / (3 * n * n) / cycles,
        "nominal_steps_per_cycle": nominal[0] / cycles,
        "stages": {
            k: {"us_per_cycle": 1e6 * t / cycles, "work_per_cycle": w / cycles}
            for k, (t, w) in stages.items()
        },
    }


def memory(cfg: dict, cycles: int) -> dict:
    task, params = make(cfg)
    tracemalloc.start()
    try:
        anm = ANM(task, params, seed=1)
        anm.run(cycles)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    return {"traced_peak": peak, **state_bytes(anm)}


def _label(cfg: dict) -> str:
    return f"{cfg['points']} pts, {cfg['subnets']} × {cfg['neurons']}"


def _kb(b: float) -> str:
    return f"{b / 1024:,.0f} kB" if b < 10 * 2**20 else f"{b / 2**20:,.1f} MB"


def report(res: list[dict]) -> None:
    base = res[0]["work"]["stages"]
    print("| configuration | T (steps) | cycles/s (median) | per CPU-second | µs/cycle | "
          "neuron-steps / cycle: simulated (from rest) | DTW cells / cycle | evals / cycle | "
          "measured ÷ expected | state + record | traced peak |")  # fmt: skip
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in res:
        w, s = r["work"], r["work"]["stages"]
        expected = sum(
            base[k]["us_per_cycle"] * (s[k]["work_per_cycle"] / base[k]["work_per_cycle"])
            for k in base
        )
        r["measured_over_expected"] = w["us_per_cycle"] / expected
        mem = r["memory"]
        print(
            f"| {_label(r['config'])} | {w['window_steps']} | {w['cycles_per_s']:,.0f} "
            f"({w['median_cycles_per_s']:,.0f}) | {w['cycles_per_cpu_s']:,.0f} | "
            f"{w['us_per_cycle']:,.0f} | "
            f"{s['automaton']['work_per_cycle']:,.0f} ({w['nominal_steps_per_cycle']:,.0f}) | "
            f"{s['fitness']['work_per_cycle']:,.0f} | "
            f"{w['evals_per_cycle']:.2f} | {r['measured_over_expected']:.2f} | "
            f"{_kb(mem['state'])} + {_kb(mem['record'])} | {_kb(mem['traced_peak'])} |"
        )
    print("\ncost per unit of each stage's work (a rising column grows faster than its work):")
    print("| configuration | automaton ns / neuron-step | decoding ns / neuron-step | "
          "fitness ns / DTW cell | mutation ns / neuron | rest µs / cycle | shares "
          "(automaton, decoding, fitness, mutation, rest) |")  # fmt: skip
    print("|---|---:|---:|---:|---:|---:|---|")
    for r in res:
        s, tot = r["work"]["stages"], r["work"]["us_per_cycle"]

        def per(k, s=s):  # ns per unit of the stage's work
            return 1e3 * s[k]["us_per_cycle"] / max(s[k]["work_per_cycle"], 1e-12)

        shares = ", ".join(f"{100 * s[k]['us_per_cycle'] / tot:.0f}" for k in s)
        print(
            f"| {_label(r['config'])} | {per('automaton'):.1f} | {per('decoding'):.2f} | "
            f"{per('fitness'):.2f} | {per('mutation'):.1f} | {s['rest']['us_per_cycle']:.0f} | "
            f"{shares} % |"
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cycles", type=int, default=1000)
    ap.add_argument("--repeats", type=int, default=5, help="rounds of one run per row")
    ap.add_argument("--mem-cycles", type=int, default=300)
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    pinned = pin_one_core()
    t_start = time.perf_counter()
    task, params = make(BASE)
    ANM(task, params, seed=0).run(40)  # compile or load every kernel
    configs = rows()
    runs: list[list[dict]] = [[] for _ in configs]
    for i in range(a.repeats):  # round robin: a spell of load falls on every row alike
        for cfg, got in zip(configs, runs):
            got.append(_work(cfg, a.cycles))
        print(f"round {i + 1}/{a.repeats} done", file=sys.stderr, flush=True)
    res = [
        {"config": cfg, "work": combine(got, a.cycles), "memory": memory(cfg, a.mem_cycles)}
        for cfg, got in zip(configs, runs)
    ]
    wall = time.perf_counter() - t_start
    print(
        f"anmrehab {__version__}, Python {platform.python_version()}, {pinned}; "
        f"{a.cycles:,} cycles from seed 1, best (median) of {a.repeats} metered runs per row, "
        f"in rounds over the rows; memory over "
        f"{a.mem_cycles} cycles\n"
    )
    report(res)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"\npeak RSS of this process: {_kb(peak)}; load average at the end: {load}; "
          f"the benchmark took {wall:.0f} s")  # fmt: skip
    if a.json:
        Path(a.json).write_text(json.dumps({"rows": res, "wall_s": wall, "load": load}, indent=2))


if __name__ == "__main__":
    main()
