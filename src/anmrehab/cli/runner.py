"""What ``reproduce world``, ``reproduce toronto`` and ``compare`` share: the executor options
and a progress bar over a plan's runs that leaves a resumable folder on Ctrl-C."""

from __future__ import annotations

import sys

import click

WORKERS_HELP = "Local worker processes [default: every core]; 1 runs serially in this process."
SCHEDULER_HELP = 'Send the runs to this Dask scheduler instead (pip install "anmrehab[dask]").'


def executor_options(fn):
    """``--workers W`` and ``--scheduler tcp://HOST:PORT``."""
    fn = click.option("--scheduler", default=None, metavar="tcp://HOST:PORT", help=SCHEDULER_HELP)(
        fn
    )
    return click.option("--workers", type=click.IntRange(min=1), default=None, help=WORKERS_HELP)(
        fn
    )


def run_with_progress(
    plan, executor, run, *, total: int, label: str, out, console, eta: bool = True
):
    """Run ``run(plan, executor, on_run)`` under a progress bar; return ``(records, before)``.

    ``before`` counts the runs already recorded in the folder. ``label`` follows the
    percentage, e.g. ``"of {task.total:,.0f} cycles"``. On Ctrl-C, say how many runs are
    recorded and how to finish, and exit with status 130.
    """
    from rich.progress import (
        BarColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    def n_done():
        return sum(plan.store.path(s).is_file() for s in plan.specs)

    before = n_done()
    columns = [
        TextColumn("[bold]runs {task.fields[runs]}"),
        BarColumn(),
        TextColumn("{task.percentage:>3.0f}% " + label + ", elapsed"),
        TimeElapsedColumn(),
    ]
    if eta:
        columns += [TextColumn("left"), TimeRemainingColumn()]
    progress = Progress(*columns, console=console, disable=not console.is_terminal)
    try:
        with progress:
            bar = progress.add_task("runs", total=max(total, 1), runs=f"{before}/{len(plan.specs)}")

            def on_run(done, n_total, units_done, units_total):
                progress.update(bar, completed=units_done, runs=f"{done}/{n_total}")

            records = run(plan, executor, on_run)
    except KeyboardInterrupt:
        click.echo(
            f"anmrehab: interrupted with {n_done()}/{len(plan.specs)} runs recorded in {out}; "
            "run the same command again to finish",
            err=True,
        )
        sys.exit(130)
    return records, before
