"""The body of ``anmrehab compare``."""

from __future__ import annotations

import time

import click
from rich.console import Console

from anmrehab.baselines.cmaes import require_cma
from anmrehab.cli.run.progress import PRELOAD, run_progress, runs_line
from anmrehab.experiments.compare import compare as run_compare
from anmrehab.experiments.compare import get_scale
from anmrehab.experiments.compare.reproduce import COMMAND
from anmrehab.folders import check_output
from anmrehab.parallel import make_executor, parse_scheduler


def compare(suite, scale, seeds, data, workers, scheduler, out, no_plot, force) -> None:
    t0 = time.perf_counter()
    sc = get_scale(scale)  # bad options fail at once, before any work
    if scheduler is not None:
        parse_scheduler(scheduler)
    require_cma()
    check_output(out, COMMAND, force=force)
    n_seeds = sc.default_seeds if seeds is None else seeds
    console = Console(stderr=True)
    label = "of {task.total:,.0f} evaluations"
    with (
        make_executor(workers, scheduler, preload=PRELOAD) as ex,
        run_progress(console, label, out=out, eta=False) as on_run,
    ):
        res = run_compare(
            suite, sc, n_seeds, out, ex, data=data, progress=on_run, report=True,
            figures=not no_plot, force=force,
        )  # fmt: skip
    lines = [runs_line(res, f"{res.plan.total:,} evaluations", time.perf_counter() - t0, ex)]
    for sec in res.results:
        for t in sec.tables:
            lines += [f"  {f}" for f in t.findings[:5]]
    lines.append(f"wrote {len(res.written)} files to {out} (compare.md, compare.html)")
    click.echo("\n".join(lines))
