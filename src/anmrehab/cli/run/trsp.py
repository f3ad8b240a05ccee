"""The bodies of ``anmrehab trsp info|synth|cluster|match``."""

from __future__ import annotations

import time

import click
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from anmrehab.data.trsp import MOVEMENTS, SIDES, load_dataset
from anmrehab.data.trsp.inventory import MISSING, dataset_banner, inventory
from anmrehab.data.trsp.synth import write_synthetic
from anmrehab.folders import check_output
from anmrehab.rehab.outputs import write_clusters, write_matches


def _print_banner(console, banner: str | None) -> None:
    if banner:
        console.print(f"[bold red]{escape(banner)}[/]", soft_wrap=True)


def info(path: str, strict: bool) -> None:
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


def synth(out: str, seed: int, profile: str, force: bool) -> None:
    start = time.perf_counter()
    target = write_synthetic(out, seed=seed, profile=profile, force=force)
    ds = load_dataset(target.parent)
    click.echo(
        f"SYNTHETIC DATA written to {target} (seed {seed}, profile {profile}): "
        f"{len(ds.subjects('healthy'))} healthy, {len(ds.subjects('patient'))} patients, "
        f"{len(ds)} trials in {time.perf_counter() - start:.1f} s; it is not real TRSP data "
        f"(see {target.parent / 'SYNTHETIC.json'})"
    )


def cluster(path, out, metric, method, k, movements, sides, no_plot, force) -> None:
    check_output(out, "anmrehab trsp cluster", force=force, inputs=[path])
    ds = load_dataset(path)
    results, written = write_clusters(
        ds, out, metric=metric, method=method, k=k, movements=movements, sides=sides,
        plot=not no_plot, force=force,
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


def match(path, movements, sides, metric, out, no_plot, force) -> None:
    check_output(out, "anmrehab trsp match", force=force, inputs=[path])
    ds = load_dataset(path)
    console = Console()
    _print_banner(console, dataset_banner(ds))
    tasks = [(m, s) for m in movements or MOVEMENTS for s in sides or SIDES]
    results, written = write_matches(ds, tasks, out, metric=metric, plot=not no_plot, force=force)
    for r, nearest in results:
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
