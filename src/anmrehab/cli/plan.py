"""``anmrehab plan``: a progressive rehabilitation plan for one patient."""

from __future__ import annotations

import click
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from anmrehab.cli.app import cli
from anmrehab.cli.trsp import _trsp_movement, _trsp_side, _trsp_write_guard
from anmrehab.errors import OptionError
from anmrehab.experiments.toronto import banner, get_scale, load_or_synthesize
from anmrehab.rehab.plan import make_plan, prepare_plan
from anmrehab.rehab.plan_output import stage_rows, write_plan

_STAGE_INPUTS = ["previous_output", "compensatory", "previous_target"]  # rehab.progressive


def _toronto_dataset(trsp: str | None, console):
    """The TRSP dataset at ``trsp``, or the synthetic stand-in (seed 0, full profile) made in a
    temporary folder; and its provenance."""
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
