"""``anmrehab reproduce world|toronto``: the paper's tables with seeds and a report."""

from __future__ import annotations

import time

import click
from rich.console import Console

from anmrehab.cli.app import cli
from anmrehab.cli.plan import _toronto_dataset
from anmrehab.cli.runner import PRELOAD, executor_options, run_progress, runs_line
from anmrehab.experiments.reproduce import reproduce_world
from anmrehab.experiments.scales import get_scale as get_world_scale
from anmrehab.experiments.toronto import get_scale as get_toronto_scale
from anmrehab.experiments.toronto import prepare, reproduce_toronto
from anmrehab.parallel import make_executor, parse_scheduler


@cli.group("reproduce")
def reproduce_group() -> None:
    """Reproduce the paper's tables with many seeds, in parallel, resumably."""


def _findings(outcome, ids, *, prefix: bool) -> list[str]:
    out = []
    for sec in outcome.results:
        for t in sec.tables:
            if t.id in ids:
                out += [f"  {t.id}: {f}" if prefix else f"  {f}" for f in t.findings[:2]]
    return out


@reproduce_group.command("world")
@click.option(
    "--scale",
    default="quick",
    show_default=True,
    metavar="smoke|quick|paper",
    help="smoke: seconds (tests); quick: a few minutes, shortened cycles; paper: the paper's "
    "cycle counts.",
)
@click.option(
    "--seeds",
    type=click.IntRange(min=1),
    default=None,
    help="Seeds 0..K-1 [default: 3; 2 at smoke scale].",
)
@executor_options
@click.option(
    "--out",
    "out",
    required=True,
    metavar="DIR",
    help="Run folder: tables, figures, report.md/html, manifest.json and runs/ (resumable).",
)
@click.option("--no-plot", is_flag=True, help="Skip the PNG figures.")
def reproduce_world_command(scale, seeds, workers, scheduler, out, no_plot) -> None:
    """Tables 3-11 (Artificial World) with several seeds; our numbers beside the paper's.

    Writes per table a CSV, a Markdown table and PNG figures, plus report.md, report.html and
    manifest.json, to --out. Every finished run is recorded in DIR/runs/, so the same command
    after an interruption resumes where it stopped; a folder made with other settings is
    refused.
    """
    t0 = time.perf_counter()
    sc = get_world_scale(scale)  # bad options fail at once, before any work
    if scheduler is not None:
        parse_scheduler(scheduler)
    n_seeds = sc.default_seeds if seeds is None else seeds
    console = Console(stderr=True)
    label = "of {task.total:,.0f} cycles"
    with (
        make_executor(workers, scheduler, preload=PRELOAD) as ex,
        run_progress(console, label, out=out) as on_run,
    ):
        res = reproduce_world(sc, n_seeds, out, ex, on_run, report=True, figures=not no_plot)
    amount = f"{res.plan.total:,} cycles"
    lines = [runs_line(res, amount, time.perf_counter() - t0, ex)]
    lines += _findings(res, ("table3", "table8"), prefix=False)
    lines.append(f"wrote {len(res.written)} files to {out} (report.md, report.html)")
    click.echo("\n".join(lines))


@reproduce_group.command("toronto")
@click.option(
    "--scale",
    default="quick",
    show_default=True,
    metavar="smoke|quick|paper",
    help="smoke: seconds (tests); quick: a few minutes; paper: 800-cycle runs and the full "
    "stopping rule.",
)
@click.option(
    "--seeds",
    type=click.IntRange(min=1),
    default=None,
    help="Seeds 0..K-1 [default: 3; 2 at smoke scale].",
)
@click.option(
    "--trsp",
    default=None,
    metavar="PATH",
    help="TRSP dataset folder; without it the synthetic stand-in is generated (labelled "
    "SYNTHETIC DATA everywhere).",
)
@click.option(
    "--bounds",
    "bounds_scope",
    type=click.Choice(["movement_side", "dataset"]),
    default="movement_side",
    show_default=True,
    help="The learner's fixed bounds: those of each movement and arm, or the whole dataset's.",
)
@executor_options
@click.option(
    "--out",
    "out",
    required=True,
    metavar="DIR",
    help="Run folder: tables, figures, report.md/html, manifest.json and runs/ (resumable).",
)
@click.option("--no-plot", is_flag=True, help="Skip the PNG figures.")
def reproduce_toronto_command(
    scale, seeds, trsp, bounds_scope, workers, scheduler, out, no_plot
) -> None:
    """Tables 12-19 and 22-25 (Toronto) with several seeds; our numbers beside the paper's.

    Writes per table a CSV, a Markdown table and PNG figures, plus report.md, report.html and
    manifest.json, to --out. Every finished run is recorded in DIR/runs/, so the same command
    after an interruption resumes where it stopped; a folder made with other settings or other
    data is refused.
    """
    t0 = time.perf_counter()
    sc = get_toronto_scale(scale)  # bad options fail at once, before any work
    if scheduler is not None:
        parse_scheduler(scheduler)
    n_seeds = sc.default_seeds if seeds is None else seeds
    console = Console(stderr=True)
    ds, info, _ = _toronto_dataset(trsp, console)
    data = prepare(ds, info, bounds_scope=bounds_scope)
    label = "of ≤ {task.total:,.0f} cycles"
    with (
        make_executor(workers, scheduler, preload=PRELOAD) as ex,
        run_progress(console, label, out=out) as on_run,
    ):
        res = reproduce_toronto(
            sc, n_seeds, out, ex, data, on_run, report=True, figures=not no_plot
        )
    amount = f"≤ {res.plan.total:,} cycles"
    lines = [runs_line(res, amount, time.perf_counter() - t0, ex)]
    lines += _findings(res, ("table13", "table22", "table24", "toronto_bounds"), prefix=True)
    lines.append(f"wrote {len(res.written)} files to {out} (report.md, report.html)")
    click.echo("\n".join(lines))
