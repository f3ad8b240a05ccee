"""``anmrehab dtw``: the DTW of two trajectory files."""

from __future__ import annotations

import click

from anmrehab.cli.app import cli
from anmrehab.data.trajectory import read_csv
from anmrehab.metrics import dtw, fastdtw_build


@cli.command("dtw")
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
def dtw_command(a: str, b: str, fast: bool, radius: int | None) -> None:
    """Print the DTW between two trajectory CSVs (x, y, z per axis, summed; Eq. 3).

    Exact DTW by default. With --fast, the paper's FastDTW, an approximation that is never
    below the exact value.
    """
    if radius is not None and not fast:
        raise click.UsageError("--radius applies only with --fast")
    ta, tb = read_csv(a), read_csv(b)
    if not fast:
        click.echo(f"DTW (exact): {dtw(ta, tb):.6f}")
        return
    radius = 1 if radius is None else radius
    value = dtw(ta, tb, fast=True, radius=radius)
    click.echo(f"FastDTW (approximate, radius {radius}): {value:.6f}")
    if fastdtw_build() == "pure-python":
        click.echo(
            "anmrehab: note: fastdtw is the slow pure-Python build, whose values can differ "
            "from the compiled build's; see docs/metrics.md",
            err=True,
        )
