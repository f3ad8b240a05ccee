"""The bodies of ``anmrehab reproduce world`` and ``anmrehab reproduce toronto``."""

from __future__ import annotations

import time

import click

from anmrehab.cli.run.data import toronto_dataset
from anmrehab.cli.run.progress import PRELOAD, run_progress, runs_line, start
from anmrehab.experiments.scales import SCALES
from anmrehab.experiments.toronto.data import prepare
from anmrehab.experiments.toronto.reproduce import COMMAND as TORONTO
from anmrehab.experiments.toronto.reproduce import reproduce_toronto
from anmrehab.experiments.world.reproduce import COMMAND as WORLD
from anmrehab.experiments.world.reproduce import reproduce_world
from anmrehab.parallel import make_executor


def _findings(outcome, ids, *, prefix: bool) -> list[str]:
    out = []
    for sec in outcome.results:
        for t in sec.tables:
            if t.id in ids:
                out += [f"  {t.id}: {f}" if prefix else f"  {f}" for f in t.findings[:2]]
    return out


WORLD_SCALES = SCALES.suite("world")
TORONTO_SCALES = SCALES.suite("toronto")


def world(scale, seeds, workers, scheduler, out, no_plot, force) -> None:
    t0, sc, console = start(WORLD_SCALES.get_scale, scale, scheduler, out, WORLD, force)
    n_seeds = sc.default_seeds if seeds is None else seeds
    label = "of {task.total:,.0f} cycles"
    with (
        make_executor(workers, scheduler, preload=PRELOAD) as ex,
        run_progress(console, label, out=out) as on_run,
    ):
        res = reproduce_world(
            sc, n_seeds, out, ex, on_run, report=True, figures=not no_plot, force=force
        )
    amount = f"{res.plan.total:,} cycles"
    lines = [runs_line(res, amount, time.perf_counter() - t0, ex)]
    lines += _findings(res, ("table3", "table8"), prefix=False)
    lines.append(f"wrote {len(res.written)} files to {out} (report.md, report.html)")
    click.echo("\n".join(lines))


def toronto(scale, seeds, trsp, bounds_scope, workers, scheduler, out, no_plot, force) -> None:
    t0, sc, console = start(
        TORONTO_SCALES.get_scale, scale, scheduler, out, TORONTO, force, inputs=[trsp]
    )
    n_seeds = sc.default_seeds if seeds is None else seeds
    ds, info, _ = toronto_dataset(trsp, console)
    data = prepare(ds, info, bounds_scope=bounds_scope)
    label = "of ≤ {task.total:,.0f} cycles"
    with (
        make_executor(workers, scheduler, preload=PRELOAD) as ex,
        run_progress(console, label, out=out) as on_run,
    ):
        res = reproduce_toronto(
            sc, n_seeds, out, ex, data, on_run, report=True, figures=not no_plot, force=force
        )
    amount = f"≤ {res.plan.total:,} cycles"
    lines = [runs_line(res, amount, time.perf_counter() - t0, ex)]
    lines += _findings(res, ("table13", "table22", "table24", "toronto_bounds"), prefix=True)
    lines.append(f"wrote {len(res.written)} files to {out} (report.md, report.html)")
    click.echo("\n".join(lines))
