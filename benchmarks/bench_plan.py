"""Where the time of ``anmrehab plan`` goes, at the default scale; optionally against a reference.

Runs the command as a user would (a fresh process, the synthetic stand-in, ``--scale quick``)
``--runs`` times, and reports the wall time and the split that the plan records in
``plan.json`` (``timings_s``): making the data, the match, learning, the robot's side (IK,
retiming, checks), the MuJoCo replay, the exports, the figures, the renders (animations and the
filmstrip) and plan.html. The rest of the wall time is the interpreter starting and importing.
The figure of merit is the share of rendering (figures + renders) in the wall time, measured in
the same run.

With ``--reference REV`` the same command also runs with the code of a git revision, checked
out into a temporary ``git worktree`` (removed afterwards), in alternation with this tree's
(``PYTHONPATH`` pointing at each side's ``src/``, each side warmed by one untimed run first, so
that numba's kernels are compiled and, where the code caches it, the synthetic stand-in is in
a cache folder of the benchmark's own), and prints both sides' medians and their ratio. With
``--cold`` this tree's side also times one run with an empty cache folder (a user's first run).

Usage: python benchmarks/bench_plan.py [--runs 3] [--scale quick] [--json out.json]
       python benchmarks/bench_plan.py --reference 3d3ec64 --runs 3 --cold
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run_once(scale: str, folder: Path, env: dict | None = None) -> dict:
    argv = [sys.executable, "-m", "anmrehab.cli", "plan", "--patient", "P04", "--movement",
            "Fwr_Bck", "--side", "L", "--scale", scale, "--out", str(folder)]  # fmt: skip
    t0 = time.perf_counter()
    res = subprocess.run(argv, capture_output=True, env=env, text=True)
    wall = time.perf_counter() - t0
    if res.returncode != 0:
        sys.exit(f"plan failed ({env and env.get('PYTHONPATH')}):\n{res.stderr[-3000:]}")
    timings = json.loads((folder / "plan.json").read_text())["timings_s"]
    return {"wall_s": wall, **timings}


def medians(rows: list[dict]) -> dict:
    keys = list(dict.fromkeys(k for r in rows for k in r))
    med = {}
    for k in keys:
        vals = sorted(r[k] for r in rows if k in r)
        med[k] = vals[len(vals) // 2]
    med["startup_s"] = med["wall_s"] - sum(v for k, v in med.items() if k != "wall_s")
    return med


def _env(src: Path, cache: Path) -> dict:
    return dict(os.environ, PYTHONPATH=str(src), ANMREHAB_CACHE_DIR=str(cache))


def compare(a, tmp: Path) -> dict:
    ref_tree = tmp / "reference"
    subprocess.run(
        ["git", "-C", str(ROOT), "worktree", "add", "--detach", str(ref_tree), a.reference],
        check=True,
        capture_output=True,
    )
    try:
        envs = {
            "reference": _env(ref_tree / "src", tmp / "cache-reference"),
            "new": _env(ROOT / "src", tmp / "cache-new"),
        }
        for side, env in envs.items():  # warm: numba's kernels, the stand-in's cache
            run_once(a.scale, tmp / f"warm-{side}", env)
        rows: dict[str, list[dict]] = {"reference": [], "new": []}
        for i in range(a.runs):
            order = ("reference", "new") if i % 2 == 0 else ("new", "reference")
            for side in order:
                rows[side].append(run_once(a.scale, tmp / f"{side}{i}", envs[side]))
                print(f"run {i + 1} {side}: {rows[side][-1]['wall_s']:.1f} s", file=sys.stderr)
        cold = None
        if a.cold:
            env = _env(ROOT / "src", tmp / "cache-cold")
            cold = run_once(a.scale, tmp / "cold", env)
    finally:
        subprocess.run(
            ["git", "-C", str(ROOT), "worktree", "remove", "--force", str(ref_tree)],
            capture_output=True,
        )
    return {"rows": rows, "cold": cold}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--scale", default="quick")
    ap.add_argument("--reference", default=None, help="a git revision to compare with")
    ap.add_argument("--cold", action="store_true", help="with --reference: one run, no cache")
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    if a.reference is None:
        rows = []
        with tempfile.TemporaryDirectory() as tmp:
            for i in range(a.runs):
                rows.append(run_once(a.scale, Path(tmp) / f"plan{i}"))
        med = medians(rows)
        drawing = med["figures_s"] + med["render_s"]
        print(f"anmrehab plan --scale {a.scale}: median of {a.runs} runs")
        print("| part | time (s) | share of wall |")
        print("|---|---:|---:|")
        for k, v in med.items():
            print(f"| {k.removesuffix('_s')} | {v:.2f} | {100 * v / med['wall_s']:.0f} % |")
        print(f"rendering (figures + renders): {drawing:.2f} s, "
              f"{100 * drawing / med['wall_s']:.0f} % of the wall time")  # fmt: skip
        if a.json:
            Path(a.json).write_text(json.dumps({"runs": rows, "median": med}, indent=2))
        return
    tmp = Path(tempfile.mkdtemp(prefix="bench_plan_"))
    try:
        got = compare(a, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    ref, new = medians(got["rows"]["reference"]), medians(got["rows"]["new"])
    print(f"anmrehab plan --scale {a.scale}: median of {a.runs} runs per side, alternating; "
          f"reference {a.reference}, new this tree (its stand-in cached)")  # fmt: skip
    cold = got["cold"]
    print(
        "| part | reference (s) | new (s) | new ÷ reference |"
        + (" new, no cache (s) |" * bool(cold))
    )
    print("|---|---:|---:|---:|" + ("---:|" * bool(cold)))
    for k in dict.fromkeys([*ref, *new]):
        r, n = ref.get(k), new.get(k)
        ratio = f"{n / r:.2f}" if r and n is not None else "–"
        cells = [f"{v:.2f}" if v is not None else "–" for v in (r, n)]
        extra = f" {cold[k]:.2f} |" if cold and k in cold else (" – |" if cold else "")
        print(f"| {k.removesuffix('_s')} | {cells[0]} | {cells[1]} | {ratio} |{extra}")
    print(f"\nwhole command: new ÷ reference = {new['wall_s'] / ref['wall_s']:.2f} "
          f"(target ≤ 0.5); load average at the end: "
          f"{', '.join(f'{x:.2f}' for x in os.getloadavg())}")  # fmt: skip
    if a.json:
        Path(a.json).write_text(json.dumps({**got, "median": {"reference": ref, "new": new}}))


if __name__ == "__main__":
    main()
