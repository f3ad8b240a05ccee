"""The body of ``anmrehab reproduce world``.

A module of its own, apart from ``reproduce toronto``'s (:mod:`.reproduce_toronto`): the
Toronto data, the clustering and SciPy's signal tools are not imported for the world tables.
"""

from __future__ import annotations

import time

import click

from anmrehab.cli.run.progress import PRELOAD, findings, run_progress, runs_line, start
from anmrehab.experiments.scales import SCALES
from anmrehab.experiments.world.reproduce import COMMAND as WORLD
from anmrehab.experiments.world.reproduce import reproduce_world
from anmrehab.parallel import make_executor

WORLD_SCALES = SCALES.suite("world")


def world(scale, seeds, workers, scheduler, out, no_plot, force, yes) -> None:
    t0, sc, console = start(WORLD_SCALES.get_scale, scale, scheduler, out, WORLD, force)
    n_seeds = sc.default_seeds if seeds is None else seeds
    label = "of {task.total:,.0f} cycles"
    with (
        make_executor(workers, scheduler, preload=PRELOAD) as ex,
        run_progress(console, label, out=out) as on_run,
    ):
        res = reproduce_world(
            sc, n_seeds, out, ex, on_run, report=True, figures=not no_plot, force=force,
            go_ahead=yes,
        )  # fmt: skip
    amount = f"{res.plan.total:,} cycles"
    lines = [runs_line(res, amount, time.perf_counter() - t0, ex)]
    lines += findings(res, ("table3", "table8"), prefix=False)
    lines.append(f"wrote {len(res.written)} files to {out} (report.md, report.html)")
    click.echo("\n".join(lines))
