"""The body of ``anmrehab compare``."""

from __future__ import annotations

import time

import click

from anmrehab.baselines import REGISTRY
from anmrehab.cli.run.progress import PRELOAD, run_progress, runs_line, start
from anmrehab.experiments.compare.reproduce import COMMAND
from anmrehab.experiments.compare.reproduce import compare as run_compare
from anmrehab.experiments.scales import SCALES
from anmrehab.parallel import make_executor


def compare(suite, scale, seeds, data, workers, scheduler, out, no_plot, force) -> None:
    for record in REGISTRY.values():
        record.require()
    t0, sc, console = start(
        SCALES.suite("compare").get_scale, scale, scheduler, out, COMMAND, force, inputs=[data]
    )
    n_seeds = sc.default_seeds if seeds is None else seeds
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
