"""The body of ``anmrehab learn``."""

from __future__ import annotations

import dataclasses
import difflib
import json
import sys

import click
from rich.console import Console
from rich.progress import BarColumn, TextColumn, TimeRemainingColumn

from anmrehab.cli.run.progress import Display
from anmrehab.errors import OptionError
from anmrehab.folders import check_output, check_resume
from anmrehab.learning import COMMAND, default_params, learn_run, resume_run


def _parse_sets(pairs: tuple[str, ...], base):
    """``--set name=value`` overrides of ANMParams fields, parsed by the field's type."""
    if not pairs:
        return base
    names = {f.name: f for f in dataclasses.fields(base)}
    changes = {}
    for pair in pairs:
        key, sep, raw = pair.partition("=")
        key = key.strip()
        if not sep:
            example = f"{key}={getattr(base, key)!r}" if key in names else "n_subnets=4"
            raise OptionError(
                f"--set {pair!r}: write NAME=VALUE, e.g. --set {example.replace(chr(39), '')}"
            )
        if key not in names:
            close = difflib.get_close_matches(key, list(names), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else f"; known: {', '.join(names)}"
            raise OptionError(f"--set {pair!r}: no parameter {key!r}{hint}")
        default = getattr(base, key)
        optional = "None" in str(names[key].type)
        if default is None:
            # an optional field left at None: read the value as its declared type
            default = 0
        try:
            if optional and raw.strip().lower() in ("none", "null"):
                value = None
            elif isinstance(default, str):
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


def _summary(res) -> str:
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
    return "\n".join(lines)


def learn(
    input_path,
    target_path,
    kind,
    output_range,
    cycles,
    seed,
    out,
    init,
    resume,
    sets,
    max_rows,
    no_plot,
    force,
) -> None:
    ctx = click.get_current_context()
    cycles_given = ctx.get_parameter_source("cycles") == click.core.ParameterSource.COMMANDLINE
    if resume is None:
        missing = [
            n
            for n, v in (("--input", input_path), ("--target", target_path), ("--out", out))
            if v is None
        ]
        if missing:
            raise click.UsageError(f"missing {', '.join(missing)} (or use --resume DIR)")
        params = None if init is not None else _parse_sets(sets, default_params(kind))
        check_output(out, COMMAND, force=force, inputs=[input_path, target_path, init])
    else:
        check_resume(resume, COMMAND)
    console = Console(stderr=True)
    display = Display(
        console,
        [
            TextColumn("[bold]cycle {task.completed:>5.0f}/{task.total:.0f}"),
            BarColumn(),
            TextColumn("best DTW {task.fields[best]:.4f}"),
            TextColumn("{task.fields[cps]:.0f} cycles/s"),
            TimeRemainingColumn(),
        ],
        lambda f: (
            f"learn: cycle {f['completed']}/{f['total']}, best DTW {f['best']:.4f}, "
            f"{f['cps']:.0f} cycles/s"
        ),
        total=cycles,
        best=float("nan"),
        cps=0.0,
    )
    with display:

        def on_cycle(done, total, best, cps):
            display.update(completed=done, total=total, best=best, cps=cps)

        if resume is not None:
            res = resume_run(
                resume,
                cycles=cycles if cycles_given else None,
                progress=on_cycle,
                plot=not no_plot,
                max_rows=max_rows,
            )
        else:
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
                max_rows=max_rows,
                force=force,
                output_range=output_range,
            )
    if res.status == "interrupted":
        click.echo(
            f"anmrehab: interrupted at cycle {res.cycles}; the folder is saved. "
            f"Continue with: anmrehab learn --resume {res.out}",
            err=True,
        )
        sys.exit(130)
    click.echo(_summary(res))
