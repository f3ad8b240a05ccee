"""The Toronto data for the commands that learn on it (``reproduce toronto``, ``plan``)."""

from __future__ import annotations

from rich.markup import escape

from anmrehab.experiments.toronto.data import banner, load_or_synthesize

__all__ = ["toronto_dataset"]


def toronto_dataset(trsp: str | None, console):
    """The TRSP dataset at ``trsp``, or the synthetic stand-in (seed 0, full profile) made in a
    temporary folder; and its provenance and banner."""
    if trsp is None:
        console.print(
            "no --trsp: generating the synthetic stand-in (seed 0, profile full) in a temporary "
            "folder"
        )
    ds, info = load_or_synthesize(trsp)
    flag = banner(info)
    if flag:
        console.print(f"[bold red]{escape(flag)}[/]", soft_wrap=True)
    return ds, info, flag
