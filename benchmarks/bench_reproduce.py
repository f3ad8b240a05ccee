"""Reproductions and comparisons at quick scale: this tree against a reference, in one run.

Runs, each as a fresh process into a fresh folder, with ``--workers W``::

    anmrehab reproduce world   --scale S --seeds K
    anmrehab reproduce toronto --scale S --seeds K
    anmrehab compare --suite world --scale S --seeds K

once with the reference's code (``--reference REF``, a git revision, default ``main``: its
``src/`` is extracted with ``git archive`` into ``OUT/ref``) and once with this tree's
(``src/`` copied into ``OUT/new``), alternating which goes first from one repeat to the next,
with ``PYTHONPATH`` pointing at each. Both copies are warmed first (a smoke run of each
command compiles and caches numba's kernels and writes the bytecode), and the synthetic TRSP
stand-in is in this tree's cache (``OUT/cache``) before the timed runs, as it is after a
user's first run. It prints the wall times, their ratios, and, per command, what
``scripts/diff_results.py`` finds between the two output folders (every CSV, Markdown, HTML,
JSON and PNG file, byte for byte; a file that differs only in times, dates or the machine is
counted apart). Then the stand-in made (no cache) against read from the cache, in fresh
processes.

    python benchmarks/bench_reproduce.py --out /tmp/bench_reproduce            # 3 seeds, quick
    python benchmarks/bench_reproduce.py --scale smoke --seeds 1 --out /tmp/b  # a check

``--only world,toronto,compare`` picks commands; ``--repeat N`` runs each pair N times
(the medians are reported); ``--json FILE`` writes every time.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
COMMANDS = {
    "world": ["reproduce", "world"],
    "toronto": ["reproduce", "toronto"],
    "compare": ["compare", "--suite", "world"],
}
STANDIN = (
    "import sys, time; from anmrehab.data.trsp.synth import synthetic_dataset; "
    "t = time.perf_counter(); synthetic_dataset(0, 'full', cache=sys.argv[1] == 'cache'); "
    "print(time.perf_counter() - t)"
)


def _env(src: Path, cache: Path) -> dict:
    env = dict(os.environ, PYTHONPATH=str(src), ANMREHAB_CACHE_DIR=str(cache))
    env.pop("PYTHONDONTWRITEBYTECODE", None)  # both trees keep their bytecode once warm
    return env


def _trees(a, out: Path) -> dict[str, Path]:
    ref, new = out / "ref", out / "new"
    for d in (ref, new):
        shutil.rmtree(d, ignore_errors=True)
        d.mkdir(parents=True)
    archive = subprocess.run(
        ["git", "-C", str(ROOT), "archive", a.reference, "src"], check=True, capture_output=True
    ).stdout
    subprocess.run(["tar", "-x", "-C", str(ref)], input=archive, check=True)
    shutil.copytree(ROOT / "src", new / "src", ignore=shutil.ignore_patterns("__pycache__"))
    return {"ref": ref / "src", "new": new / "src"}


def _run(argv: list[str], env: dict, log: Path) -> float:
    t0 = time.perf_counter()
    with log.open("w") as fh:
        subprocess.run(
            [sys.executable, "-m", "anmrehab.cli", *argv], env=env, check=True, stdout=fh,
            stderr=subprocess.STDOUT, cwd=log.parent,
        )  # fmt: skip
    return time.perf_counter() - t0


def _diff(old: Path, new: Path) -> tuple[bool, str]:
    """Whether every file of ``old`` is in ``new``, byte-identical or differing only in times;
    and the diff script's last lines."""
    res = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "diff_results.py"), str(old), str(new)],
        capture_output=True,
        text=True,
    )
    return res.returncode == 0, res.stdout.strip()


def _median(xs: list[float]) -> float:
    xs = sorted(xs)
    n = len(xs)
    return xs[n // 2] if n % 2 else (xs[n // 2 - 1] + xs[n // 2]) / 2


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reference", default="main", help="git revision to compare against")
    ap.add_argument("--scale", default="quick")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--only", default=",".join(COMMANDS))
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--json", type=Path, default=None)
    a = ap.parse_args()
    out = a.out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    names = [n.strip() for n in a.only.split(",") if n.strip()]
    trees = _trees(a, out)
    cache = out / "cache"
    shutil.rmtree(cache, ignore_errors=True)
    envs = {k: _env(src, cache) for k, src in trees.items()}
    common = ["--workers", str(a.workers)]

    print(f"warming both trees (smoke runs; {', '.join(names)}) ...", flush=True)
    for tree, env in envs.items():
        for name in names:
            argv = [*COMMANDS[name], "--scale", "smoke", "--seeds", "1", *common]
            folder = out / "warm" / f"{name}_{tree}"
            shutil.rmtree(folder, ignore_errors=True)
            folder.mkdir(parents=True)
            _run([*argv, "--out", str(folder / "o")], env, folder / "log.txt")

    times: dict[str, dict[str, list[float]]] = {n: {"ref": [], "new": []} for n in names}
    for rep in range(a.repeat):
        order = ("ref", "new") if rep % 2 == 0 else ("new", "ref")
        for name in names:
            for tree in order:
                folder = out / "runs" / f"{name}_{tree}_{rep}"
                shutil.rmtree(folder, ignore_errors=True)
                folder.mkdir(parents=True)
                argv = [*COMMANDS[name], "--scale", a.scale, "--seeds", str(a.seeds), *common,
                        "--out", str(folder / "o")]  # fmt: skip
                t = _run(argv, envs[tree], folder / "log.txt")
                times[name][tree].append(t)
                print(f"  {name} {tree} (repeat {rep + 1}): {t:.1f} s", flush=True)

    standin = {}
    for mode in ("make", "cache"):
        runs = []
        for _ in range(3):
            res = subprocess.run(
                [sys.executable, "-c", STANDIN, mode], env=envs["new"], check=True,
                capture_output=True, text=True,
            )  # fmt: skip
            runs.append(float(res.stdout.strip()))
        standin[mode] = _median(runs)

    print()
    print(f"{a.scale} scale, {a.seeds} seeds, --workers {a.workers}; reference {a.reference}; "
          f"median of {a.repeat}")  # fmt: skip
    print("| command | reference (s) | this tree (s) | reference ÷ this tree | outputs |")
    print("|---|---:|---:|---:|---|")
    identical = {}
    for name in names:
        ref, new = _median(times[name]["ref"]), _median(times[name]["new"])
        ok, text = _diff(out / "runs" / f"{name}_ref_0" / "o", out / "runs" / f"{name}_new_0" / "o")
        identical[name] = {"identical_but_times": ok, "diff": text}
        last = text.splitlines()[-1] if text else ""
        verdict = "identical (times aside)" if ok else "DIFFER"
        cmd = " ".join(COMMANDS[name])
        print(f"| `{cmd}` | {ref:.1f} | {new:.1f} | **{ref / new:.2f}×** | {verdict}: {last} |")
    print()
    make, kept = standin["make"], standin["cache"]
    print(f"the synthetic stand-in (seed 0, full): made {make:.2f} s, read from the cache "
          f"{kept:.2f} s ({make / kept:.0f}×)")  # fmt: skip
    for name in names:
        if not identical[name]["identical_but_times"]:
            print(f"\n{name}: outputs differ\n{identical[name]['diff']}")
    if a.json:
        a.json.write_text(
            json.dumps({"times": times, "outputs": identical, "standin_s": standin}, indent=2)
        )


if __name__ == "__main__":
    main()
