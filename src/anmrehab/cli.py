"""The ``anmrehab`` command line. The only module that prints for people or reads argv.

Every command answers bad input (a wrong path, a malformed CSV, an out-of-range option) with
one line on stderr, ``anmrehab: error: ...``, and exit status 2, never a traceback.
"""

from __future__ import annotations

import sys
import warnings

import click

from anmrehab import __version__
from anmrehab.errors import AnmRehabError


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="anmrehab")
def cli() -> None:
    """The artificial neuromolecular (ANM) system for robot-assisted stroke rehabilitation."""


def _show_warning(message, category, filename, lineno, file=None, line=None):
    click.echo(f"anmrehab: warning: {message}", err=True)


def fail(message: str) -> None:
    """Print one clear line on stderr and exit with status 2."""
    one_line = " ".join(part.strip() for part in str(message).splitlines() if part.strip())
    click.echo(f"anmrehab: error: {one_line}", err=True)
    sys.exit(2)


# Commands are defined in this module below; see the sections marked "# --- command: NAME".


# --- command: dtw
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
    from anmrehab.data.trajectory import read_csv
    from anmrehab.metrics import dtw, fastdtw_build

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


# --- command: learn
def _parse_sets(pairs: tuple[str, ...], base):
    """``--set name=value`` overrides of ANMParams fields, parsed by the field's type."""
    import dataclasses
    import difflib
    import json

    from anmrehab.errors import OptionError

    if not pairs:
        return base
    names = {f.name: f for f in dataclasses.fields(base)}
    changes = {}
    for pair in pairs:
        key, sep, raw = pair.partition("=")
        key = key.strip()
        if not sep or key not in names:
            close = difflib.get_close_matches(key, list(names), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else f"; known: {', '.join(names)}"
            raise OptionError(f"--set {pair!r}: no parameter {key!r}{hint}")
        default = getattr(base, key)
        try:
            if isinstance(default, str):
                value = raw
            elif isinstance(default, tuple):
                value = tuple(json.loads(raw if raw.startswith("[") else f"[{raw}]"))
            elif isinstance(default, bool):
                value = raw.lower() in ("1", "true", "yes")
            else:
                value = type(default)(raw)
        except (ValueError, json.JSONDecodeError):
            raise OptionError(
                f"--set {pair!r}: {raw!r} is not a valid {type(default).__name__}"
            ) from None
        changes[key] = value
    return base.replace(**changes)


@cli.command("learn")
@click.option(
    "--input",
    "input_path",
    type=click.Path(dir_okay=False),
    help="Input trajectory CSV (x,y,z with optional t).",
)
@click.option(
    "--target", "target_path", type=click.Path(dir_okay=False), help="Target trajectory CSV."
)
@click.option(
    "--task",
    "kind",
    type=click.Choice(["arm", "cartesian"]),
    default="arm",
    show_default=True,
    help="arm: outputs are motor angles (Eq. 1) through the arm's "
    "kinematics; cartesian: outputs are x, y, z (Eq. 2).",
)
@click.option("--cycles", type=click.IntRange(min=1), default=600, show_default=True)
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True)
@click.option("--out", type=click.Path(file_okay=False), help="Run folder to write.")
@click.option(
    "--init",
    "init",
    type=click.Path(dir_okay=False),
    help="Start from this checkpoint on the new task (transfer learning).",
)
@click.option(
    "--resume",
    "resume",
    type=click.Path(file_okay=False),
    help="Continue the interrupted run in this folder (other options are ignored, "
    "except --cycles, which may extend it).",
)
@click.option(
    "--set",
    "sets",
    multiple=True,
    metavar="NAME=VALUE",
    help="Override an ANM parameter (see docs/parameters.md); repeatable.",
)
@click.option("--no-plot", is_flag=True, help="Skip learning.png.")
@click.pass_context
def learn_command(
    ctx, input_path, target_path, kind, cycles, seed, out, init, resume, sets, no_plot
):
    """Learn a target trajectory with the ANM system and write a run folder.

    Writes history.csv, learned.csv, checkpoint.npz, run.json and learning.png to --out.
    Ctrl-C stops at the end of the running cycle and leaves a resumable folder.
    """
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    from anmrehab.learning import default_params, learn_run, resume_run

    console = Console(stderr=True)
    cycles_given = ctx.get_parameter_source("cycles") == click.core.ParameterSource.COMMANDLINE
    if resume is None:
        missing = [
            n
            for n, v in (("--input", input_path), ("--target", target_path), ("--out", out))
            if v is None
        ]
        if missing:
            raise click.UsageError(f"missing {', '.join(missing)} (or use --resume DIR)")
    progress = Progress(
        TextColumn("[bold]cycle {task.completed:>5.0f}/{task.total:.0f}"),
        BarColumn(),
        TextColumn("best DTW {task.fields[best]:.4f}"),
        TextColumn("{task.fields[cps]:.0f} cycles/s"),
        TimeRemainingColumn(),
        console=console,
        transient=False,
        disable=not console.is_terminal,
    )
    with progress:
        bar = progress.add_task("learn", total=cycles, best=float("nan"), cps=0.0)

        def on_cycle(done, total, best, cps):
            progress.update(bar, completed=done, total=total, best=best, cps=cps)

        if resume is not None:
            res = resume_run(
                resume, cycles=cycles if cycles_given else None, progress=on_cycle, plot=not no_plot
            )
        else:
            params = None if init is not None else _parse_sets(sets, default_params(kind))
            res = learn_run(
                input_path,
                target_path,
                kind=kind,
                cycles=cycles,
                seed=seed,
                out=out,
                params=params,
                init=init,
                progress=on_cycle,
                plot=not no_plot,
            )
    if res.status == "interrupted":
        click.echo(
            f"anmrehab: interrupted at cycle {res.cycles}; the folder is saved. "
            f"Continue with: anmrehab learn --resume {res.out}",
            err=True,
        )
        sys.exit(130)
    lines = [
        f"cycles            {res.cycles}",
        f"first DTW         {res.first_dtw:.4f}",
        f"final DTW         {res.final_dtw:.4f}",
        f"improvement rate  {res.improvement_rate:.1f} %   (Eq. 4)",
        f"best-constant DTW {res.best_constant_dtw:.4f}   "
        f"(final / best constant = {res.final_dtw / res.best_constant_dtw:.3f})"
        if res.best_constant_dtw > 0
        else "best-constant DTW 0",
    ]
    if res.carry_over_dtw is not None:
        lines.append(
            f"carry-over DTW    {res.carry_over_dtw:.4f}   (transferred elite, before any cycle)"
        )
    lines.append(f"wall time         {res.wall_time_s:.1f} s")
    lines.append(f"written to        {res.out}")
    click.echo("\n".join(lines))


# --- command: world
@cli.command("world")
@click.option(
    "--out",
    "out",
    required=True,
    metavar="DIR",
    help="Folder to write (created if missing; files of the same name are replaced).",
)
@click.option(
    "--servo",
    is_flag=True,
    help="Record the fingertip through MuJoCo servo mode (position actuators) "
    "instead of the kinematics.",
)
@click.option("--no-plot", is_flag=True, help="Skip the PNG figures.")
def world_command(out: str, servo: bool, no_plot: bool) -> None:
    """Write the Artificial World dataset: the 15 movement combinations, as CSV and figures.

    Each CSV (t,x,y,z: 50 fingertip points every 0.3 s) is named after its movements, e.g.
    shrug+swing.csv. world_paths.png shows the fingertip paths with the arm at rest, and
    world_angles.png the preset motor angle profiles.
    """
    import time
    from pathlib import Path

    import numpy as np
    from rich.console import Console
    from rich.table import Table

    from anmrehab.arm import movements
    from anmrehab.data.trajectory import write_csv
    from anmrehab.errors import OptionError

    start = time.perf_counter()
    folder = Path(out)
    if folder.exists() and not folder.is_dir():
        raise OptionError(
            f"--out {out}: is a file, not a folder; give a folder path (it is created if missing)"
        )
    deviation = None
    if servo:
        from anmrehab.arm.servo import servo_world_dataset

        results = servo_world_dataset()
        dataset = {name: r.trajectory(name) for name, r in results.items()}
        deviation = {name: float(r.deviation.max()) for name, r in results.items()}
    else:
        dataset = movements.world_dataset()
    written = []
    try:
        folder.mkdir(parents=True, exist_ok=True)
        for name, traj in dataset.items():
            written.append(write_csv(traj, folder / f"{name}.csv"))
        if not no_plot:
            from anmrehab.arm.plot import plot_angles, plot_world

            mode = "servo mode" if servo else "kinematics"
            title = f"Artificial World: fingertip paths of the 15 movement combinations ({mode})"
            written.append(plot_world(dataset, folder / "world_paths.png", title=title))
            written.append(
                plot_angles(
                    movements.angle_profiles(movements.MOVEMENTS),
                    movements.DT,
                    folder / "world_angles.png",
                )
            )
    except OSError as exc:
        raise OptionError(
            f"--out {out}: cannot write {exc.filename or 'there'} ({exc.strerror or exc})"
        ) from None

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
    console = Console()
    console.print(table)
    n_png = sum(p.suffix == ".png" for p in written)
    n_points = len(next(iter(dataset.values())))
    console.print(
        f"wrote {len(dataset)} CSV ({n_points} points every {movements.DT:g} s) and "
        f"{n_png} PNG to {folder} in {time.perf_counter() - start:.1f} s"
    )


# --- command: trsp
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


# --- command: reproduce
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
    from rich.progress import (
        BarColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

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
        before = sum(p.store.path(s).is_file() for s in p.specs)
        progress = Progress(
            TextColumn("[bold]runs {task.fields[runs]}"),
            BarColumn(),
            TextColumn("{task.percentage:>3.0f}% of {task.total:,.0f} cycles, elapsed"),
            TimeElapsedColumn(),
            TextColumn("left"),
            TimeRemainingColumn(),
            console=console,
            disable=not console.is_terminal,
        )
        try:
            with progress:
                bar = progress.add_task(
                    "reproduce", total=max(p.cycles, 1), runs=f"{before}/{len(p.specs)}"
                )

                def on_run(done, total, cycles_done, cycles_total):
                    progress.update(bar, completed=cycles_done, runs=f"{done}/{total}")

                records = reproduce.run(p, ex, on_run)
        except KeyboardInterrupt:
            done = sum(p.store.path(s).is_file() for s in p.specs)
            click.echo(
                f"anmrehab: interrupted with {done}/{len(p.specs)} runs recorded in {out}; "
                "run the same command again to finish",
                err=True,
            )
            sys.exit(130)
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


# --- command: compare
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
    import os
    import time

    # One BLAS thread per process: every run is single-threaded and runs go in parallel.
    # pycma's small eigendecompositions are ~10x slower with OpenBLAS threads on a busy machine.
    # Set before numpy is imported here and inherited by the worker processes.
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")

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


# --- command: plan
_STAGE_INPUTS = ["previous_output", "compensatory", "previous_target"]  # rehab.progressive


def _toronto_dataset(trsp: str | None, console):
    """The TRSP dataset at ``trsp``, or the synthetic stand-in (seed 0, full profile) made in a
    temporary folder; and its provenance."""
    from rich.markup import escape

    from anmrehab.experiments.toronto import banner, load_or_synthesize

    if trsp is None:
        console.print(
            "no --trsp: generating the synthetic stand-in (seed 0, profile full) in a temporary "
            "folder"
        )
    ds, info = load_or_synthesize(trsp)
    flag = banner(info)
    if flag:
        console.print(f"[bold red]{escape(flag)}[/]", soft_wrap=True)
    return ds, info, flag


@cli.command("plan")
@click.option("--patient", required=True, metavar="P01..P09", help="The patient to plan for.")
@click.option("--movement", required=True, metavar="Fwr_Bck|Sd2Sd_Bck", callback=_trsp_movement)
@click.option("--side", required=True, metavar="L|R", callback=_trsp_side)
@click.option(
    "--stages",
    "k",
    type=int,
    default=2,
    show_default=True,
    help="K intermediate trajectories between the patient's movement and the healthy one; "
    "the plan learns K + 1 stages (the paper: 2).",
)
@click.option(
    "--scale",
    default="quick",
    show_default=True,
    metavar="smoke|quick|paper",
    help="Cycle counts and the 'until no improvement' rule (those of reproduce toronto).",
)
@click.option(
    "--trsp",
    default=None,
    metavar="PATH",
    help="TRSP dataset folder; without it the synthetic stand-in is generated (labelled "
    "SYNTHETIC DATA everywhere).",
)
@click.option(
    "--stage-input",
    type=click.Choice(_STAGE_INPUTS),
    default="previous_output",
    show_default=True,
    help="What stages 2.. take as input: the previous stage's learned output (the paper's), "
    "the patient's movement, or the previous stage's target.",
)
@click.option(
    "--warm-start",
    type=click.Choice(["healthy", "none"]),
    default="healthy",
    show_default=True,
    help="healthy: first learn the matched participant's compensatory → normal movement "
    "(paper §4.2.2); none: stage 1 from scratch.",
)
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True)
@click.option("--out", "out", required=True, metavar="DIR", help="Folder for the plan's files.")
@click.option("--no-plot", is_flag=True, help="Skip stages_3d.png.")
def plan_command(
    patient, movement, side, k, scale, trsp, stage_input, warm_start, seed, out, no_plot
) -> None:
    """A progressive rehabilitation plan for one patient, with joint angles for our arm.

    Matches the patient to the nearest healthy LnFwr compensatory movement (Table 20), learns
    K + 1 stages from the patient's movement to that participant's normal movement, and writes
    per stage the target and learned trajectories, the DTW, and the joint-angle sequence
    (CSV and JSON, with timestamps and reachability) that makes our arm's fingertip follow it;
    plus stages_3d.png and plan.md.
    """
    from rich.console import Console
    from rich.table import Table

    from anmrehab.errors import OptionError
    from anmrehab.experiments.toronto import get_scale
    from anmrehab.rehab.plan import make_plan, prepare_plan
    from anmrehab.rehab.plan_output import stage_rows, write_plan

    if k < 1:
        raise OptionError(
            f"--stages {k}: give K ≥ 1 intermediate trajectories (the paper uses 2); with none "
            f"the plan would be single-stage adaptive learning"
        )
    sc = get_scale(scale)
    folder = _trsp_write_guard(out)
    console = Console()
    ds, info, flag = _toronto_dataset(trsp, console)
    source = prepare_plan(ds, patient, movement, side)
    console.print(
        f"{source.patient} {source.task}: nearest healthy LnFwr movement {source.healthy} "
        f"(distance {source.distance:.3f}); learning {k + 1} stages at scale {sc.name}"
    )
    plan = make_plan(
        source,
        k=k,
        seed=seed,
        params=sc.params(),
        stage_input=stage_input,
        stop=sc.stop,
        warm_start=warm_start,
        warm_cycles=sc.adaptive_cycles,
    )
    plan.settings.update({"scale": sc.name, "data": info})
    command = (
        f"anmrehab plan --patient {source.patient} --movement {source.movement} --side "
        f"{source.side} --stages {k} --scale {sc.name}"
        + (f" --trsp {trsp}" if trsp else "")
        + f" --stage-input {stage_input} --warm-start {warm_start} --seed {seed} --out {out}"
    )
    try:
        written = write_plan(plan, folder, banner=flag, command=command, figure=not no_plot)
    except OSError as exc:
        raise OptionError(
            f"--out {out}: cannot write {exc.filename or 'there'} ({exc.strerror or exc})"
        ) from None
    table = Table(title=f"{source.patient} {source.task} → {source.healthy}'s normal movement")
    for col in ("stage", "target", "cycles", "carry-over", "final DTW", "best const", "reach"):
        table.add_column(col, justify="left" if col in ("stage", "target") else "right")
    for r in stage_rows(plan):
        co = r["carry_over_dtw"]
        bad = r["unreachable_points"]
        table.add_row(
            str(r["stage"]),
            r["target"],
            str(r["cycles"]),
            "–" if co is None else f"{co:.3f}",
            f"{r['final_dtw']:.3f}",
            f"{r['best_constant_dtw']:.3f}",
            f"{r['points'] - bad}/{r['points']}"
            + (f" [red](miss ≤ {r['max_residual_m']:.3f} m)[/]" if bad else ""),
        )
    console.print(table)
    console.print(f"wrote {len(written)} files to {folder} (plan.md)")


# --- command: reproduce toronto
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
    from rich.progress import (
        BarColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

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
        before = sum(p.store.path(s).is_file() for s in p.specs)
        progress = Progress(
            TextColumn("[bold]runs {task.fields[runs]}"),
            BarColumn(),
            TextColumn("{task.percentage:>3.0f}% of ≤ {task.total:,.0f} cycles"),
            TimeElapsedColumn(),
            TextColumn("left"),
            TimeRemainingColumn(),
            console=console,
            disable=not console.is_terminal,
        )
        try:
            with progress:
                bar = progress.add_task(
                    "reproduce", total=max(p.cycles, 1), runs=f"{before}/{len(p.specs)}"
                )

                def on_run(done, total, cycles_done, cycles_total):
                    progress.update(bar, completed=cycles_done, runs=f"{done}/{total}")

                records = tr.run(p, ex, on_run)
        except KeyboardInterrupt:
            done = sum(p.store.path(s).is_file() for s in p.specs)
            click.echo(
                f"anmrehab: interrupted with {done}/{len(p.specs)} runs recorded in {out}; "
                "run the same command again to finish",
                err=True,
            )
            sys.exit(130)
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


def main(argv: list[str] | None = None) -> None:
    """Entry point: run the CLI, turning every known error into one stderr line and exit 2."""
    warnings.showwarning = _show_warning
    try:
        rv = cli.main(args=argv, prog_name="anmrehab", standalone_mode=False)
    except click.exceptions.Abort:
        click.echo("anmrehab: interrupted", err=True)
        sys.exit(130)
    except click.UsageError as exc:
        hint = ""
        if exc.ctx is not None:
            hint = f" (see '{exc.ctx.command_path} --help')"
        fail(exc.format_message() + hint)
    except click.ClickException as exc:
        fail(exc.format_message())
    except AnmRehabError as exc:
        fail(str(exc))
    except KeyboardInterrupt:
        click.echo("anmrehab: interrupted", err=True)
        sys.exit(130)
    if isinstance(rv, int) and rv != 0:
        sys.exit(rv)


if __name__ == "__main__":  # pragma: no cover
    main()
