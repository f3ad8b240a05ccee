"""The body of ``anmrehab plan``."""

from __future__ import annotations

import time
import warnings

import click
import numpy as np
from rich.console import Console
from rich.progress import TextColumn, TimeElapsedColumn
from rich.table import Table

from anmrehab.anm.memory import memory_estimate
from anmrehab.baselines.cmaes import require_cma
from anmrehab.cli.run.data import toronto_dataset
from anmrehab.cli.run.progress import Display
from anmrehab.errors import OptionError
from anmrehab.experiments.scales import SCALES
from anmrehab.folders import check_output, folder_error
from anmrehab.rehab.limits import (
    AXES,
    LimitsError,
    default_limits,
    load_limits,
    parse_quantity,
)
from anmrehab.rehab.plan import check_learner, make_plan, prepare_plan
from anmrehab.rehab.plan_output import EXIT_REFUSED, stage_rows, write_plan
from anmrehab.resources import check_memory

COMMAND = "anmrehab plan"
#: More intermediate trajectories than this draws a warning (the paper uses 2).
MANY_STAGES = 10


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


def plan(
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
    force,
) -> int:
    if k < 1:
        raise OptionError(
            f"--stages {k}: give K ≥ 1 intermediate trajectories (the paper uses 2); with none "
            f"the plan would be single-stage adaptive learning"
        )
    if k > MANY_STAGES:
        warnings.warn(
            f"--stages {k}: the plan learns {k + 1} stages one after the other and writes up "
            f"to {(k + 1) * (6 if no_plot else 8) + 12:,} files (the paper uses 2 "
            f"intermediate trajectories); expect it to take {k + 1} times one stage's time",
            stacklevel=1,
        )
    sc = SCALES.get_scale("toronto", scale)
    check_learner(learner)
    if learner == "cmaes":
        require_cma()
    limits = _limits(limits_file, rom, max_speed, max_acceleration, workspace)
    folder = check_output(out, COMMAND, force=force, inputs=[trsp, limits_file])
    console = Console()
    t0 = time.perf_counter()
    ds, info, flag = toronto_dataset(trsp, console)
    t1 = time.perf_counter()
    source = prepare_plan(ds, patient, movement, side)
    for w in source.warnings:
        warnings.warn(f"{w} (noted in plan.md)", stacklevel=1)
    t2 = time.perf_counter()
    console.print(
        f"{source.patient} {source.task}: nearest healthy LnFwr movement {source.healthy} "
        f"(distance {source.distance:.3f}); learning {k + 1} stages at scale {sc.name}"
    )
    n = source.patient_movement.n
    check_memory(
        memory_estimate(sc.params(), n, n),
        what=f"learning the plan's stages at scale {sc.name}",
        fix="use another scale",
    )
    display = Display(
        Console(stderr=True),
        [
            TextColumn("[bold]plan: cycle {task.completed:,.0f}"),
            TextColumn("best DTW {task.fields[best]:.4f}"),
            TimeElapsedColumn(),
        ],
        lambda f: f"plan: cycle {f['completed']:,}, best DTW {f['best']:.4f}",
        total=None,
        best=float("nan"),
    )

    def on_cycle(anm):
        display.update(completed=anm.state.cycle, best=anm.state.elite_fitness)

    with display:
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
            callback=on_cycle,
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
        raise folder_error("--out", out, exc) from None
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
    html = any(str(w).endswith("plan.html") for w in written)
    main_files = "plan.md, plan.html" if html else "plan.md"
    console.print(
        f"wrote {len(written)} files to {folder} ({main_files}) in "
        f"{time.perf_counter() - t0:.1f} s: "
        + ", ".join(f"{k.removesuffix('_s')} {v:.1f} s" for k, v in tm.items())
    )
    refused = [r for r in rows if not r["accepted"]]
    for r in refused:
        click.echo(
            f"anmrehab: refused: stage {r['stage']} ({r['target']}): {r['refusal']}", err=True
        )
    return EXIT_REFUSED if refused else 0
