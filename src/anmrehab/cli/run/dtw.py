"""The body of ``anmrehab dtw``."""

from __future__ import annotations

import click

from anmrehab.data.trajectory import read_csv
from anmrehab.metrics import dtw as dtw_distance
from anmrehab.metrics import fastdtw_build


def dtw(a: str, b: str, fast: bool, radius: int | None, max_rows: int | None) -> None:
    if radius is not None and not fast:
        raise click.UsageError("--radius applies only with --fast")
    ta, tb = read_csv(a, max_rows=max_rows), read_csv(b, max_rows=max_rows)
    if not fast:
        click.echo(f"DTW (exact): {dtw_distance(ta, tb):.6f}")
        return
    radius = 1 if radius is None else radius
    value = dtw_distance(ta, tb, fast=True, radius=radius)
    click.echo(f"FastDTW (approximate, radius {radius}): {value:.6f}")
    if fastdtw_build() == "pure-python":
        click.echo(
            "anmrehab: note: fastdtw is the slow pure-Python build, whose values can differ "
            "from the compiled build's; see docs/metrics.md",
            err=True,
        )
