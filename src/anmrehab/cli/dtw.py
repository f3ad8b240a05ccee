"""``anmrehab dtw``: the DTW of two trajectory files (options; the body is
:mod:`anmrehab.cli.run.dtw`)."""

from __future__ import annotations

import click

from anmrehab.cli.app import command
from anmrehab.cli.options import max_rows_option
from anmrehab.schema.limits import bounds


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
    type=click.IntRange(**bounds("--radius")),
    default=None,
    help="FastDTW radius (integer >= 1, default 1); only with --fast.",
)
@max_rows_option("exact DTW takes time N × M")
def dtw_command():
    """Print the DTW between two trajectory CSVs (x, y, z per axis, summed; Eq. 3).

    Exact DTW by default. With --fast, the paper's FastDTW, an approximation that is never
    below the exact value.
    """
