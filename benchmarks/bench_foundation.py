"""The foundation's speed, in one run and as ratios: DTW and forward kinematics.

- DTW (exact, ours) against compiled fastdtw (radius 1; approximate) and dtaidistance, on
  50-point 3-D pairs and on one target against 1,000 candidates;
- forward kinematics (ours, numba) against a Python loop over MuJoCo's ``mj_kinematics``, on
  100,000 configurations.

Targets: DTW ≥ 5× faster than compiled fastdtw and ≥ 3× faster than dtaidistance at 50 points;
forward kinematics ≥ 3× faster than the MuJoCo loop.

Usage: python benchmarks/bench_foundation.py [--repeats 5] [--n-fk 100000] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

from bench_dtw_parts import measure_dtw
from bench_fk_parts import measure_fk


def main() -> None:
    ap = argparse.ArgumentParser(description="DTW and kinematics speed")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--n-fk", type=int, default=100_000)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    d = measure_dtw(args.repeats)
    f = measure_fk(args.n_fk, args.repeats)
    r = d["ratios"]
    print(
        f"machine: {platform.platform()}, Python {platform.python_version()}, "
        f"fastdtw build: {d['info']['fastdtw_build']}"
    )
    print("DTW, 50-point 3-D pairs, time per pair:")
    for k, v in d["pair_s"].items():
        print(f"  {k:<24} {v * 1e6:9.2f} µs" if v is not None else f"  {k:<24} n/a")
    print(
        f"  → ours (dtw3) is {r['fastdtw_over_dtw3']:.1f}× faster than compiled fastdtw and "
        f"{r['dtaidistance_over_dtw3']:.1f}× faster than dtaidistance "
        f"(with input checks, dtw: {r['fastdtw_over_dtw']:.1f}× and "
        f"{r['dtaidistance_over_dtw']:.1f}×)"
    )
    print("DTW, one target against 1,000 candidates:")
    for k, v in d["many_s"].items():
        print(f"  {k:<28} {v * 1e3:9.2f} ms" if v is not None else f"  {k:<28} n/a")
    print(
        f"  → dtw_many is {r['loop_fastdtw_over_dtw_many']:.1f}× faster than a fastdtw loop "
        f"and {r['dtaidistance_block_over_dtw_many']:.1f}× faster than dtaidistance's "
        f"distance_matrix_fast"
    )
    print(f"Forward kinematics, {f['n']:,} configurations:")
    for k, v in f["total_s"].items():
        print(f"  {k:<24} {v * 1e3:9.2f} ms")
    for k, v in f["ratio"].items():
        print(f"  → {k}: {v:.1f}×")
    if args.json:
        Path(args.json).write_text(json.dumps({"dtw": d, "fk": f}, indent=2, default=str))


if __name__ == "__main__":
    main()
