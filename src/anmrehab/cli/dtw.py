"""``anmrehab dtw``: the DTW of two trajectory files (options; the body is
:mod:`anmrehab.cli.run.dtw`)."""

from __future__ import annotations

import click

from anmrehab.cli.app import command


@command("dtw", run="anmrehab.cli.run.dtw:dtw")
@click.argument("a", metavar="A.csv", type=click.Path(dir_okay=True, path_type=str))
@click.argument("b", metavar="B.csv", type=click.Path(dir_okay=True, path_type=str))
@click.option(
    "--fast",
    is_flag=True,
    help="Use the paper's FastDTW (approximate; needs the fastdtw extra) instead of exact DTW.",
)
@click.option(
    "--radius",
    type=click.IntRange(min=1),
    default=None,
    help="FastDTW radius (integer >= 1, default 1); only with --fast.",
)
@click.option(
    "--max-rows",
    type=click.IntRange(min=2),
    default=None,
    metavar="N",
    help="Refuse files of more than N rows [default: 20,000, or the variable "
    "ANMREHAB_MAX_ROWS]; exact DTW takes time N × M.",
)
def dtw_command():
    """Print the DTW between two trajectory CSVs (x, y, z per axis, summed; Eq. 3).

    Exact DTW by default. With --fast, the paper's FastDTW, an approximation that is never
    below the exact value.
    """
