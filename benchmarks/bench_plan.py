"""Where the time of ``anmrehab plan`` goes, at the default scale.

Runs the command as a user would (a fresh process, the synthetic stand-in, ``--scale quick``)
``--runs`` times, and reports the wall time and the split that the plan records in
``plan.json`` (``timings_s``): making the data, the match, learning, the robot's side (IK,
retiming, checks), the MuJoCo replay, the exports, the figures, the renders (animations and the
filmstrip) and plan.html. The rest of the wall time is the interpreter starting and importing.
The figure of merit is the share of rendering (figures + renders) in the wall time, measured in
the same run.

Usage: python benchmarks/bench_plan.py [--runs 3] [--scale quick] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def run_once(scale: str, folder: Path) -> dict:
    argv = [sys.executable, "-m", "anmrehab.cli", "plan", "--patient", "P04", "--movement",
            "Fwr_Bck", "--side", "L", "--scale", scale, "--out", str(folder)]  # fmt: skip
    t0 = time.perf_counter()
    subprocess.run(argv, check=True, capture_output=True)
    wall = time.perf_counter() - t0
    timings = json.loads((folder / "plan.json").read_text())["timings_s"]
    return {"wall_s": wall, **timings}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--scale", default="quick")
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(a.runs):
            rows.append(run_once(a.scale, Path(tmp) / f"plan{i}"))
    keys = list(rows[0])
    med = {k: sorted(r[k] for r in rows)[len(rows) // 2] for k in keys}
    med["startup_s"] = med["wall_s"] - sum(v for k, v in med.items() if k != "wall_s")
    drawing = med["figures_s"] + med["render_s"]
    print(f"anmrehab plan --scale {a.scale}: median of {a.runs} runs")
    print("| part | time (s) | share of wall |")
    print("|---|---:|---:|")
    for k, v in med.items():
        print(f"| {k.removesuffix('_s')} | {v:.2f} | {100 * v / med['wall_s']:.0f} % |")
    print(f"rendering (figures + renders): {drawing:.2f} s, {100 * drawing / med['wall_s']:.0f} % "
          "of the wall time")  # fmt: skip
    if a.json:
        Path(a.json).write_text(json.dumps({"runs": rows, "median": med}, indent=2))


if __name__ == "__main__":
    main()
