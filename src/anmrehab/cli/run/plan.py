"""The body of ``anmrehab plan``: builds the one :class:`~anmrehab.plan.request.settings.
PlanRequest`, gathers the source, makes and writes the plan, prints its table."""

from __future__ import annotations

import shlex
import time
import warnings

import click
from rich.console import Console
from rich.progress import TextColumn, TimeElapsedColumn

from anmrehab.anm.memory import memory_estimate
from anmrehab.cli.run.data import toronto_dataset
from anmrehab.cli.run.progress import Display
from anmrehab.errors import OptionError
from anmrehab.experiments.scales import SCALES
from anmrehab.folders import check_output, folder_error
from anmrehab.plan.make import make_plan
from anmrehab.plan.model import plan_words
from anmrehab.plan.request.limits import AXES, check_limits, load_limits, resolve_limits
from anmrehab.plan.request.schema import build
from anmrehab.plan.request.settings import PlanRequest, RecordingsSource, TRSPSource
from anmrehab.plan.request.units import LimitsError
from anmrehab.plan.source.recordings import prepare_recordings
from anmrehab.plan.source.trsp import prepare_trsp
from anmrehab.plan.views.console import stage_table
from anmrehab.plan.write import EXIT_REFUSED, write_plan
from anmrehab.resources import check_memory

COMMAND = "anmrehab plan"
#: More intermediate trajectories than this draws a warning (the paper uses 2).
MANY_STAGES = 10


def _range(text: str, option: str) -> tuple[str, list[str]]:
    """``NAME=LO:HI`` → (NAME, [LO, HI]); the values are checked by the limits schema."""
    name, eq, rest = text.partition("=")
    lo, colon, hi = rest.partition(":")
    if not (eq and colon and name.strip()):
        raise LimitsError(f"{option} {text!r}: write NAME=LO:HI, e.g. {option} elbow=10:120")
    return name.strip(), [lo.strip(), hi.strip()]


def _limits(path, rom, max_speed, max_acceleration, max_jerk, rom_margin, tolerance, workspace):
    """The limits: the defaults, then the file, then the options (one schema for both)."""
    given: dict = {}
    for key, value in (("max_speed", max_speed), ("max_acceleration", max_acceleration),
                       ("max_jerk", max_jerk), ("rom_margin", rom_margin)):  # fmt: skip
        if value is not None:
            given[key] = value
    if tolerance is not None:
        t = str(tolerance).strip()
        given["tolerance"] = f"{t} cm" if t.replace(".", "", 1).isdigit() else t
    for r in rom:
        name, pair = _range(r, "--rom")
        given.setdefault("joints", {})[name] = {"range": pair}
    for w in workspace:
        axis, pair = _range(w, "--workspace")
        if axis not in AXES:
            raise LimitsError(f"--workspace {w!r}: the axis must be x, y or z")
        given.setdefault("workspace", {})[axis] = pair
    layers = []
    if path:
        layers.append((load_limits(path), str(path)))
    if given:
        layers.append((check_limits(given, "command line"), "command line"))
    return resolve_limits(*layers)


def _source_spec(patient, movement, side, trsp, patient_file, healthy, marker, units):
    if patient_file is not None:
        if patient is not None or movement is not None or trsp is not None:
            raise OptionError(
                "--patient-file plans from recordings: leave out --patient, --movement and "
                "--trsp (those name a TRSP patient)"
            )
        if not healthy:
            raise OptionError(
                "--patient-file needs the healthy recordings to match against: "
                "--healthy NAME=COMPENSATORY,NORMAL (repeat for each participant)"
            )
        values = {"patient": patient_file, "healthy": tuple(healthy), "side": side,
                  "marker": marker, "units": units or "m"}  # fmt: skip
        return build(RecordingsSource, values)
    if patient is None or movement is None:
        raise OptionError(
            "give a TRSP patient (--patient and --movement) or a recording (--patient-file "
            "with --healthy)"
        )
    if healthy or marker is not None:
        raise OptionError("--healthy and --marker go with --patient-file, not --patient")
    return build(TRSPSource, {"patient": patient, "movement": movement, "side": side,
                              "root": trsp})  # fmt: skip


_OPTION = {"k": "stages", "limits_file": "limits", "stage_evals": "evals"}


def _command(params: dict) -> str:
    """The command that makes this plan again, options in a fixed order."""
    argv = ["anmrehab", "plan"]
    for name, value in params.items():
        option = "--" + _OPTION.get(name, name).replace("_", "-")
        if name == "out":
            continue
        if isinstance(value, tuple):
            for v in value:
                argv += [option, str(v)]
        elif isinstance(value, bool):
            argv += [option] if value else []
        elif value is not None:
            argv += [option, str(value)]
    return shlex.join([*argv, "--out", str(params["out"])])


def plan(
    patient, movement, side, patient_file, healthy, marker, units, k, scale, trsp,
    stage_input, warm_start, learner, stage_evals, limits_file, rom, max_speed,
    max_acceleration, max_jerk, rom_margin, tolerance, workspace, seed, out, no_plot, force,
) -> int:  # fmt: skip
    t0 = time.perf_counter()
    spec = _source_spec(patient, movement, side, trsp, patient_file, healthy, marker, units)
    sc = SCALES.get_scale("toronto", scale)
    limits = _limits(limits_file, rom, max_speed, max_acceleration, max_jerk, rom_margin,
                     tolerance, workspace)  # fmt: skip
    request = build(
        PlanRequest,
        {"source": spec, "k": k, "scale": sc.name, "params": sc.params(), "stop": sc.stop,
         "warm_cycles": sc.adaptive_cycles, "stage_input": stage_input,
         "warm_start": warm_start, "learner": learner, "stage_evals": stage_evals,
         "seed": seed, "limits": limits},
    )  # fmt: skip
    request.record.require()
    if k > MANY_STAGES:
        warnings.warn(
            f"--stages {k}: the plan learns {k + 1} stages one after the other and writes up "
            f"to {(k + 1) * (6 if no_plot else 8) + 12:,} files (the paper uses 2 "
            f"intermediate trajectories); expect it to take {k + 1} times one stage's time",
            stacklevel=1,
        )
    inputs = [trsp, limits_file]
    if isinstance(spec, RecordingsSource):
        inputs += [spec.patient, *(f for h in spec.healthy for f in h.partition("=")[2].split(","))]
    folder = check_output(out, COMMAND, force=force, inputs=inputs)
    console = Console()
    flag, info = None, None
    t1 = time.perf_counter()
    if isinstance(spec, TRSPSource):
        ds, info, flag = toronto_dataset(trsp, console)
        t1 = time.perf_counter()
        source = prepare_trsp(ds, spec, metric=request.metric, bounds_scope=request.bounds_scope)
    else:
        source = prepare_recordings(spec, metric=request.metric)
        info = {"recordings": [spec.patient, *spec.healthy]}
    for w in source.warnings:
        warnings.warn(f"{w} (noted in plan.md)", stacklevel=1)
    t2 = time.perf_counter()
    console.print(
        f"{source.patient} {source.task}: nearest healthy movement {source.healthy} "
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
        made = make_plan(source, request, callback=on_cycle)
    made.settings.update({"scale": sc.name, "data": info})
    made.timings = {"data_s": t1 - t0, "match_s": t2 - t1, **made.timings}
    command = _command(click.get_current_context().params)
    try:
        written = write_plan(made, folder, banner=flag, command=command, figure=not no_plot)
    except OSError as exc:
        raise folder_error("--out", out, exc) from None
    console.print(stage_table(made))
    for line in plan_words(made).values():
        console.print(line, soft_wrap=True)
    tm = made.timings
    html = any(str(w).endswith("plan.html") for w in written)
    main_files = "plan.md, plan.html" if html else "plan.md"
    console.print(
        f"wrote {len(written)} files to {folder} ({main_files}) in "
        f"{time.perf_counter() - t0:.1f} s: "
        + ", ".join(f"{k.removesuffix('_s')} {v:.1f} s" for k, v in tm.items())
    )
    refused = [r for r in made.facts if not r["accepted"]]
    for r in refused:
        click.echo(
            f"anmrehab: refused: stage {r['stage']} ({r['target']}): {r['refusal']}", err=True
        )
    return EXIT_REFUSED if refused else 0
