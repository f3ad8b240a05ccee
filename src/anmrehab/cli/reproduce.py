"""``anmrehab reproduce world|toronto``: the paper's tables with seeds and a report (options;
the bodies are in :mod:`anmrehab.cli.run.reproduce_world` and
:mod:`anmrehab.cli.run.reproduce_toronto`)."""

from __future__ import annotations

import click

from anmrehab.cli.app import command
from anmrehab.cli.options import executor_options, force_option, out_option, yes_option
from anmrehab.schema.limits import bounds

_OUT = "Run folder: tables, figures, report.md/html, manifest.json and runs/ (resumable)."
_SEEDS = "Seeds 0..K-1 [default: 3; 2 at smoke scale]."


@click.group("reproduce")
def reproduce_group() -> None:
    """Reproduce the paper's tables with many seeds, in parallel, resumably."""


@command("world", run="anmrehab.cli.run.reproduce_world:world", group=reproduce_group)
@click.option(
    "--scale",
    default="quick",
    show_default=True,
    metavar="smoke|quick|paper",
    help="smoke: seconds (tests); quick: a few minutes, shortened cycles; paper: the paper's "
    "cycle counts.",
)
@click.option("--seeds", type=click.IntRange(**bounds("--seeds")), default=None, help=_SEEDS)
@executor_options
@out_option(_OUT)
@click.option("--no-plot", is_flag=True, help="Skip the PNG figures.")
@force_option
@yes_option
def reproduce_world_command():
    """Tables 3-11 (Artificial World) with several seeds; our numbers beside the paper's.

    Writes per table a CSV, a Markdown table and PNG figures, plus report.md, report.html and
    manifest.json, to --out. Every finished run is recorded in DIR/runs/, so the same command
    after an interruption resumes where it stopped; a folder made with other settings is
    refused.
    """


@command("toronto", run="anmrehab.cli.run.reproduce_toronto:toronto", group=reproduce_group)
@click.option(
    "--scale",
    default="quick",
    show_default=True,
    metavar="smoke|quick|paper",
    help="smoke: seconds (tests); quick: a few minutes; paper: 800-cycle runs and the full "
    "stopping rule.",
)
@click.option("--seeds", type=click.IntRange(**bounds("--seeds")), default=None, help=_SEEDS)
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
    help="The learner's fixed bounds: those of each movement and arm, or the whole dataset's. "
    "They are the output range only under the range 'bounds'; with the default range "
    "(around+in: a box around each cluster's inputs and targets) they change no result "
    "(docs/reproduction.md, 'The learner's bounds').",
)
@executor_options
@out_option(_OUT)
@click.option("--no-plot", is_flag=True, help="Skip the PNG figures.")
@force_option
@yes_option
def reproduce_toronto_command():
    """Tables 12-19 and 22-25 (Toronto) with several seeds; our numbers beside the paper's.

    Writes per table a CSV, a Markdown table and PNG figures, plus report.md, report.html and
    manifest.json, to --out. Every finished run is recorded in DIR/runs/, so the same command
    after an interruption resumes where it stopped; a folder made with other settings or other
    data is refused.
    """
