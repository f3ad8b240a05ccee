"""``anmrehab trsp``: the Toronto Rehab Stroke Pose data (synth, info, cluster, match)."""

from __future__ import annotations

import warnings

import click

from anmrehab import __version__
from anmrehab.cli.app import cli


@cli.group("trsp")
def trsp_group() -> None:
    """The Toronto Rehab Stroke Pose (TRSP) data: inspect, synthesise, cluster, match.

    PATH may be the folder holding data_new/, data_new itself, or a folder of subject
    folders. See docs/trsp.md.
    """


def _trsp_load(path: str, *, strict: bool = True):
    from anmrehab.data.trsp import load_dataset

    return load_dataset(path, strict=strict)


def _trsp_banner(dataset) -> str | None:
    """One plain line saying the data is synthetic, or None for real data."""
    if not dataset.synthetic:
        return None
    info = dataset.synthetic_info or {}
    bits = [f"{k} {info[k]}" for k in ("seed", "profile", "generator_version") if k in info]
    made = f" ({', '.join(bits)})" if bits else ""
    return (
        f"SYNTHETIC DATA: {dataset.root} is a synthetic stand-in made by "
        f"'anmrehab trsp synth'{made}, not the real TRSP recordings; results from it say "
        f"nothing about real people"
    )


def _trsp_provenance(dataset, **extra) -> dict:
    return {
        "source": str(dataset.root),
        "synthetic": bool(dataset.synthetic),
        "synthetic_info": dataset.synthetic_info if dataset.synthetic else None,
        "anmrehab_version": __version__,
        **extra,
    }


def _trsp_csv(frame, path, banner: str | None, **kwargs):
    """Write a DataFrame as CSV; synthetic data gets a first '# SYNTHETIC DATA' line."""
    from anmrehab.atomic import atomic_write_text

    head = f"# {banner}\n" if banner else ""
    return atomic_write_text(path, head + frame.to_csv(lineterminator="\n", **kwargs))


def _trsp_markdown(frame, *, index: bool = True, floatfmt: str = ".3f") -> str:
    cols = ([frame.index.name or ""] if index else []) + [str(c) for c in frame.columns]
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for idx, row in frame.iterrows():
        cells = [str(idx)] if index else []
        for v in row:
            if isinstance(v, float):
                cells.append("–" if v != v else format(v, floatfmt))
            else:
                cells.append("–" if v is None else str(v))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def _trsp_write_guard(out: str):
    from pathlib import Path

    from anmrehab.errors import OptionError

    folder = Path(out)
    if folder.exists() and not folder.is_dir():
        raise OptionError(
            f"--out {out}: is a file, not a folder; give a folder path (it is created if missing)"
        )
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OptionError(f"--out {out}: cannot create it ({exc.strerror or exc})") from None
    return folder


@trsp_group.command("info")
@click.argument("path", metavar="PATH")
@click.option(
    "--strict",
    is_flag=True,
    help="Stop at the first unreadable trial instead of listing it as a warning.",
)
def trsp_info_command(path: str, strict: bool) -> None:
    """Show the subjects × tasks of a TRSP folder: frames per trial, gaps and warnings."""
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    from anmrehab.data.trsp import AFFECTED_SIDE, COMPENSATIONS, MOVEMENTS, SIDES

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ds = _trsp_load(path, strict=strict)
    console = Console()
    banner = _trsp_banner(ds)
    if banner:
        console.print(f"[bold red]{escape(banner)}[/]", soft_wrap=True)
    normal = [(m, s) for m in MOVEMENTS for s in SIDES]
    short = {"Fwr_Bck": "Fwr", "Sd2Sd_Bck": "Sd2Sd"}

    def cell(trials, m, s, comp, expected):
        found = [t for t in trials if (t.movement, t.side, t.compensation) == (m, s, comp)]
        if found:
            found.sort(key=lambda t: t.repeat or 0)
            return "+".join(str(t.n_frames) for t in found)
        return "[red]missing[/]" if expected else ""

    main_table = Table(title=f"Normal movements in {ds.root} (frames per trial, 30 Hz)")
    comp_table = Table(title="Healthy participants' simulated compensations (frames per trial)")
    for col in ("subject", "group", "affected"):
        main_table.add_column(col, no_wrap=True)
    comp_table.add_column("subject", no_wrap=True)
    for m, s in normal:
        main_table.add_column(f"{short[m]} {s}", justify="right", no_wrap=True)
        comp_table.add_column(f"LnFwr {short[m]} {s}", justify="right", no_wrap=True)
    repeated = False
    other_lines = []
    for subj in ds.subjects():
        trials = ds.find(subject=subj)
        group = trials[0].group
        repeated = repeated or any(t.repeat for t in trials)
        affected = AFFECTED_SIDE.get(subj, "?") if group == "patient" else ""
        main_table.add_row(
            subj, group, affected, *(cell(trials, m, s, None, True) for m, s in normal)
        )
        others = [t for t in trials if t.compensation not in (None, "LnFwr")]
        others.sort(key=lambda t: (COMPENSATIONS.index(t.compensation), t.movement, t.side))
        if group == "healthy" or any(t.compensation for t in trials):
            comp_table.add_row(
                subj, *(cell(trials, m, s, "LnFwr", group == "healthy") for m, s in normal)
            )
        if others:
            other_lines.append(
                f"  {subj}: " + ", ".join(f"{t.task.label} {t.n_frames}" for t in others)
            )
    console.print(main_table)
    if repeated:
        console.print("a+b: the frames of repeated sessions _1 and _2")
    console.print(comp_table)
    if other_lines:
        console.print("other compensations (frames):")
        for line in other_lines:
            console.print(line, soft_wrap=True)
    n_frames = sum(t.n_frames for t in ds.trials)
    console.print(
        f"{len(ds.subjects())} subjects ({len(ds.subjects('healthy'))} healthy, "
        f"{len(ds.subjects('patient'))} patients), {len(ds)} trials, {n_frames} frames "
        f"({n_frames / 30 / 60:.1f} min at 30 Hz)",
        soft_wrap=True,
    )
    from anmrehab.data.trsp.loader import locate
    from anmrehab.data.trsp.names import parse_subject

    subjects_dir, _ = locate(path)
    on_disk = {
        p.code
        for d in subjects_dir.iterdir()
        if d.is_dir() and (p := parse_subject(d.name)) is not None
    }
    unusable = sorted(on_disk - set(ds.subjects()))
    if unusable:
        console.print(
            f"[red]unusable[/] (a subject folder with no readable trial; see the warnings): "
            f"{', '.join(unusable)}",
            soft_wrap=True,
        )
    gaps = {s: g for s, g in ds.missing().items() if g}
    if gaps:
        console.print(
            "missing: " + "; ".join(f"{s}: {', '.join(g)}" for s, g in gaps.items()),
            soft_wrap=True,
        )
    else:
        console.print("missing: nothing")
    messages = list(ds.warnings) + [
        str(w.message) for w in caught if str(w.message) not in ds.warnings
    ]
    if messages:
        console.print(f"{len(messages)} warning(s):")
        for msg in messages:
            console.print(f"  - {escape(msg)}", soft_wrap=True)
    else:
        console.print("warnings: none")
    if banner:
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
    import time

    from anmrehab.data.trsp import load_dataset
    from anmrehab.data.trsp.synth import write_synthetic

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
        from anmrehab.errors import OptionError

        try:
            if isinstance(value, tuple):
                return tuple(normalise(v) for v in value)
            return None if value is None else normalise(value)
        except OptionError as exc:
            raise click.BadParameter(str(exc), ctx=ctx, param=param) from None

    return callback


def _trsp_movement(ctx, param, value):
    from anmrehab.data.trsp import normalise_movement

    return _trsp_normalised(normalise_movement)(ctx, param, value)


def _trsp_side(ctx, param, value):
    from anmrehab.data.trsp import normalise_side

    return _trsp_normalised(normalise_side)(ctx, param, value)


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
@click.option(
    "--movement",
    "movements",
    multiple=True,
    metavar="Fwr_Bck|Sd2Sd_Bck",
    callback=_trsp_movement,
    help="Only this movement (repeatable; default both).",
)
@click.option(
    "--side",
    "sides",
    multiple=True,
    metavar="L|R",
    callback=_trsp_side,
    help="Only this arm (repeatable; default both).",
)
@click.option("--no-plot", is_flag=True, help="Skip the dendrogram PNGs.")
def trsp_cluster_command(path, out, metric, method, k, movements, sides, no_plot) -> None:
    """Cluster healthy participants' central trajectories per movement and arm (Fig. 12)."""
    import pandas as pd
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    from anmrehab.atomic import atomic_write_json, atomic_write_text
    from anmrehab.data.trsp import MOVEMENTS, SIDES, normalise_movement, normalise_side
    from anmrehab.rehab import cluster_movement, plot_dendrogram

    ds = _trsp_load(path)
    folder = _trsp_write_guard(out)
    banner = _trsp_banner(ds)
    mvs = [normalise_movement(m) for m in movements] or list(MOVEMENTS)
    sds = [normalise_side(s) for s in sides] or list(SIDES)
    results = [
        cluster_movement(ds, m, s, metric=metric, method=method, k=k) for m in mvs for s in sds
    ]
    written = []
    try:
        tables = pd.concat([r.table() for r in results], ignore_index=True)
        scores = pd.concat([r.scores_table() for r in results], ignore_index=True)
        written.append(_trsp_csv(tables, folder / "clusters.csv", banner, index=False))
        written.append(_trsp_csv(scores, folder / "cluster_scores.csv", banner, index=False))
        md = [
            f"**{banner}**\n\n" if banner else "",
            "# Healthy participants' clusters (Fig. 12)\n\n",
            f"Metric {metric}, {method} linkage, k by "
            f"{'silhouette over 2–5' if k is None else 'request'}.\n",
        ]
        for r in results:
            written.append(
                _trsp_csv(
                    r.distances, folder / f"distances_{r.task}.csv", banner, float_format="%.6f"
                )
            )
            if not no_plot:
                written.append(plot_dendrogram(r, folder / f"dendrogram_{r.task}.png"))
            md.append(f"\n## {r.task}: k = {r.k}\n\n")
            md.append(
                _trsp_markdown(r.table()[["subject", "cluster", "is_representative"]], index=False)
            )
        written.append(atomic_write_text(folder / "clusters.md", "".join(md)))
        written.append(
            atomic_write_json(
                folder / "clusters.json",
                _trsp_provenance(
                    ds,
                    metric=metric,
                    linkage=method,
                    k_requested=k,
                    k={r.task: r.k for r in results},
                    representatives={r.task: r.representatives for r in results},
                    silhouette={r.task: r.scores for r in results},
                ),
            )
        )
    except OSError as exc:
        from anmrehab.errors import OptionError

        raise OptionError(
            f"--out {out}: cannot write {exc.filename or 'there'} ({exc.strerror or exc})"
        ) from None
    console = Console()
    if banner:
        console.print(f"[bold red]{escape(banner)}[/]", soft_wrap=True)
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
    console.print(f"wrote {len(written)} files to {folder}")


@trsp_group.command("match")
@click.argument("path", metavar="PATH")
@click.option("--movement", required=True, metavar="Fwr_Bck|Sd2Sd_Bck", callback=_trsp_movement)
@click.option("--side", required=True, metavar="L|R", callback=_trsp_side)
@click.option(
    "--metric",
    type=_TRSP_METRIC,
    default="euclidean",
    show_default=True,
    help="Flattened Euclidean norm (the paper's Euclidean distance), or DTW.",
)
@click.option("--out", "out", required=True, metavar="DIR", help="Folder for CSV, PNG, Markdown.")
@click.option("--no-plot", is_flag=True, help="Skip the heat-map PNG.")
def trsp_match_command(path, movement, side, metric, out, no_plot) -> None:
    """Distances of each patient to each healthy LnFwr movement (Table 20, Fig. 13)."""
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    from anmrehab.atomic import atomic_write_json, atomic_write_text
    from anmrehab.rehab import match_patients, plot_heatmap

    ds = _trsp_load(path)
    folder = _trsp_write_guard(out)
    banner = _trsp_banner(ds)
    r = match_patients(ds, movement, side, metric=metric)
    nearest = r.nearest()
    stem = f"{r.task}_{metric}"
    written = []
    try:
        written.append(
            _trsp_csv(
                r.distances, folder / f"match_{stem}.csv", banner, na_rep="NaN", float_format="%.6f"
            )
        )
        written.append(
            _trsp_csv(
                nearest,
                folder / f"nearest_{stem}.csv",
                banner,
                index=False,
                na_rep="NaN",
                float_format="%.6f",
            )
        )
        if not no_plot:
            written.append(plot_heatmap(r, folder / f"heatmap_{stem}.png"))
        md = [
            f"**{banner}**\n\n" if banner else "",
            f"# {r.task}: patients vs healthy {r.compensation} ({metric})\n\n",
            "Missing cells are –, never 0.\n\n",
            _trsp_markdown(r.distances),
            "\n## Nearest healthy participant\n\n",
            _trsp_markdown(nearest, index=False),
        ]
        written.append(atomic_write_text(folder / f"match_{stem}.md", "".join(md)))
        written.append(
            atomic_write_json(
                folder / f"match_{stem}.json",
                _trsp_provenance(
                    ds,
                    movement=r.movement,
                    side=r.side,
                    metric=metric,
                    compensation=r.compensation,
                    row_order=r.row_order(),
                    clustered=list(r.clustered),
                ),
            )
        )
    except OSError as exc:
        from anmrehab.errors import OptionError

        raise OptionError(
            f"--out {out}: cannot write {exc.filename or 'there'} ({exc.strerror or exc})"
        ) from None
    console = Console()
    if banner:
        console.print(f"[bold red]{escape(banner)}[/]", soft_wrap=True)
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
    console.print(f"wrote {len(written)} files to {folder}")
