"""The body of ``anmrehab world``."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from rich.table import Table

from anmrehab.arm import movements
from anmrehab.arm.world_files import write_world_dataset
from anmrehab.cli.run.progress import console as make_console


def world(out: str, servo: bool, no_plot: bool, force: bool) -> None:
    start = time.perf_counter()
    res = write_world_dataset(out, servo=servo, plot=not no_plot, force=force)
    dataset, deviation, written = res.dataset, res.deviation, res.written
    table = Table(title=f"Artificial World ({'servo mode' if servo else 'kinematics'})")
    table.add_column("movement", no_wrap=True)
    table.add_column("DOF", justify="right")
    table.add_column("reach (m)", justify="right")
    table.add_column("path (m)", justify="right")
    if deviation is not None:
        table.add_column("servo dev (mm)", justify="right")
    for name, traj in dataset.items():
        p = traj.points
        row = [
            name,
            str(name.count("+") + 1),
            f"{np.linalg.norm(p - p[0], axis=1).max():.3f}",
            f"{np.linalg.norm(np.diff(p, axis=0), axis=1).sum():.3f}",
        ]
        if deviation is not None:
            row.append(f"{1000 * deviation[name]:.2f}")
        table.add_row(*row)
    console = make_console()
    console.print(table)
    n_png = sum(p.suffix == ".png" for p in written)
    n_points = len(next(iter(dataset.values())))
    console.print(
        f"wrote {len(dataset)} CSV ({n_points} points every {movements.DT:g} s) and "
        f"{n_png} PNG to {Path(out)} in {time.perf_counter() - start:.1f} s"
    )
