"""``anmrehab compare``: the ANM against the baselines at equal evaluations."""

from __future__ import annotations

import time

import click
from rich.console import Console

from anmrehab.cli.app import cli
from anmrehab.cli.runner import PRELOAD, executor_options, run_progress, runs_line
from anmrehab.experiments.compare import compare, get_scale
from anmrehab.parallel import make_executor, parse_scheduler


@cli.command("compare")
@click.option(
    "--suite",
    default="world",
    show_default=True,
    metavar="world|toronto",
    help="world: the 15 Artificial World movements, transfer (Table 8) and progressive "
    "designs; toronto: the TRSP compensatory -> normal pairs (direct and progressive).",
)
@click.option(
    "--scale",
    default="quick",
    show_default=True,
    metavar="smoke|quick|paper",
    help="smoke: seconds (tests); quick: a few minutes on 2 cores; paper: Table 8's budgets.",
)
@click.option(
    "--seeds",
    type=click.IntRange(min=1),
    default=None,
    help="Seeds 0..K-1 [default: 10; 2 at smoke scale].",
)
@click.option(
    "--trsp",
    "--data",
    "data",
    default=None,
    metavar="PATH",
    help="A TRSP folder for --suite toronto [default: the synthetic stand-in].",
)
@executor_options
@click.option(
    "--out",
    "out",
    required=True,
    metavar="DIR",
    help="Run folder: tables, figures, compare.md/html, manifest.json and runs/ (resumable).",
)
@click.option("--no-plot", is_flag=True, help="Skip the PNG figures.")
def compare_command(suite, scale, seeds, data, workers, scheduler, out, no_plot) -> None:
    """The ANM against random search, a plain GA, CMA-ES and bounds, at equal evaluations.

    Writes per table a CSV (and one per seed), a Markdown table and PNG figures, plus
    compare.md, compare.html and manifest.json, to --out. Finished runs are kept in DIR/runs/,
    so the same command after an interruption resumes; a folder made with other settings is
    refused.
    """
    t0 = time.perf_counter()
    sc = get_scale(scale)  # bad options fail at once, before any work
    if scheduler is not None:
        parse_scheduler(scheduler)
    n_seeds = sc.default_seeds if seeds is None else seeds
    console = Console(stderr=True)
    label = "of {task.total:,.0f} evaluations"
    with (
        make_executor(workers, scheduler, preload=PRELOAD) as ex,
        run_progress(console, label, out=out, eta=False) as on_run,
    ):
        res = compare(
            suite, sc, n_seeds, out, ex, data=data, progress=on_run, report=True,
            figures=not no_plot,
        )  # fmt: skip
    lines = [runs_line(res, f"{res.plan.total:,} evaluations", time.perf_counter() - t0, ex)]
    for sec in res.results:
        for t in sec.tables:
            lines += [f"  {f}" for f in t.findings[:5]]
    lines.append(f"wrote {len(res.written)} files to {out} (compare.md, compare.html)")
    click.echo("\n".join(lines))
