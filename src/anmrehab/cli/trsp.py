"""``anmrehab trsp``: the Toronto Rehab Stroke Pose data (synth, info, cluster, match).

Options here; the bodies are in :mod:`anmrehab.cli.run.trsp`, and the work is the library's
(:mod:`anmrehab.data.trsp`, :mod:`anmrehab.rehab.outputs`).
"""

from __future__ import annotations

import click

from anmrehab.cli.app import command
from anmrehab.cli.options import force_option, normalised, out_option
from anmrehab.schema.limits import bounds

_RUN = "anmrehab.cli.run.trsp"
_METRIC = click.Choice(["euclidean", "dtw"])
#: Option callbacks: the canonical movement and side names (or a one-line usage error).
MOVEMENT = normalised("anmrehab.data.trsp.names:normalise_movement")
SIDE = normalised("anmrehab.data.trsp.names:normalise_side")
#: --movement / --side of cluster and match: repeatable, every movement and arm by default.
MOVEMENTS_OPTION = click.option(
    "--movement",
    "movements",
    multiple=True,
    metavar="Fwr_Bck|Sd2Sd_Bck",
    callback=MOVEMENT,
    help="Only this movement (repeatable; default both).",
)
SIDES_OPTION = click.option(
    "--side",
    "sides",
    multiple=True,
    metavar="L|R",
    callback=SIDE,
    help="Only this arm (repeatable; default both).",
)


@click.group("trsp")
def trsp_group() -> None:
    """The Toronto Rehab Stroke Pose (TRSP) data: inspect, synthesise, cluster, match.

    PATH may be the folder holding data_new/, data_new itself, or a folder of subject
    folders. See docs/trsp.md.
    """


@command("info", run=f"{_RUN}:info", group=trsp_group)
@click.argument("path", metavar="PATH")
@click.option(
    "--strict",
    is_flag=True,
    help="Stop at the first unreadable trial instead of listing it as a warning.",
)
def trsp_info_command():
    """Show the subjects × tasks of a TRSP folder: frames per trial, gaps and warnings."""


@command("synth", run=f"{_RUN}:synth", group=trsp_group)
@out_option("Folder to write data_new/, SYNTHETIC.json and demographics.csv into.")
@click.option(
    "--seed",
    type=click.IntRange(**bounds("--seed")),
    default=0,
    show_default=True,
    help="Seed of everything drawn; the same seed writes byte-identical files.",
)
@click.option(
    "--profile",
    type=click.Choice(["tiny", "full"]),
    default="full",
    show_default=True,
    help="tiny: H01–H04, P01, P04 with short trials (tests); full: the whole cohort.",
)
@click.option(
    "--force",
    is_flag=True,
    help="Replace an existing data_new/ (only one marked synthetic), and write into a folder "
    "that holds other files (they are left as they are).",
)
def trsp_synth_command():
    """Write a synthetic stand-in for the TRSP dataset, in the real layout, marked synthetic."""


@command("cluster", run=f"{_RUN}:cluster", group=trsp_group)
@click.argument("path", metavar="PATH")
@out_option("Folder for CSV, PNG, Markdown.")
@click.option(
    "--metric",
    type=_METRIC,
    default="euclidean",
    show_default=True,
    help="Distance of two central trajectories: flattened Euclidean norm, or DTW.",
)
@click.option(
    "--linkage",
    "method",
    default="average",
    show_default=True,
    type=click.Choice(["average", "complete", "single", "ward"]),
    help="Hierarchical linkage (ward only with euclidean).",
)
@click.option(
    "--k",
    "k",
    type=click.IntRange(**bounds("--k")),
    default=None,
    help="Force this cluster count (default: the best silhouette over 2–5).",
)
@MOVEMENTS_OPTION
@SIDES_OPTION
@click.option("--no-plot", is_flag=True, help="Skip the dendrogram PNGs.")
@force_option
def trsp_cluster_command():
    """Cluster healthy participants' central trajectories per movement and arm (Fig. 12)."""


@command("match", run=f"{_RUN}:match", group=trsp_group)
@click.argument("path", metavar="PATH")
@MOVEMENTS_OPTION
@SIDES_OPTION
@click.option(
    "--metric",
    type=_METRIC,
    default="euclidean",
    show_default=True,
    help="Flattened Euclidean norm (the paper's Euclidean distance), or DTW.",
)
@out_option("Folder for CSV, PNG, Markdown.")
@click.option("--no-plot", is_flag=True, help="Skip the heat-map PNGs.")
@force_option
def trsp_match_command():
    """Distances of each patient to each healthy LnFwr movement (Table 20, Fig. 13), for
    every movement and arm (all four matrices unless --movement/--side narrow them)."""
