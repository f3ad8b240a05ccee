"""``anmrehab plan``: a progressive rehabilitation plan for one patient."""

from __future__ import annotations

import time

import click
import numpy as np
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from anmrehab.cli.app import cli
from anmrehab.cli.trsp import _trsp_movement, _trsp_side, _trsp_write_guard
from anmrehab.errors import OptionError
from anmrehab.experiments.toronto import banner, get_scale, load_or_synthesize
from anmrehab.rehab.limits import (
    AXES,
    LimitsError,
    default_limits,
    load_limits,
    parse_quantity,
)
from anmrehab.rehab.plan import check_learner, make_plan, prepare_plan
from anmrehab.rehab.plan_output import EXIT_REFUSED, stage_rows, write_plan

_STAGE_INPUTS = ["previous_output", "compensatory", "previous_target"]  # rehab.progressive


def _range(text: str, option: str, unit: str) -> tuple[str, tuple[float, float]]:
    """``NAME=LO:HI`` → (NAME, (LO, HI)); a clear error otherwise."""
    name, eq, rest = text.partition("=")
    lo, colon, hi = rest.partition(":")
    if not (eq and colon and name.strip()):
        raise LimitsError(f"{option} {text!r}: write NAME=LO:HI, e.g. {option} elbow=10:120")
    kind = "angle" if unit == "deg" else "length"
    a = parse_quantity(lo.strip(), kind, f"{option} {text}")
    b = parse_quantity(hi.strip(), kind, f"{option} {text}")
    if a > b:
        raise LimitsError(f"{option} {text!r}: lower {a:g} is above upper {b:g}")
    return name.strip(), (a, b)


def _limits(path, rom, max_speed, max_acceleration, workspace):
    """The limits: the defaults, then the file, then the options."""
    lim = load_limits(path) if path else default_limits()
    roms = dict(_range(r, "--rom", "deg") for r in rom)
    ws = None
    if workspace:
        ws = np.array(lim.workspace, dtype=float)
        for w in workspace:
            axis, (a, b) = _range(w, "--workspace", "m")
            if axis not in AXES:
                raise LimitsError(f"--workspace {w!r}: the axis must be x, y or z")
            ws[0, AXES.index(axis)], ws[1, AXES.index(axis)] = a, b
    if roms or max_speed is not None or max_acceleration is not None or ws is not None:
        lim = lim.replace(
            rom=roms, max_speed=max_speed, max_acceleration=max_acceleration, workspace=ws
        )
    return lim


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
@click.option(
    "--learner",
    default="anm",
    show_default=True,
    metavar="anm|random|ga|cmaes",
    help="Who learns the stages: the ANM, or a learner of the baselines registry (random "
    "search, the plain GA, CMA-ES).",
)
@click.option(
    "--evals",
    "stage_evals",
    type=click.IntRange(min=1),
    default=None,
    metavar="N",
    help="Fitness evaluations per stage for a learner other than the ANM [default: the "
    "scale's adaptive cycles × 8, the ANM's warm-start budget].",
)
@click.option(
    "--limits",
    "limits_file",
    default=None,
    metavar="FILE",
    help="Safety limits (TOML, YAML or JSON): ranges of motion, peak joint speed and "
    "acceleration, fingertip workspace (docs/plan.md). Unset keys keep the defaults.",
)
@click.option(
    "--rom",
    multiple=True,
    metavar="JOINT=LO:HI",
    help="The patient's range of motion of one joint, deg (repeat for more joints).",
)
@click.option(
    "--max-speed",
    type=float,
    default=None,
    metavar="DEG_S",
    help="Peak joint speed for every joint, °/s [default 30].",
)
@click.option(
    "--max-acceleration",
    type=float,
    default=None,
    metavar="DEG_S2",
    help="Peak joint acceleration for every joint, °/s² [default 60].",
)
@click.option(
    "--workspace",
    multiple=True,
    metavar="AXIS=LO:HI",
    help="The fingertip's workspace along x, y or z of the arm frame, m.",
)
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True)
@click.option("--out", "out", required=True, metavar="DIR", help="Folder for the plan's files.")
@click.option("--no-plot", is_flag=True, help="Skip the figures, animations and plan.html.")
def plan_command(
    patient,
    movement,
    side,
    k,
    scale,
    trsp,
    stage_input,
    warm_start,
    learner,
    stage_evals,
    limits_file,
    rom,
    max_speed,
    max_acceleration,
    workspace,
    seed,
    out,
    no_plot,
) -> int:
    """A progressive rehabilitation plan for one patient, checked and retimed for our arm.

    Matches the patient to the nearest healthy LnFwr compensatory movement (Table 20), learns
    K + 1 stages from the patient's movement to that participant's normal movement, keeps each
    stage's joint angles inside the patient's range of motion, retimes them under the speed
    and acceleration limits, replays them on the MuJoCo arm, and writes per stage the
    trajectories, the angles (CSV, JSON), a ROS 2 JointTrajectory (JSON, YAML) and an
    animation; plus arm.urdf, plan.md, plan.json and plan.html.

    Exit status: 0 when every stage passed the limit checks; 3 when at least one stage was
    refused (the rest of the plan is written, and plan.md says which, where and by how much);
    2 on bad input.
    """
    if k < 1:
        raise OptionError(
            f"--stages {k}: give K ≥ 1 intermediate trajectories (the paper uses 2); with none "
            f"the plan would be single-stage adaptive learning"
        )
    sc = get_scale(scale)
    check_learner(learner)
    limits = _limits(limits_file, rom, max_speed, max_acceleration, workspace)
    folder = _trsp_write_guard(out)
    console = Console()
    t0 = time.perf_counter()
    ds, info, flag = _toronto_dataset(trsp, console)
    t1 = time.perf_counter()
    source = prepare_plan(ds, patient, movement, side)
    t2 = time.perf_counter()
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
        learner=learner,
        stage_evals=stage_evals,
        limits=limits,
    )
    plan.settings.update({"scale": sc.name, "data": info})
    plan.timings = {"data_s": t1 - t0, "match_s": t2 - t1, **plan.timings}
    command = (
        f"anmrehab plan --patient {source.patient} --movement {source.movement} --side "
        f"{source.side} --stages {k} --scale {sc.name}"
        + (f" --trsp {trsp}" if trsp else "")
        + f" --stage-input {stage_input} --warm-start {warm_start} --learner {learner}"
        + (f" --evals {stage_evals}" if stage_evals else "")
        + (f" --limits {limits_file}" if limits_file else "")
        + "".join(f" --rom {r}" for r in rom)
        + (f" --max-speed {max_speed:g}" if max_speed is not None else "")
        + (f" --max-acceleration {max_acceleration:g}" if max_acceleration is not None else "")
        + "".join(f" --workspace {w}" for w in workspace)
        + f" --seed {seed} --out {out}"
    )
    try:
        written = write_plan(plan, folder, banner=flag, command=command, figure=not no_plot)
    except OSError as exc:
        raise OptionError(
            f"--out {out}: cannot write {exc.filename or 'there'} ({exc.strerror or exc})"
        ) from None
    spent = "cycles" if learner == "anm" else "evaluations"
    table = Table(title=f"{source.patient} {source.task} → {source.healthy}'s normal movement")
    for col in (
        "stage",
        "target",
        spent,
        "final DTW",
        "path error (cm)",
        "reach",
        "checks",
        "duration (s)",
        "peak °/s",
        "replay err (cm)",
    ):
        table.add_column(col, justify="left" if col in ("stage", "target", "checks") else "right")
    rows = stage_rows(plan)
    for r in rows:
        bad = r["unreachable_points"]
        table.add_row(
            str(r["stage"]),
            r["target"],
            str(r[spent]),
            f"{r['final_dtw']:.3f}",
            f"{r['path_error_mean_cm']:.1f} / {r['path_error_max_cm']:.1f}",
            f"{r['points'] - bad}/{r['points']}",
            "passed" if r["accepted"] else "[bold red]refused[/]",
            f"{r['learned_duration_s']:.2f}"
            + ("" if r["retimed_duration_s"] is None else f" → {r['retimed_duration_s']:.2f}"),
            "–" if r["peak_speed_deg_s"] is None else f"{r['peak_speed_deg_s']:.1f}",
            "–" if r["replay_error_max_cm"] is None else f"{r['replay_error_max_cm']:.2f}",
        )
    console.print(table)
    tm = plan.timings
    console.print(
        f"wrote {len(written)} files to {folder} (plan.md, plan.html) in "
        f"{time.perf_counter() - t0:.1f} s: "
        + ", ".join(f"{k.removesuffix('_s')} {v:.1f} s" for k, v in tm.items())
    )
    refused = [r for r in rows if not r["accepted"]]
    for r in refused:
        click.echo(
            f"anmrehab: refused: stage {r['stage']} ({r['target']}): {r['refusal']}", err=True
        )
    return EXIT_REFUSED if refused else 0
