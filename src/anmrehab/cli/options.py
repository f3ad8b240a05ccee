"""Options several commands share. Like every options module, it imports click only."""

from __future__ import annotations

import click

from anmrehab.cli.app import load

__all__ = ["executor_options", "force_option", "max_rows_option", "normalised", "out_option"]

WORKERS_HELP = (
    "Local worker processes [default: every core; at most the cores]; 1 runs serially in "
    "this process."
)
SCHEDULER_HELP = (
    'Send the runs to this Dask scheduler instead (pip install "anmrehab[dask]"; see '
    "docs/scaling.md)."
)
FORCE_HELP = (
    "Write into a folder that holds files this command did not write (they are left as they "
    "are); without it such a folder is refused."
)


def executor_options(fn):
    """``--workers W`` and ``--scheduler tcp://HOST:PORT``."""
    fn = click.option("--scheduler", default=None, metavar="tcp://HOST:PORT", help=SCHEDULER_HELP)(
        fn
    )
    return click.option("--workers", type=click.IntRange(min=1), default=None, help=WORKERS_HELP)(
        fn
    )


def max_rows_option(what: str):
    """``--max-rows N``: the row limit of the trajectory files read (``what``: why it matters)."""
    return click.option(
        "--max-rows",
        type=click.IntRange(min=2),
        default=None,
        metavar="N",
        help=f"Refuse trajectory files of more than N rows [default: 20,000, or the variable "
        f"ANMREHAB_MAX_ROWS]; {what}.",
    )


def force_option(fn):
    """``--force``: write into a folder holding other files."""
    return click.option("--force", is_flag=True, help=FORCE_HELP)(fn)


def out_option(help: str, *, required: bool = True):
    """``--out DIR``."""
    return click.option("--out", "out", required=required, metavar="DIR", help=help)


def normalised(target: str):
    """A click callback applying the function ``target`` (``"module:function"``, imported
    when the option is parsed) to the value, or to each value of a multiple option; its
    error becomes a one-line usage error."""

    def callback(ctx, param, value):
        if value is None or value == ():  # nothing given: nothing to import
            return value
        normalise = load(target)
        try:
            if isinstance(value, tuple):
                return tuple(normalise(v) for v in value)
            return None if value is None else normalise(value)
        except ValueError as exc:  # OptionError is a ValueError
            raise click.BadParameter(str(exc), ctx=ctx, param=param) from None

    return callback
