"""Does the ANM learn? Up-lift → up-lift on the arm, 600 cycles, 10 seeds (issue: "It must learn").

Reports, per setting, the median and spread (min–max, interquartile range) of

- the improvement rate (Eq. 4) between cycle 1 and cycle 600, against the paper's 73 %
  (Table 3, up-lift);
- the final DTW divided by the best-constant DTW (docs/model.md §9): a learner worse than a
  flat line (ratio ≥ 1) has learned nothing.

It compares the two ways a silent motor group can be decoded (``silent="top"``, the equation
at t = 1, and ``silent="rest"``, the rest angle) so the default is chosen by evidence.

The answer comes first: a page (``<out>.html``, and ``<out>.md`` beside it) whose first line
says whether the default setting learns, then the table it rests on and where it came from
(anmrehab version, commit, date, command, machine, seeds).

Usage: python scripts/check_learning.py [--seeds 10] [--cycles 600] [--out results/learning_check]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from anmrehab.anm import ANM, ANMParams
from anmrehab.arm.movements import world_trajectory
from anmrehab.metrics import improvement_rate
from anmrehab.provenance import collect
from anmrehab.report.note import Note, write_note
from anmrehab.tasks import ArmTask

#: The paper's improvement rate of up-lift at cycle 600 (Table 3).
PAPER_RATE = 73.2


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


def answer(label: str, r: dict, cycles: int) -> str:
    """The first line of the page: does the default setting learn, and how well."""
    ratios, rates = r["ratios"], r["rates"]
    below = int((ratios < 1).sum())
    learns = below == len(ratios) and float(np.median(rates)) > 0
    return (
        f"{'Yes' if learns else 'No'}: with the default setting ({label}), the ANM ends below "
        f"the best flat line in {below} of {len(ratios)} seeds (median final DTW "
        f"{np.median(ratios):.2f}× the best constant's), with a median improvement rate of "
        f"{np.median(rates):.1f} % by cycle {cycles} (the paper: {PAPER_RATE} %)."
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--cycles", type=int, default=600)
    ap.add_argument(
        "--out", type=Path, default=None, help="write OUT.html and OUT.md (a page and its Markdown)"
    )
    args = ap.parse_args()
    settings = {"silent='rest' (default)": {"silent": "rest"}, "silent='top'": {"silent": "top"}}
    command = f"python scripts/check_learning.py --seeds {args.seeds} --cycles {args.cycles}"
    if args.out is not None:
        command += f" --out {args.out.name if args.out.is_absolute() else args.out}"
    prov = collect(command, range(args.seeds))
    rows, results = [], {}
    for label, setting in settings.items():
        r = results[label] = run(setting, args.seeds, args.cycles)
        rows.append(
            [label, _spread(r["rates"], "{:.1f}"), _spread(r["ratios"], "{:.3f}"),
             f"{r['wall']:.1f} s"]
        )  # fmt: skip
        print(" | ".join(rows[-1]), flush=True)
    default = next(iter(settings))
    note = Note(
        title=f"Does the ANM learn? Up-lift → up-lift, {args.cycles} cycles, seeds 0–"
        f"{args.seeds - 1}",
        answer=answer(default.removesuffix(" (default)"), results[default], args.cycles),
        headers=["setting", "improvement rate, %", "final DTW / best-constant DTW", "wall time"],
        rows=rows,
        provenance=prov,
        align=["left", "right", "right", "right"],
        notes=[
            f"The paper's Table 3 gives an improvement rate of {PAPER_RATE} % for up-lift at "
            f"cycle 600. The improvement rate (Eq. 4) runs from cycle 1 to cycle {args.cycles}; "
            "a final DTW at or above the best-constant DTW (docs/model.md §9) has learned "
            "nothing a flat line could not do.",
            "The two settings decode a silent motor group differently: `silent='rest'` (the "
            "default) holds the rest angle, `silent='top'` evaluates the equation at t = 1.",
            f"Best-constant DTW of the up-lift target: {results[default]['best_constant']:.3f}. "
            "Medians with the inter-quartile range (IQR) and the range over the seeds.",
        ],
    )
    if args.out is not None:
        for path in write_note(args.out.parent, args.out.name, note):
            print(f"wrote {path}")


if __name__ == "__main__":
    main()
