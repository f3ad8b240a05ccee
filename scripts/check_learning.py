"""Does the ANM learn? Up-lift → up-lift on the arm, 600 cycles, 10 seeds (issue: "It must learn").

Reports, per setting, the median and spread (min–max, interquartile range) of

- the improvement rate (Eq. 4) between cycle 1 and cycle 600, against the paper's 73 %
  (Table 3, up-lift);
- the final DTW divided by the best-constant DTW (docs/model.md §9): a learner worse than a
  flat line (ratio ≥ 1) has learned nothing.

It compares the two ways a silent motor group can be decoded (``silent="top"``, the equation
at t = 1, and ``silent="rest"``, the rest angle) so the default is chosen by evidence.

Usage: python scripts/check_learning.py [--seeds 10] [--cycles 600] [--out results/learning]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from anmrehab import __version__
from anmrehab.anm import ANM, ANMParams
from anmrehab.arm.movements import world_trajectory
from anmrehab.atomic import atomic_write_text
from anmrehab.metrics import improvement_rate
from anmrehab.tasks import ArmTask


def run(setting: dict, seeds: int, cycles: int, movement=("up-lift",)) -> dict:
    tr = world_trajectory(movement)
    task = ArmTask(tr.points, tr.points, name=tr.name)
    bc = task.best_constant_dtw()
    rates, ratios, walls = [], [], []
    for seed in range(seeds):
        anm = ANM(task, ANMParams(**setting), seed=seed)
        t0 = time.perf_counter()
        hist = anm.run(cycles)
        walls.append(time.perf_counter() - t0)
        rates.append(improvement_rate(hist[0], hist[-1]))
        ratios.append(hist[-1] / bc)
    return {
        "rates": np.array(rates),
        "ratios": np.array(ratios),
        "best_constant": bc,
        "wall": float(np.sum(walls)),
    }


def _spread(a: np.ndarray, fmt: str) -> str:
    q1, med, q3 = np.percentile(a, [25, 50, 75])
    return (
        f"{fmt.format(med)} (IQR {fmt.format(q1)}–{fmt.format(q3)}, "
        f"range {fmt.format(a.min())}–{fmt.format(a.max())})"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--cycles", type=int, default=600)
    ap.add_argument("--out", type=Path, default=None, help="write a Markdown summary here")
    args = ap.parse_args()
    settings = {"silent='rest' (default)": {"silent": "rest"}, "silent='top'": {"silent": "top"}}
    lines = [
        f"# Does the ANM learn? up-lift → up-lift, {args.cycles} cycles, seeds 0–{args.seeds - 1}",
        "",
        f"anmrehab {__version__}; command: `python scripts/check_learning.py --seeds "
        f"{args.seeds} --cycles {args.cycles}`.",
        "The paper's Table 3 gives an improvement rate of 73.2 % for up-lift at cycle 600.",
        "",
        "| setting | improvement rate, % | final DTW / best-constant DTW | wall time |",
        "|---|---|---|---|",
    ]
    for label, setting in settings.items():
        r = run(setting, args.seeds, args.cycles)
        lines.append(
            f"| {label} | {_spread(r['rates'], '{:.1f}')} | "
            f"{_spread(r['ratios'], '{:.3f}')} | {r['wall']:.1f} s |"
        )
        print(lines[-1], flush=True)
    lines += ["", f"Best-constant DTW of the up-lift target: {r['best_constant']:.3f}.", ""]
    text = "\n".join(lines)
    if args.out is not None:
        atomic_write_text(args.out, text)
        print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
