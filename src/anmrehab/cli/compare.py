"""``anmrehab compare``: the ANM against the baselines at equal evaluations."""

from __future__ import annotations

import sys

import click

from anmrehab.cli.app import cli


@cli.command("compare")
@click.option(
    "--suite",
    default="world",
    show_default=True,
    metavar="world|toronto",
    help="world: the 15 Artificial World movements, transfer (Table 8) and progressive "
    "designs; toronto: the TRSP compensatory -> normal pairs (direct and progressive).",
)
@click.option(
    "--scale",
    default="quick",
    show_default=True,
    metavar="smoke|quick|paper",
    help="smoke: seconds (tests); quick: a few minutes on 2 cores; paper: Table 8's budgets.",
)
@click.option(
    "--seeds",
    type=click.IntRange(min=1),
    default=None,
    help="Seeds 0..K-1 [default: 10; 2 at smoke scale].",
)
@click.option(
    "--data",
    default=None,
    metavar="PATH",
    help="A TRSP folder for --suite toronto [default: the synthetic stand-in].",
)
@click.option(
    "--workers",
    type=click.IntRange(min=1),
    default=None,
    help="Local worker processes [default: every core]; 1 runs serially in this process.",
)
@click.option(
    "--scheduler",
    default=None,
    metavar="tcp://HOST:PORT",
    help='Send the runs to this Dask scheduler instead (pip install "anmrehab[dask]").',
)
@click.option(
    "--out",
    "out",
    required=True,
    metavar="DIR",
    help="Run folder: tables, figures, compare.md/html, manifest.json and runs/ (resumable).",
)
@click.option("--no-plot", is_flag=True, help="Skip the PNG figures.")
def compare_command(suite, scale, seeds, data, workers, scheduler, out, no_plot) -> None:
    """The ANM against random search, a plain GA, CMA-ES and bounds, at equal evaluations.

    Writes per table a CSV (and one per seed), a Markdown table and PNG figures, plus
    compare.md, compare.html and manifest.json, to --out. Finished runs are kept in DIR/runs/,
    so the same command after an interruption resumes; a folder made with other settings is
    refused.
    """
    import time

    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from anmrehab.experiments import compare
    from anmrehab.parallel import make_executor, parse_scheduler

    t0 = time.perf_counter()
    sc = compare.get_scale(scale)  # bad options fail at once, before any work
    if scheduler is not None:
        parse_scheduler(scheduler)
    n_seeds = sc.default_seeds if seeds is None else seeds
    p = compare.plan(suite, sc, n_seeds, out, data=data)
    console = Console(stderr=True)
    with make_executor(workers, scheduler, preload=("anmrehab.baselines",)) as ex:
        manifest = compare.open_folder(p, executor=ex.description)
        before = sum(p.store.path(s).is_file() for s in p.specs)
        progress = Progress(
            TextColumn("[bold]runs {task.fields[runs]}"),
            BarColumn(),
            TextColumn("{task.percentage:>3.0f}% of {task.total:,.0f} evaluations"),
            TimeElapsedColumn(),
            console=console,
            disable=not console.is_terminal,
        )
        try:
            with progress:
                bar = progress.add_task("compare", total=max(p.cost, 1), runs="")

                def on_run(done, total, evals_done, evals_total):
                    progress.update(bar, completed=evals_done, runs=f"{done}/{total}")

                records = compare.run(p, ex, on_run)
        except KeyboardInterrupt:
            done = sum(p.store.path(s).is_file() for s in p.specs)
            click.echo(
                f"anmrehab: interrupted with {done}/{len(p.specs)} runs recorded in {out}; "
                "run the same command again to finish",
                err=True,
            )
            sys.exit(130)
    sections = compare.results(p, records)
    manifest = compare.finish(p, manifest, records, wall_time_s=time.perf_counter() - t0)
    written = compare.write_report(out, sections, manifest, figures=not no_plot)
    manifest = compare.finish(p, manifest, records, wall_time_s=time.perf_counter() - t0)
    lines = [
        f"{len(p.specs)} runs ({len(p.specs) - before} run now, {before} already done), "
        f"{p.cost:,} evaluations, {time.perf_counter() - t0:.1f} s on {ex.description}"
    ]
    for sec in sections:
        for t in sec.tables:
            lines += [f"  {f}" for f in t.findings[:5]]
    lines.append(f"wrote {len(written)} files to {out} (compare.md, compare.html)")
    click.echo("\n".join(lines))
