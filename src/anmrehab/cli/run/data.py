"""The Toronto data for the commands that learn on it (``reproduce toronto``, ``plan``)."""

from __future__ import annotations

from rich.markup import escape

from anmrehab.cli.app import notice
from anmrehab.experiments.toronto.data import banner, load_or_synthesize

__all__ = ["toronto_dataset"]


def toronto_dataset(trsp: str | None, console):
    """The TRSP dataset at ``trsp``, or the synthetic stand-in (seed 0, full profile; made
    once, then read from the user's cache); and its provenance and banner."""
    if trsp is None:
        notice(
            "no --trsp: the synthetic stand-in (seed 0, profile full), made once and kept in "
            "the user's cache",
            console,
        )
    ds, info = load_or_synthesize(trsp)
    flag = banner(info)
    if flag:
        notice(f"[bold red]{escape(flag)}[/]", console, markup=True)
    return ds, info, flag
