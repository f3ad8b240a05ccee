"""How fast the command line answers: ``--help``, a command's ``--help`` and a one-line error.

Each command runs as a fresh process (what a user types), ``--repeat`` times; the figure is
the median wall time. The reference, timed in the same run, is a bare ``python -c pass``
(the interpreter's own start-up), so the ratio says what anmrehab adds on top of Python.

    python benchmarks/bench_cli.py [--repeat 7]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time

CASES = [
    ("python -c pass (reference)", [sys.executable, "-c", "pass"]),
    ("anmrehab --help", [sys.executable, "-m", "anmrehab.cli", "--help"]),
    ("anmrehab learn --help", [sys.executable, "-m", "anmrehab.cli", "learn", "--help"]),
    (
        "anmrehab reproduce world --help",
        [sys.executable, "-m", "anmrehab.cli", "reproduce", "world", "--help"],
    ),
    ("anmrehab lern (unknown command)", [sys.executable, "-m", "anmrehab.cli", "lern"]),
    (
        "anmrehab learn --scale (bad option)",
        [sys.executable, "-m", "anmrehab.cli", "learn", "--scale", "x"],
    ),
]


def measure(cmd: list[str], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    ref = None
    print("| command | median wall time | ÷ python -c pass |")
    print("|---|---|---|")
    for label, cmd in CASES:
        t = measure(cmd, args.repeat)
        ref = t if ref is None else ref
        print(f"| `{label}` | {t * 1000:.0f} ms | {t / ref:.1f}× |")


if __name__ == "__main__":
    main()
