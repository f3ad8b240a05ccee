"""Progress for long work, on a terminal or in a log, and what the reproductions share.

:class:`Display` is a rich progress bar when stderr is a terminal, and otherwise (a log file,
a pipe, a batch job) one plain line on stderr every :func:`interval` seconds, so that a long
run is never silent. :func:`run_progress` is the display over a reproduction's runs (``reproduce
world``, ``reproduce toronto``, ``compare``): on Ctrl-C or a lost cluster it says how many runs
are recorded and how to finish.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable
from contextlib import contextmanager

import click
from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

from anmrehab.cli.app import fail
from anmrehab.errors import ClusterError
from anmrehab.folders import check_output
from anmrehab.parallel import parse_scheduler

__all__ = ["PRELOAD", "Display", "interval", "run_progress", "runs_line", "start"]

#: What a worker process imports once: the chain executor and everything it runs.
PRELOAD = ("anmrehab.experiments.framework.chain",)
#: Seconds between two progress lines when stderr is not a terminal.
INTERVAL_S = 10.0


def interval() -> float:
    """Seconds between progress lines in a log: ``ANMREHAB_PROGRESS_INTERVAL``, else 10."""
    try:
        return max(0.0, float(os.environ.get("ANMREHAB_PROGRESS_INTERVAL", INTERVAL_S)))
    except ValueError:
        return INTERVAL_S


def _clock(seconds: float) -> str:
    s = int(seconds)
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}"


class Display:
    """One progress display: ``columns`` as a rich bar on a terminal; elsewhere
    ``line(fields)`` printed as ``anmrehab: <line>`` every :func:`interval` seconds.

    ``fields`` hold ``completed`` and ``total`` (None: unknown, no percentage) and whatever
    the columns and the line read.
    """

    def __init__(self, console, columns, line: Callable[[dict], str], **fields):
        self.fields = {"completed": 0, "total": 1, **fields}
        self.terminal = console.is_terminal
        self._line = line
        self._t0 = self._last = time.monotonic()
        self._every = interval()
        self._bar = Progress(*columns, console=console) if self.terminal else None
        self._task = None

    def __enter__(self) -> Display:
        if self._bar is not None:
            self._bar.__enter__()
            extra = {k: v for k, v in self.fields.items() if k not in ("completed", "total")}
            self._task = self._bar.add_task(
                "", total=self.fields["total"], completed=self.fields["completed"], **extra
            )
        return self

    def __exit__(self, *exc):
        if self._bar is not None:
            self._bar.__exit__(*exc)
        return False

    def update(self, **fields) -> None:
        self.fields.update(fields)
        if self._bar is not None:
            self._bar.update(self._task, **fields)
            return
        now = time.monotonic()
        if now - self._last >= self._every:
            self._last = now
            f = self.fields
            share = (
                "" if f["total"] is None else f"{100 * f['completed'] / max(f['total'], 1):.0f}%, "
            )
            click.echo(
                f"anmrehab: {self._line(f)} ({share}{_clock(now - self._t0)} elapsed)", err=True
            )


@contextmanager
def run_progress(console, label: str, *, out, eta: bool = True):
    """A progress display over a reproduction's runs; yields the ``progress`` callback of
    :func:`anmrehab.experiments.framework.run.run_plan`.

    ``label`` follows the percentage, e.g. ``"of {task.total:,.0f} cycles"``. On Ctrl-C, say
    how many runs are recorded and how to finish, and exit with status 130; a cluster lost
    mid-run is one error line that says the same.
    """
    columns = [
        TextColumn("[bold]runs {task.fields[runs]}"),
        BarColumn(),
        TextColumn("{task.percentage:>3.0f}% " + label + ", elapsed"),
        TimeElapsedColumn(),
    ]
    if eta:
        columns += [TextColumn("left"), TimeRemainingColumn()]
    unit = label.rsplit(" ", 1)[-1]
    display = Display(
        console,
        columns,
        lambda f: f"runs {f['runs']}, {f['completed']:,.0f} of {f['total']:,.0f} {unit} done",
        runs="",
    )
    seen = {"done": 0, "total": 0}

    def on_run(done, n_total, units_done, units_total):
        display.update(completed=units_done, total=max(units_total, 1), runs=f"{done}/{n_total}")
        seen["done"], seen["total"] = done, n_total

    def recorded() -> str:
        return f"{seen['done']}/{seen['total']} runs are recorded in {out}"

    try:
        with display:
            yield on_run
    except KeyboardInterrupt:
        click.echo(
            f"anmrehab: interrupted; {recorded()}: run the same command again to finish",
            err=True,
        )
        sys.exit(130)
    except ClusterError as exc:
        if not exc.resumable:
            raise
        fail(f"{exc} ({recorded()})")


def start(get_scale, scale: str, scheduler: str | None, out, command: str, force: bool, inputs=()):
    """What a reproduction checks before any work: the scale, the scheduler's address and the
    output folder (which must not hold the ``inputs``, unless ``force``); returns ``(start
    time, scale, console)``."""
    t0 = time.perf_counter()
    sc = get_scale(scale)
    if scheduler is not None:
        parse_scheduler(scheduler)
    check_output(out, command, force=force, inputs=inputs)
    return t0, sc, Console(stderr=True)


def runs_line(outcome, amount: str, seconds: float, executor) -> str:
    """``N runs (k run now, m already done), <amount>, T s on <executor>``."""
    n = len(outcome.plan.specs)
    return (
        f"{n} runs ({outcome.executed} run now, {n - outcome.executed} already done), "
        f"{amount}, {seconds:.1f} s on {executor.description}"
    )
