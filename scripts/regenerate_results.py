"""Regenerate every committed result with one command, and time each part.

    python scripts/regenerate_results.py                        # into results/ (replaces it)
    python scripts/regenerate_results.py --out /tmp/results     # anywhere else
    python scripts/regenerate_results.py --only world,compare-world --seeds 3 --out /tmp/r

It runs, in this order, the commands the committed results were made with (each folder's
``manifest.json`` or ``plan.json`` records its command; ``docs/reproduction.md`` and
``docs/baselines.md`` give them):

===================  =====================================================================
``world``            ``anmrehab reproduce world --scale paper --seeds 10``
``toronto``          ``anmrehab reproduce toronto --scale paper --seeds 10``
``compare-world``    ``anmrehab compare --suite world --scale quick --seeds 10``
``compare-toronto``  ``anmrehab compare --suite toronto --scale quick --seeds 10``
``plan``             ``anmrehab plan --patient P04 --movement Fwr_Bck --side L --stages 2
                     --scale paper …`` (the P04 plan)
``learning``         ``python scripts/check_learning.py --seeds 10 --cycles 600``
``index``            ``python scripts/write_results_index.py`` (the landing page)
===================  =====================================================================

The reproductions and comparisons use ``--workers`` processes (default: every core); each
step's folder is written whole by its own command (``--force`` replaces an earlier one). At
the end it prints each step's wall time and the total (``--timings FILE`` also writes them
as JSON). Tables are the same whatever the machine or the number of workers
(``scripts/diff_results.py OLD NEW`` compares two trees); wall times are not.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: Exit statuses that are a finished step: a plan with a refused stage exits 3 and writes the
#: rest (docs/plan.md), which is a result to commit like any other.
OK_STATUS = {"plan": (0, 3)}
STEPS = ("world", "toronto", "compare-world", "compare-toronto", "plan", "learning", "index")


def commands(out: Path, seeds: int, workers: int) -> dict[str, list[str]]:
    """The command of each step, writing under ``out``."""
    anmrehab = [sys.executable, "-m", "anmrehab.cli"]
    par = ["--workers", str(workers)]
    return {
        "world": [
            *anmrehab, "reproduce", "world", "--scale", "paper", "--seeds", str(seeds),
            *par, "--out", str(out / "world"), "--force",
        ],
        "toronto": [
            *anmrehab, "reproduce", "toronto", "--scale", "paper", "--seeds", str(seeds),
            *par, "--out", str(out / "toronto"), "--force",
        ],
        "compare-world": [
            *anmrehab, "compare", "--suite", "world", "--scale", "quick", "--seeds", str(seeds),
            *par, "--out", str(out / "compare" / "world"), "--force",
        ],
        "compare-toronto": [
            *anmrehab, "compare", "--suite", "toronto", "--scale", "quick",
            "--seeds", str(seeds), *par, "--out", str(out / "compare" / "toronto"), "--force",
        ],
        "plan": [
            *anmrehab, "plan", "--patient", "P04", "--movement", "Fwr_Bck", "--side", "L",
            "--stages", "2", "--scale", "paper", "--stage-input", "previous_output",
            "--warm-start", "healthy", "--learner", "anm", "--seed", "0",
            "--out", str(out / "plan_P04_Fwr_Bck_L"), "--force",
        ],
        "learning": [
            sys.executable, str(ROOT / "scripts" / "check_learning.py"), "--seeds", str(seeds),
            "--cycles", "600", "--out", str(out / "learning_check"),
        ],
        "index": [sys.executable, str(ROOT / "scripts" / "write_results_index.py"), str(out)],
    }  # fmt: skip


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "results", help="results folder")
    ap.add_argument("--seeds", type=int, default=10, help="seeds of every suite [10]")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--only", default=",".join(STEPS), help=f"steps, of {', '.join(STEPS)}")
    ap.add_argument("--timings", type=Path, default=None, help="write the wall times here")
    args = ap.parse_args()
    only = [s.strip() for s in args.only.split(",") if s.strip()]
    unknown = sorted(set(only) - set(STEPS))
    if unknown:
        ap.error(f"unknown step(s) {unknown}; choose from {', '.join(STEPS)}")
    args.out.mkdir(parents=True, exist_ok=True)
    out = args.out.resolve()
    # relative to the repository where it can be (the commands run there): no machine's
    # folder names in the committed pages
    out = out.relative_to(ROOT) if out.is_relative_to(ROOT) else out
    cmds = commands(out, args.seeds, args.workers)
    walls: dict[str, float] = {}
    t_all = time.perf_counter()
    for step in STEPS:
        if step not in only:
            continue
        print(f"== {step}: {' '.join(cmds[step][1:])}", flush=True)
        t0 = time.perf_counter()
        done = subprocess.run(cmds[step], cwd=ROOT)
        walls[step] = round(time.perf_counter() - t0, 1)
        if done.returncode not in OK_STATUS.get(step, (0,)):
            print(f"{step} failed (exit status {done.returncode})", file=sys.stderr)
            return done.returncode
        print(f"   {step}: {walls[step]:.1f} s", flush=True)
    total = round(time.perf_counter() - t_all, 1)
    print("\nwall time per step:")
    for step, wall in walls.items():
        print(f"  {step:16s} {wall:8.1f} s")
    print(f"  {'total':16s} {total:8.1f} s ({total / 60:.1f} min)")
    record = {
        "seeds": args.seeds,
        "workers": args.workers,
        "steps_s": walls,
        "total_s": total,
        "machine": {"platform": platform.platform(), "cores": os.cpu_count()},
    }
    if args.timings is not None:
        args.timings.write_text(json.dumps(record, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
