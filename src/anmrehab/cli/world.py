"""``anmrehab world``: the Artificial World dataset (options; the body is
:mod:`anmrehab.cli.run.world`)."""

from __future__ import annotations

import click

from anmrehab.cli.app import command
from anmrehab.cli.options import force_option, out_option


@command("world", run="anmrehab.cli.run.world:world")
@out_option("Folder to write (created if missing; files of the same name are replaced).")
@click.option(
    "--servo",
    is_flag=True,
    help="Record the fingertip through MuJoCo servo mode (position actuators) "
    "instead of the kinematics.",
)
@click.option("--no-plot", is_flag=True, help="Skip the PNG figures.")
@force_option
def world_command():
    """Write the Artificial World dataset: the 15 movement combinations, as CSV and figures.

    Each CSV (t,x,y,z: 50 fingertip points every 0.3 s) is named after its movements, e.g.
    shrug+swing.csv. world_paths.png shows the fingertip paths with the arm at rest, and
    world_angles.png the preset motor angle profiles.
    """
