"""The body of ``anmrehab learn``."""

from __future__ import annotations

import sys

import click
from rich.progress import BarColumn, TextColumn, TimeRemainingColumn

from anmrehab.cli.run.progress import Display
from anmrehab.cli.run.progress import console as make_console
from anmrehab.errors import OptionError
from anmrehab.folders import check_output, check_resume
from anmrehab.learning import COMMAND, default_params, learn_run, resume_run
from anmrehab.schema.values import apply_sets

#: What --resume and --init take from the run or the checkpoint, so that these options,
#: given with them, would be ignored: (option, parameter name).
_FROM_RUN = (
    ("--input", "input_path"),
    ("--target", "target_path"),
    ("--task", "kind"),
    ("--seed", "seed"),
    ("--out", "out"),
    ("--init", "init"),
    ("--set", "sets"),
    ("--force", "force"),
)
_FROM_CHECKPOINT = (("--seed", "seed"), ("--set", "sets"))


def _refuse_unused(ctx, init, resume) -> None:
    """Refuse an option that --resume or --init would ignore (nothing is silently dropped)."""
    if resume is None and init is None:
        return
    pairs, given, keeps = (
        (_FROM_RUN, "--resume", "the run continues as it was started (its run.json)")
        if resume is not None
        else (_FROM_CHECKPOINT, "--init", "the learner continues with the checkpoint's "
              "parameters and random stream")
    )  # fmt: skip
    source = click.core.ParameterSource.COMMANDLINE
    unused = [opt for opt, name in pairs if ctx.get_parameter_source(name) == source]
    if unused:
        what = ", ".join(unused)
        raise OptionError(
            f"{what} cannot be used with {given}: {keeps}; leave out {what}, or start a new "
            f"run without {given}"
        )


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
    yes,
) -> None:
    ctx = click.get_current_context()
    cycles_given = ctx.get_parameter_source("cycles") == click.core.ParameterSource.COMMANDLINE
    _refuse_unused(ctx, init, resume)
    if resume is None:
        missing = [
            n
            for n, v in (("--input", input_path), ("--target", target_path), ("--out", out))
            if v is None
        ]
        if missing:
            raise click.UsageError(f"missing {', '.join(missing)} (or use --resume DIR)")
        params = None if init is not None else apply_sets(sets, default_params(kind))
        check_output(out, COMMAND, force=force, inputs=[input_path, target_path, init])
    else:
        check_resume(resume, COMMAND)
    console = make_console(stderr=True)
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
        checked = []  # the display starts once the time estimate has passed

        def on_cycle(done, total, best, cps):
            if checked:
                display.update(completed=done, total=total, best=best, cps=cps)

        if resume is not None:
            res = resume_run(
                resume,
                cycles=cycles if cycles_given else None,
                progress=on_cycle,
                plot=not no_plot,
                max_rows=max_rows,
                go_ahead=yes,
                checked=lambda: checked.append(True),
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
                go_ahead=yes,
                checked=lambda: checked.append(True),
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
