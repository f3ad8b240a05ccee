"""Speed of the ANM learner: kernel against reference, cycles per second, and a profile.

Measures in one run:

1. neuron-steps per second of the numba cellular-automaton kernel against the NumPy reference,
   on the same random genomes and input (the ratio is the figure; target ≥ 20×);
2. cycles per second on one core for the paper's configuration: 8 subnets × 32 neurons,
   8 × 8 grids, the 50-point arm task (kinematics + exact DTW) (target ≥ 1,500 with the
   default parameters), with and without the spike cache: the best of ``--repeats`` runs
   (on a shared machine the slower runs measure the neighbours, not the learner) and the
   median beside it;
3. where the time of a cycle goes (cProfile, grouped by stage).

Usage: python benchmarks/bench_anm.py [--cycles 2000] [--repeats 5] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import numpy as np

from anmrehab import __version__
from anmrehab.anm import ANM, ANMParams
from anmrehab.anm.cytoskeleton import rule_args, simulate_population
from anmrehab.anm.cytoskeleton_reference import simulate_neuron_reference
from anmrehab.anm.encoding import encode_input
from anmrehab.anm.genome import random_genome
from anmrehab.arm.kinematics import workspace_bounds
from anmrehab.arm.movements import world_trajectory
from anmrehab.tasks import ArmTask
from pinning import pin_one_core  # benchmarks/pinning.py


def kernel_vs_reference(n_ref_neurons: int = 64, repeats: int = 30) -> dict:
    p = ANMParams()
    rng = np.random.default_rng(0)
    genome = random_genome(p, rng, n_subnets=8)
    tr = world_trajectory(("shrug", "swing", "side-lift", "up-lift"))
    lo, hi = workspace_bounds()
    lines = encode_input(tr.points, np.stack([lo, hi]), p.levels)
    t_steps = p.window(lines.shape[0])
    raster = np.zeros((8, p.neurons_per_subnet, t_steps), np.uint8)
    which = np.ones((8, p.neurons_per_subnet), np.bool_)
    args = (lines, *rule_args(p), raster)
    simulate_population(*genome.arrays(), which, *args)  # compile
    t0 = time.perf_counter()
    for _ in range(repeats):
        simulate_population(*genome.arrays(), which, *args)
    fast = (time.perf_counter() - t0) / repeats
    fast_rate = which.sum() * t_steps / fast
    t0 = time.perf_counter()
    for k in range(n_ref_neurons):
        s, n = divmod(k, p.neurons_per_subnet)
        simulate_neuron_reference(
            *(a[s, n] for a in genome.arrays()), lines, delta_in=p.delta_in, n_steps=t_steps
        )
    ref = time.perf_counter() - t0
    ref_rate = n_ref_neurons * t_steps / ref
    return {
        "numba_neuron_steps_per_s": fast_rate,
        "reference_neuron_steps_per_s": ref_rate,
        "ratio": fast_rate / ref_rate,
        "window_steps": t_steps,
    }


def arm_task() -> ArmTask:
    tr = world_trajectory(("shrug", "swing", "side-lift", "up-lift"))
    return ArmTask(tr.points, tr.points, name=tr.name)


def cycles_per_second(cycles: int, use_cache: bool = True, repeats: int = 5) -> dict:
    task = arm_task()
    ANM(task, ANMParams(), seed=0).run(40)  # compile everything
    walls = []
    for _ in range(repeats):
        anm = ANM(task, ANMParams(), seed=1, use_cache=use_cache)
        t0 = time.perf_counter()
        anm.run(cycles)
        walls.append(time.perf_counter() - t0)
    best, median = min(walls), float(np.median(walls))
    return {
        "cycles": cycles,
        "repeats": repeats,
        "wall_s": best,
        "cycles_per_s": cycles / best,
        "median_cycles_per_s": cycles / median,
    }


class _Timer:
    """Wrap a callable and add up the time spent in it."""

    def __init__(self, fn):
        self.fn = fn
        self.total = 0.0

    def __call__(self, *a, **kw):
        t0 = time.perf_counter()
        try:
            return self.fn(*a, **kw)
        finally:
            self.total += time.perf_counter() - t0


def profile(cycles: int) -> dict:
    """Time each stage of a cycle by wrapping it; the rest is Python bookkeeping."""
    from anmrehab.anm import evolution

    task = arm_task()
    anm = ANM(task, ANMParams(), seed=2)
    anm.run(20)
    auto, decoder = anm._auto, anm._decoder
    off, fol = _Timer(auto.offspring), _Timer(auto.follow)
    dec = _Timer(decoder.candidates)
    fit = _Timer(task.fitness)
    mut = _Timer(evolution.breed)
    masks = _Timer(evolution.mutate_masks)
    auto.offspring, auto.follow, decoder.candidates, task.fitness = off, fol, dec, fit
    old_mut, old_masks = evolution.breed, evolution.mutate_masks
    evolution.breed, evolution.mutate_masks = mut, masks
    try:
        t0 = time.perf_counter()
        anm.run(cycles)
        total = time.perf_counter() - t0
    finally:
        evolution.breed, evolution.mutate_masks = old_mut, old_masks
    shares = {
        "cellular automaton (numba: the offspring re-simulated, the elite's record)": off.total
        + fol.total,
        "decoding spikes to sequences (numba)": dec.total,
        "arm kinematics + DTW (task.fitness)": fit.total,
        "mutation of genomes (numba, with the copy of the elite)": mut.total,
        "mutation of masks": masks.total,
    }
    shares["everything else (Python: copying, bookkeeping, timers)"] = total - sum(shares.values())
    return {
        "profiled_cycles": cycles,
        "wall_s": total,
        "shares": {k: v / total for k, v in shares.items()},
    }


def main() -> None:
    ap = argparse.ArgumentParser(description="ANM speed benchmark")
    ap.add_argument("--cycles", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    pinned = pin_one_core()
    res = {
        "anmrehab": __version__,
        "python": platform.python_version(),
        "machine": platform.platform(),
        "cpu": platform.processor() or platform.machine(),
        "affinity": pinned,
    }
    res["kernel"] = kernel_vs_reference()
    res["cached"] = cycles_per_second(args.cycles, use_cache=True, repeats=args.repeats)
    res["uncached"] = cycles_per_second(
        max(200, args.cycles // 5), use_cache=False, repeats=args.repeats
    )
    res["profile"] = profile(min(args.cycles, 1000))
    k = res["kernel"]
    print(
        f"kernel: numba {k['numba_neuron_steps_per_s']:.3g} neuron-steps/s, reference "
        f"{k['reference_neuron_steps_per_s']:.3g} → {k['ratio']:.0f}× faster"
    )
    c, u = res["cached"], res["uncached"]
    print(
        f"cycles/s, one core, paper configuration (8 × 32, 8 × 8, 50-point arm task), best of "
        f"{c['repeats']} (median): {c['cycles_per_s']:.0f} ({c['median_cycles_per_s']:.0f}) with "
        f"the spike cache, {u['cycles_per_s']:.0f} ({u['median_cycles_per_s']:.0f}) without "
        f"({c['cycles_per_s'] / u['cycles_per_s']:.1f}×)"
    )
    print("where a cycle's time goes:")
    for label, share in res["profile"]["shares"].items():
        print(f"  {share * 100:5.1f} %  {label}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(res, fh, indent=2)


if __name__ == "__main__":
    main()
