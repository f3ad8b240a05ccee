"""Compare ANM settings on Artificial World self-mapping tasks, over many seeds.

Each setting learns each task (input = target = one Artificial World movement) for a number of
cycles from each seed; the figure compared is final DTW / best-constant DTW (docs/model.md §9),
lower is better, with a paired Wilcoxon test between the first two settings (pairs: same task and
seed). This is how parameter defaults are chosen by evidence (docs/deviations.md).

Usage:
    python scripts/compare_settings.py "p_neuron_mutation=0.2" "p_neuron_mutation=0.4" \\
        [--seeds 200:240] [--cycles 600] [--workers 2]
A setting is a comma-separated list of NAME=VALUE; "default" is ANMParams() as it stands.
"""

from __future__ import annotations

import argparse
import itertools
from concurrent.futures import ProcessPoolExecutor

import numpy as np

TASKS = (
    ("up-lift",),
    ("side-lift",),
    ("swing", "up-lift"),
    ("shrug", "up-lift"),
    ("shrug", "swing", "side-lift", "up-lift"),
)


def parse_setting(text: str) -> dict:
    if text == "default":
        return {}
    out = {}
    for pair in text.split(","):
        key, _, raw = pair.partition("=")
        try:
            out[key.strip()] = int(raw)
        except ValueError:
            try:
                out[key.strip()] = float(raw)
            except ValueError:
                out[key.strip()] = raw
    return out


def one(job):
    from anmrehab.anm import ANM, ANMParams
    from anmrehab.arm.movements import world_trajectory
    from anmrehab.metrics import improvement_rate
    from anmrehab.tasks import ArmTask

    setting, combo, seed, cycles = job
    tr = world_trajectory(combo)
    task = ArmTask(tr.points, tr.points, name=tr.name)
    hist = ANM(task, ANMParams(**setting), seed=seed).run(cycles)
    return improvement_rate(hist[0], hist[-1]), hist[-1] / task.best_constant_dtw()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("settings", nargs="+")
    ap.add_argument("--seeds", default="200:240")
    ap.add_argument("--cycles", type=int, default=600)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument(
        "--all-movements",
        action="store_true",
        help="use all 15 Artificial World movements instead of the 5 default tasks",
    )
    args = ap.parse_args()
    lo, hi = (int(x) for x in args.seeds.split(":"))
    seeds = range(lo, hi)
    settings = [parse_setting(s) for s in args.settings]
    tasks = TASKS
    if args.all_movements:
        from anmrehab.arm.movements import combinations

        tasks = tuple(combinations())
    results = {}
    with ProcessPoolExecutor(args.workers) as pool:
        for label, setting in zip(args.settings, settings):
            jobs = [(setting, c, s, args.cycles) for c, s in itertools.product(tasks, seeds)]
            results[label] = np.array(list(pool.map(one, jobs, chunksize=4)))
    print(
        f"seeds {lo}–{hi - 1}, {args.cycles} cycles; median final/best-constant "
        f"(median improvement rate %)"
    )
    header = "| task | " + " | ".join(args.settings) + " |"
    print(header)
    print("|---" * (len(args.settings) + 1) + "|")
    n = len(seeds)
    for k, combo in enumerate(tasks):
        cells = []
        for label in args.settings:
            r = results[label][k * n : (k + 1) * n]
            cells.append(f"{np.median(r[:, 1]):.3f} ({np.median(r[:, 0]):.1f} %)")
        print(f"| {'+'.join(combo)} | " + " | ".join(cells) + " |")
    cells = [
        f"{np.median(results[lb][:, 1]):.3f} ({np.median(results[lb][:, 0]):.1f} %)"
        for lb in args.settings
    ]
    print("| all | " + " | ".join(cells) + " |")
    if len(settings) >= 2:
        from scipy.stats import wilcoxon

        a, b = results[args.settings[0]][:, 1], results[args.settings[1]][:, 1]
        print(
            f"\n{args.settings[1]} lower than {args.settings[0]} in {(b < a).sum()}/{a.size} "
            f"paired runs, higher in {(b > a).sum()}, equal in {(b == a).sum()}; Wilcoxon "
            f"signed-rank p = {wilcoxon(a, b).pvalue:.2g} (ties dropped)"
        )


if __name__ == "__main__":
    main()
