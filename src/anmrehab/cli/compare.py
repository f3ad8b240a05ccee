"""``anmrehab compare``: the ANM against the baselines at equal evaluations (options; the
body is :mod:`anmrehab.cli.run.compare`)."""

from __future__ import annotations

import click

from anmrehab.cli.app import command
from anmrehab.cli.options import executor_options, force_option, out_option, yes_option
from anmrehab.schema.limits import bounds


@command("compare", run="anmrehab.cli.run.compare:compare")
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
    type=click.IntRange(**bounds("--seeds")),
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
@out_option("Run folder: tables, figures, compare.md/html, manifest.json and runs/ (resumable).")
@click.option("--no-plot", is_flag=True, help="Skip the PNG figures.")
@force_option
@yes_option
def compare_command():
    """The ANM against random search, a plain GA, CMA-ES and bounds, at equal evaluations.

    Writes per table a CSV (and one per seed), a Markdown table and PNG figures, plus
    compare.md, compare.html and manifest.json, to --out. Finished runs are kept in DIR/runs/,
    so the same command after an interruption resumes; a folder made with other settings is
    refused.
    """
