"""``anmrehab reproduce world|toronto``: the paper's tables with seeds and a report."""

from __future__ import annotations

import click

from anmrehab.cli.app import cli
from anmrehab.cli.plan import _toronto_dataset
from anmrehab.cli.runner import executor_options, run_with_progress


@cli.group("reproduce")
def reproduce_group() -> None:
    """Reproduce the paper's tables with many seeds, in parallel, resumably."""


@reproduce_group.command("world")
@click.option(
    "--scale",
    default="quick",
    show_default=True,
    metavar="smoke|quick|paper",
    help="smoke: seconds (tests); quick: a few minutes, shortened cycles; paper: the paper's "
    "cycle counts.",
)
@click.option(
    "--seeds",
    type=click.IntRange(min=1),
    default=None,
    help="Seeds 0..K-1 [default: 3; 2 at smoke scale].",
)
@executor_options
@click.option(
    "--out",
    "out",
    required=True,
    metavar="DIR",
    help="Run folder: tables, figures, report.md/html, manifest.json and runs/ (resumable).",
)
@click.option("--no-plot", is_flag=True, help="Skip the PNG figures.")
def reproduce_world_command(scale, seeds, workers, scheduler, out, no_plot) -> None:
    """Tables 3-11 (Artificial World) with several seeds; our numbers beside the paper's.

    Writes per table a CSV, a Markdown table and PNG figures, plus report.md, report.html and
    manifest.json, to --out. Every finished run is recorded in DIR/runs/, so the same command
    after an interruption resumes where it stopped; a folder made with other settings is
    refused.
    """
    import time

    from rich.console import Console

    from anmrehab.experiments import reproduce
    from anmrehab.experiments.scales import get_scale
    from anmrehab.parallel import make_executor, parse_scheduler
    from anmrehab.report.markdown import write_report

    t0 = time.perf_counter()
    sc = get_scale(scale)  # bad options fail at once, before any work
    if scheduler is not None:
        parse_scheduler(scheduler)
    n_seeds = sc.default_seeds if seeds is None else seeds
    p = reproduce.plan(sc, n_seeds, out)
    console = Console(stderr=True)
    with make_executor(workers, scheduler, preload=("anmrehab.experiments.world",)) as ex:
        manifest = reproduce.open_folder(p, executor=ex.description)
        records, before = run_with_progress(
            p,
            ex,
            reproduce.run,
            total=p.cycles,
            label="of {task.total:,.0f} cycles",
            out=out,
            console=console,
        )
    sections = reproduce.results(p, records)
    manifest = reproduce.finish(
        p, manifest, records, wall_time_s=time.perf_counter() - t0, executed=len(p.specs) - before
    )
    written = write_report(out, sections, manifest, figures=not no_plot)
    manifest = reproduce.finish(
        p, manifest, records, wall_time_s=time.perf_counter() - t0, executed=len(p.specs) - before
    )
    lines = [
        f"{len(p.specs)} runs ({len(p.specs) - before} run now, {before} already done), "
        f"{p.cycles:,} cycles, {time.perf_counter() - t0:.1f} s on {ex.description}"
    ]
    for sec in sections:
        for t in sec.tables:
            if t.id in ("table3", "table8"):
                lines += [f"  {f}" for f in t.findings[:2]]
    lines.append(f"wrote {len(written)} files to {out} (report.md, report.html)")
    click.echo("\n".join(lines))


@reproduce_group.command("toronto")
@click.option(
    "--scale",
    default="quick",
    show_default=True,
    metavar="smoke|quick|paper",
    help="smoke: seconds (tests); quick: a few minutes; paper: 800-cycle runs and the full "
    "stopping rule.",
)
@click.option(
    "--seeds",
    type=click.IntRange(min=1),
    default=None,
    help="Seeds 0..K-1 [default: 3; 2 at smoke scale].",
)
@click.option(
    "--trsp",
    default=None,
    metavar="PATH",
    help="TRSP dataset folder; without it the synthetic stand-in is generated (labelled "
    "SYNTHETIC DATA everywhere).",
)
@click.option(
    "--bounds",
    "bounds_scope",
    type=click.Choice(["movement_side", "dataset"]),
    default="movement_side",
    show_default=True,
    help="The learner's fixed bounds: those of each movement and arm, or the whole dataset's.",
)
@executor_options
@click.option(
    "--out",
    "out",
    required=True,
    metavar="DIR",
    help="Run folder: tables, figures, report.md/html, manifest.json and runs/ (resumable).",
)
@click.option("--no-plot", is_flag=True, help="Skip the PNG figures.")
def reproduce_toronto_command(
    scale, seeds, trsp, bounds_scope, workers, scheduler, out, no_plot
) -> None:
    """Tables 12-19 and 22-25 (Toronto) with several seeds; our numbers beside the paper's.

    Writes per table a CSV, a Markdown table and PNG figures, plus report.md, report.html and
    manifest.json, to --out. Every finished run is recorded in DIR/runs/, so the same command
    after an interruption resumes where it stopped; a folder made with other settings or other
    data is refused.
    """
    import time

    from rich.console import Console

    from anmrehab.experiments import toronto_reproduce as tr
    from anmrehab.experiments.toronto import get_scale, prepare
    from anmrehab.parallel import make_executor, parse_scheduler

    t0 = time.perf_counter()
    sc = get_scale(scale)  # bad options fail at once, before any work
    if scheduler is not None:
        parse_scheduler(scheduler)
    n_seeds = sc.default_seeds if seeds is None else seeds
    console = Console(stderr=True)
    ds, info, _ = _toronto_dataset(trsp, console)
    data = prepare(ds, info, bounds_scope=bounds_scope)
    p = tr.plan(sc, n_seeds, out, data)
    with make_executor(workers, scheduler, preload=("anmrehab.experiments.toronto",)) as ex:
        manifest = tr.open_folder(p, executor=ex.description)
        records, before = run_with_progress(
            p,
            ex,
            tr.run,
            total=p.cycles,
            label="of ≤ {task.total:,.0f} cycles",
            out=out,
            console=console,
        )
    sections = tr.results(p, records)
    manifest = tr.finish(
        p, manifest, records, wall_time_s=time.perf_counter() - t0, executed=len(p.specs) - before
    )
    written = tr.write_report(out, sections, manifest, figures=not no_plot)
    manifest = tr.finish(
        p, manifest, records, wall_time_s=time.perf_counter() - t0, executed=len(p.specs) - before
    )
    lines = [
        f"{len(p.specs)} runs ({len(p.specs) - before} run now, {before} already done), "
        f"≤ {p.cycles:,} cycles, {time.perf_counter() - t0:.1f} s on {ex.description}"
    ]
    for sec in sections:
        for t in sec.tables:
            if t.id in ("table13", "table22", "table24", "toronto_bounds"):
                lines += [f"  {t.id}: {f}" for f in t.findings[:2]]
    lines.append(f"wrote {len(written)} files to {out} (report.md, report.html)")
    click.echo("\n".join(lines))
