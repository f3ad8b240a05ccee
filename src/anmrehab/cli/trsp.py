"""``anmrehab trsp``: the Toronto Rehab Stroke Pose data (synth, info, cluster, match).

The work is the library's (:mod:`anmrehab.data.trsp`, :mod:`anmrehab.rehab.outputs`); the
commands parse their options and lay out what comes back.
"""

from __future__ import annotations

import time

import click
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from anmrehab.atomic import output_folder
from anmrehab.cli.app import cli
from anmrehab.data.trsp import MOVEMENTS, SIDES, load_dataset, normalise_movement, normalise_side
from anmrehab.data.trsp.inventory import MISSING, dataset_banner, inventory
from anmrehab.data.trsp.synth import write_synthetic
from anmrehab.errors import OptionError
from anmrehab.rehab.outputs import write_clusters, write_match


@cli.group("trsp")
def trsp_group() -> None:
    """The Toronto Rehab Stroke Pose (TRSP) data: inspect, synthesise, cluster, match.

    PATH may be the folder holding data_new/, data_new itself, or a folder of subject
    folders. See docs/trsp.md.
    """


def _trsp_write_guard(out: str):
    """The ``--out`` folder, created if missing (a file there is refused)."""
    return output_folder(out)


def _print_banner(console, banner: str | None) -> None:
    if banner:
        console.print(f"[bold red]{escape(banner)}[/]", soft_wrap=True)


@trsp_group.command("info")
@click.argument("path", metavar="PATH")
@click.option(
    "--strict",
    is_flag=True,
    help="Stop at the first unreadable trial instead of listing it as a warning.",
)
def trsp_info_command(path: str, strict: bool) -> None:
    """Show the subjects × tasks of a TRSP folder: frames per trial, gaps and warnings."""
    inv = inventory(path, strict=strict)
    ds = inv.dataset
    console = Console()
    _print_banner(console, inv.banner)

    def cell(v):
        return "[red]missing[/]" if v is MISSING else v

    main_table = Table(title=f"Normal movements in {ds.root} (frames per trial, 30 Hz)")
    comp_table = Table(title="Healthy participants' simulated compensations (frames per trial)")
    for col in ("subject", "group", "affected"):
        main_table.add_column(col, no_wrap=True)
    comp_table.add_column("subject", no_wrap=True)
    for col in inv.columns:
        main_table.add_column(col, justify="right", no_wrap=True)
        comp_table.add_column(f"LnFwr {col}", justify="right", no_wrap=True)
    for row in inv.normal:
        main_table.add_row(*row[:3], *(cell(v) for v in row[3:]))
    for row in inv.compensations:
        comp_table.add_row(row[0], *(cell(v) for v in row[1:]))
    console.print(main_table)
    if inv.repeated:
        console.print("a+b: the frames of repeated sessions _1 and _2")
    console.print(comp_table)
    if inv.others:
        console.print("other compensations (frames):")
        for subj, trials in inv.others:
            line = f"  {subj}: " + ", ".join(f"{label} {n}" for label, n in trials)
            console.print(line, soft_wrap=True)
    console.print(
        f"{len(ds.subjects())} subjects ({len(ds.subjects('healthy'))} healthy, "
        f"{len(ds.subjects('patient'))} patients), {len(ds)} trials, {inv.n_frames} frames "
        f"({inv.n_frames / 30 / 60:.1f} min at 30 Hz)",
        soft_wrap=True,
    )
    if inv.unusable:
        console.print(
            f"[red]unusable[/] (a subject folder with no readable trial; see the warnings): "
            f"{', '.join(inv.unusable)}",
            soft_wrap=True,
        )
    if inv.gaps:
        console.print(
            "missing: " + "; ".join(f"{s}: {', '.join(g)}" for s, g in inv.gaps.items()),
            soft_wrap=True,
        )
    else:
        console.print("missing: nothing")
    if inv.warnings:
        console.print(f"{len(inv.warnings)} warning(s):")
        for msg in inv.warnings:
            console.print(f"  - {escape(msg)}", soft_wrap=True)
    else:
        console.print("warnings: none")
    if inv.banner:
        console.print("[bold red]SYNTHETIC DATA[/] (see above)")


@trsp_group.command("synth")
@click.option(
    "--out",
    "out",
    required=True,
    metavar="DIR",
    help="Folder to write data_new/, SYNTHETIC.json and demographics.csv into.",
)
@click.option(
    "--seed",
    type=click.IntRange(min=0),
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
    "--force", is_flag=True, help="Replace an existing data_new/ (only one marked synthetic)."
)
def trsp_synth_command(out: str, seed: int, profile: str, force: bool) -> None:
    """Write a synthetic stand-in for the TRSP dataset, in the real layout, marked synthetic."""
    start = time.perf_counter()
    target = write_synthetic(out, seed=seed, profile=profile, force=force)
    ds = load_dataset(target.parent)
    click.echo(
        f"SYNTHETIC DATA written to {target} (seed {seed}, profile {profile}): "
        f"{len(ds.subjects('healthy'))} healthy, {len(ds.subjects('patient'))} patients, "
        f"{len(ds)} trials in {time.perf_counter() - start:.1f} s; it is not real TRSP data "
        f"(see {target.parent / 'SYNTHETIC.json'})"
    )


_TRSP_METRIC = click.Choice(["euclidean", "dtw"])


def _trsp_normalised(normalise):
    """A click callback applying ``normalise`` (to each value of a multiple option); its
    OptionError becomes a one-line usage error. (Choice would print its choices on several
    lines when a required option is missing.)"""

    def callback(ctx, param, value):
        try:
            if isinstance(value, tuple):
                return tuple(normalise(v) for v in value)
            return None if value is None else normalise(value)
        except OptionError as exc:
            raise click.BadParameter(str(exc), ctx=ctx, param=param) from None

    return callback


def _trsp_movement(ctx, param, value):
    return _trsp_normalised(normalise_movement)(ctx, param, value)


def _trsp_side(ctx, param, value):
    return _trsp_normalised(normalise_side)(ctx, param, value)


_movements_option = click.option(
    "--movement",
    "movements",
    multiple=True,
    metavar="Fwr_Bck|Sd2Sd_Bck",
    callback=_trsp_movement,
    help="Only this movement (repeatable; default both).",
)
_sides_option = click.option(
    "--side",
    "sides",
    multiple=True,
    metavar="L|R",
    callback=_trsp_side,
    help="Only this arm (repeatable; default both).",
)


@trsp_group.command("cluster")
@click.argument("path", metavar="PATH")
@click.option("--out", "out", required=True, metavar="DIR", help="Folder for CSV, PNG, Markdown.")
@click.option(
    "--metric",
    type=_TRSP_METRIC,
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
    type=click.IntRange(min=1),
    default=None,
    help="Force this cluster count (default: the best silhouette over 2–5).",
)
@_movements_option
@_sides_option
@click.option("--no-plot", is_flag=True, help="Skip the dendrogram PNGs.")
def trsp_cluster_command(path, out, metric, method, k, movements, sides, no_plot) -> None:
    """Cluster healthy participants' central trajectories per movement and arm (Fig. 12)."""
    ds = load_dataset(path)
    results, written = write_clusters(
        ds, out, metric=metric, method=method, k=k, movements=movements, sides=sides,
        plot=not no_plot,
    )  # fmt: skip
    console = Console()
    _print_banner(console, dataset_banner(ds))
    table = Table(title=f"Healthy clusters ({metric}, {method} linkage)")
    table.add_column("task", no_wrap=True)
    table.add_column("k", justify="right")
    table.add_column("clusters (representative first)")
    for r in results:
        groups = []
        for c, rep in r.representatives.items():
            members = [s for s, lab in zip(r.subjects, r.labels) if lab == c and s != rep]
            groups.append(" ".join([f"{c}: [bold]{rep}[/]", *members]))
        table.add_row(r.task, str(r.k), "; ".join(groups))
    console.print(table)
    console.print(f"wrote {len(written)} files to {out}")


@trsp_group.command("match")
@click.argument("path", metavar="PATH")
@_movements_option
@_sides_option
@click.option(
    "--metric",
    type=_TRSP_METRIC,
    default="euclidean",
    show_default=True,
    help="Flattened Euclidean norm (the paper's Euclidean distance), or DTW.",
)
@click.option("--out", "out", required=True, metavar="DIR", help="Folder for CSV, PNG, Markdown.")
@click.option("--no-plot", is_flag=True, help="Skip the heat-map PNGs.")
def trsp_match_command(path, movements, sides, metric, out, no_plot) -> None:
    """Distances of each patient to each healthy LnFwr movement (Table 20, Fig. 13), for
    every movement and arm (all four matrices unless --movement/--side narrow them)."""
    ds = load_dataset(path)
    tasks = [(m, s) for m in movements or MOVEMENTS for s in sides or SIDES]
    console = Console()
    _print_banner(console, dataset_banner(ds))
    written = []
    for movement, side in tasks:
        r, nearest, files = write_match(ds, movement, side, out, metric=metric, plot=not no_plot)
        written += files
        table = Table(title=f"{r.task}: nearest healthy {r.compensation} movement ({metric})")
        for col in ("patient", "nearest", "distance", "compared"):
            table.add_column(col, justify="right" if col in ("distance", "compared") else "left")
        for _, row in nearest.iterrows():
            has = row["n_compared"] > 0
            table.add_row(
                row["patient"],
                row["nearest"] if has else "[red]no data[/]",
                f"{row['distance']:.3f}" if has else "–",
                str(row["n_compared"]),
            )
        console.print(table)
    console.print(f"wrote {len(written)} files to {out}")
