"""The Artificial World reproduction on a local process pool and on a local Dask cluster.

Runs ``anmrehab reproduce world --scale S --seeds K --no-plot`` twice, each as a fresh
process into a fresh folder: with ``--workers W``, then with ``--scheduler`` on a Dask cluster
started here (one scheduler and W single-threaded workers, each a process of its own, as on a
cluster of machines). Prints the wall times and checks that every table (CSV) is
byte-identical between the two.

    python benchmarks/bench_scaling.py --scale paper --seeds 10 --workers 2 --out /tmp/scaling

``--local DIR`` reuses a finished ``--workers`` run of the same scale and seeds (its wall time is
read from its ``manifest.json``) and runs only the Dask side.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import distributed  # the dask extra (pip install "anmrehab[dask]")

SINGLE_THREAD = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


def _reproduce(args, out: Path, *executor: str) -> float:
    cmd = [sys.executable, "-m", "anmrehab.cli", "reproduce", "world", "--scale", args.scale,
           "--seeds", str(args.seeds), "--no-plot", *executor, "--out", str(out)]  # fmt: skip
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def _start(argv, log: Path) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", *argv],
        stdout=subprocess.DEVNULL,
        stderr=log.open("wb"),
        env={**os.environ, **SINGLE_THREAD},
        start_new_session=True,
    )


def _cluster(tmp: Path, workers: int):
    """A scheduler and ``workers`` single-threaded workers; (address, processes)."""
    file = tmp / "scheduler.json"
    procs = [
        _start(
            ["distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", "0",
             "--no-dashboard", "--scheduler-file", str(file)],
            tmp / "scheduler.log",
        )
    ]  # fmt: skip
    while not file.is_file() or not file.read_text().strip():
        time.sleep(0.1)
    address = json.loads(file.read_text())["address"]
    for i in range(workers):
        procs.append(
            _start(
                ["distributed.cli.dask_worker", address, "--nthreads", "1", "--no-dashboard"],
                tmp / f"worker{i}.log",
            )
        )
    with distributed.Client(address, timeout="30s", set_as_default=False) as client:
        client.wait_for_workers(workers, timeout=120)
    return address, procs


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scale", default="paper")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", type=Path, required=True, help="a folder for both runs (replaced)")
    ap.add_argument("--local", type=Path, default=None, help="a finished --workers run to reuse")
    args = ap.parse_args()
    if args.out.exists():
        shutil.rmtree(args.out)
    args.out.mkdir(parents=True)
    if args.local is not None:
        manifest = json.loads((args.local / "manifest.json").read_text())
        seeds = manifest["settings"]["seeds"]
        if manifest["settings"]["scale"]["name"] != args.scale or len(seeds) != args.seeds:
            sys.exit(f"--local {args.local}: not --scale {args.scale} with {args.seeds} seeds")
        shutil.copytree(args.local, args.out / "workers")
        local = float(manifest["wall_time_s"])
    else:
        local = _reproduce(args, args.out / "workers", "--workers", str(args.workers))
    address, procs = _cluster(args.out, args.workers)
    try:
        dask = _reproduce(args, args.out / "dask", "--scheduler", address)
    finally:
        for p in procs:
            os.killpg(p.pid, signal.SIGTERM)
            p.wait(timeout=30)
    tables = sorted(p.name for p in (args.out / "workers").glob("*.csv"))
    differ = [
        n for n in tables
        if (args.out / "workers" / n).read_bytes() != (args.out / "dask" / n).read_bytes()
    ]  # fmt: skip
    runs = json.loads((args.out / "workers" / "manifest.json").read_text())["runs_total"]
    print(f"reproduce world --scale {args.scale} --seeds {args.seeds}: {runs} runs\n")
    print("| executor | wall time |")
    print("|---|---:|")
    print(f"| `--workers {args.workers}` (a local process pool) | {local:,.1f} s |")
    print(f"| `--scheduler` (a local Dask cluster, {args.workers} workers) | {dask:,.1f} s |")
    same = "all identical" if not differ else f"{len(differ)} differ: {', '.join(differ)}"
    print(f"\n{len(tables)} tables (CSV) compared byte for byte: {same}")
    sys.exit(1 if differ else 0)


if __name__ == "__main__":
    main()
