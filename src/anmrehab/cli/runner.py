"""What ``reproduce world``, ``reproduce toronto`` and ``compare`` share: the executor options,
a progress bar over a reproduction's runs that leaves a resumable folder on Ctrl-C, and the
summary line they print."""

from __future__ import annotations

import sys
from contextlib import contextmanager

import click
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

WORKERS_HELP = "Local worker processes [default: every core]; 1 runs serially in this process."
SCHEDULER_HELP = 'Send the runs to this Dask scheduler instead (pip install "anmrehab[dask]").'
#: What a worker process imports once: the chain executor and everything it runs.
PRELOAD = ("anmrehab.experiments.framework.chain",)


def executor_options(fn):
    """``--workers W`` and ``--scheduler tcp://HOST:PORT``."""
    fn = click.option("--scheduler", default=None, metavar="tcp://HOST:PORT", help=SCHEDULER_HELP)(
        fn
    )
    return click.option("--workers", type=click.IntRange(min=1), default=None, help=WORKERS_HELP)(
        fn
    )


@contextmanager
def run_progress(console, label: str, *, out, eta: bool = True):
    """A progress bar over a reproduction's runs; yields the ``progress`` callback of
    :func:`anmrehab.experiments.framework.run.run_plan`.

    ``label`` follows the percentage, e.g. ``"of {task.total:,.0f} cycles"``. On Ctrl-C, say
    how many runs are recorded and how to finish, and exit with status 130.
    """
    columns = [
        TextColumn("[bold]runs {task.fields[runs]}"),
        BarColumn(),
        TextColumn("{task.percentage:>3.0f}% " + label + ", elapsed"),
        TimeElapsedColumn(),
    ]
    if eta:
        columns += [TextColumn("left"), TimeRemainingColumn()]
    progress = Progress(*columns, console=console, disable=not console.is_terminal)
    seen = {"bar": None, "done": 0, "total": 0}

    def on_run(done, n_total, units_done, units_total):
        if seen["bar"] is None:
            seen["bar"] = progress.add_task("runs", total=max(units_total, 1), runs="")
        progress.update(seen["bar"], completed=units_done, runs=f"{done}/{n_total}")
        seen["done"], seen["total"] = done, n_total

    try:
        with progress:
            yield on_run
    except KeyboardInterrupt:
        click.echo(
            f"anmrehab: interrupted with {seen['done']}/{seen['total']} runs recorded in {out}; "
            "run the same command again to finish",
            err=True,
        )
        sys.exit(130)


def runs_line(outcome, amount: str, seconds: float, executor) -> str:
    """``N runs (k run now, m already done), <amount>, T s on <executor>``."""
    n = len(outcome.plan.specs)
    return (
        f"{n} runs ({outcome.executed} run now, {n - outcome.executed} already done), "
        f"{amount}, {seconds:.1f} s on {executor.description}"
    )
