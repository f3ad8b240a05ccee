"""``anmrehab learn``: one ANM learning run written to a folder."""

from __future__ import annotations

import dataclasses
import difflib
import json
import sys

import click
from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

from anmrehab.cli.app import cli
from anmrehab.errors import OptionError
from anmrehab.learning import default_params, learn_run, resume_run


def _parse_sets(pairs: tuple[str, ...], base):
    """``--set name=value`` overrides of ANMParams fields, parsed by the field's type."""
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
