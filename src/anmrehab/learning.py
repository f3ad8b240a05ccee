"""One learning run written to a folder: the engine behind ``anmrehab learn``.

A run folder holds (every file written atomically):

- ``run.json``: seed, parameters, version, task, inputs, status, wall time and the headline
  figures (first and final DTW, improvement rate, best-constant DTW, carry-over DTW);
- ``history.csv``: ``cycle,best_dtw,level``, one row per cycle (cycle 1 is the first);
- ``learned.csv``: the learned trajectory (``t,x,y,z``); for the arm also ``angles.csv``;
- ``checkpoint.npz``: the learner's whole state (see :mod:`anmrehab.anm.checkpoint`);
- ``learning.png``: the learning curve, and the target against the learned trajectory in 3-D.

An interrupt (Ctrl-C) is deferred to the end of the running cycle; the folder is then saved
as it stands, with ``status: "interrupted"``, and :func:`resume_run` carries on from there with
a history identical to an uninterrupted run.
"""

from __future__ import annotations

import contextlib
import csv
import io
import math
import os
import platform
import shutil
import signal
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from anmrehab import __version__
from anmrehab.anm import ANM, ANMParams
from anmrehab.anm.checkpoint import read_meta
from anmrehab.anm.memory import memory_estimate
from anmrehab.atomic import atomic_write_json, atomic_write_text
from anmrehab.data.reading import check_input_file
from anmrehab.data.trajectory import Trajectory, read_csv, write_csv
from anmrehab.errors import CheckpointError, OptionError, WriteError
from anmrehab.folders import check_output, check_resume, make_output, note_written, release
from anmrehab.metrics import improvement_rate
from anmrehab.provenance import collect
from anmrehab.report.plots import plot_learning
from anmrehab.resources import check_memory, check_time
from anmrehab.schema.files import RunJson, parse_json, read_json
from anmrehab.tasks import make_task

__all__ = ["COMMAND", "RunResult", "check_fits", "default_params", "learn_run", "resume_run"]

COMMAND = "anmrehab learn"
#: The largest run.json ``--resume`` reads (one holds a few KiB).
MAX_RUN_JSON_BYTES = 16 << 20
#: The largest checkpoint ``--init`` reads (the paper's configuration saves about 100 KiB).
MAX_CHECKPOINT_BYTES = 1 << 30
RUN_JSON = "run.json"
CHECKPOINT = "checkpoint.npz"
#: Seconds of the first cycles timed, before anything is written, for the time estimate.
CALIBRATION_S = 0.3


def default_params(kind: str) -> ANMParams:
    """The paper's configuration for a task kind: 32 neurons (4 groups) for the arm, 33 (3 groups)
    for Cartesian trajectories (docs/model.md §1)."""
    return ANMParams(neurons_per_subnet=32 if kind == "arm" else 33)


@dataclass
class RunResult:
    out: Path
    status: str  # "done" or "interrupted"
    cycles: int
    first_dtw: float
    final_dtw: float
    best_constant_dtw: float
    carry_over_dtw: float | None
    wall_time_s: float

    @property
    def improvement_rate(self) -> float:
        return improvement_rate(self.first_dtw, self.final_dtw)


class _DeferredInterrupt:
    """Turn SIGINT (Ctrl-C) and SIGTERM (``kill``) into a flag checked between cycles (main
    thread only)."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self):
        self.hit = False
        self._old = {}

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            self._old = {s: signal.signal(s, self._handler) for s in self.SIGNALS}
        return self

    def _handler(self, signum, frame):
        if self.hit:  # a second Ctrl-C: stop at once
            raise KeyboardInterrupt
        self.hit = True

    def __exit__(self, *exc):
        for signum, handler in self._old.items():
            signal.signal(signum, handler)
        return False


def _history_csv(anm: ANM) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["cycle", "best_dtw", "level"])
    for i, (f, lvl) in enumerate(zip(anm.state.history_fitness, anm.state.history_level)):
        w.writerow([i + 1, repr(float(f)), lvl])
    return buf.getvalue()


def _write_outputs(out: Path, anm: ANM, meta: dict, *, plot: bool) -> None:
    task = anm.task
    learned = anm.best_output()
    dt = meta.get("target_dt", 0.3)
    write_csv(Trajectory(learned, dt, "learned"), out / "learned.csv")
    if meta["task"] == "arm":
        seqs = anm.best_sequences()
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(["t", "motor1_shrug", "motor2_swing", "motor3_side_lift", "motor4_up_lift"])
        for k in range(seqs.shape[1]):
            w.writerow([repr(k * dt)] + [repr(float(v)) for v in seqs[:, k]])
        atomic_write_text(out / "angles.csv", buf.getvalue())
    atomic_write_text(out / "history.csv", _history_csv(anm))
    anm.save(out / CHECKPOINT)
    atomic_write_json(out / RUN_JSON, meta)
    if plot and anm.state.history_fitness:
        plot_learning(
            out / "learning.png",
            anm.state.history_fitness,
            task.target,
            learned,
            best_constant=meta["best_constant_dtw"],
            title=meta["title"],
        )
    note_written(out, COMMAND)


def check_fits(params: ANMParams, task) -> None:
    """Refuse, before any array is made, a learner too large for this machine's memory."""
    check_memory(
        memory_estimate(params, task.input_points.shape[0], task.n_out),
        what=f"learning with neurons_per_subnet={params.neurons_per_subnet}, n_subnets="
        f"{params.n_subnets}, grid={params.grid}, tail_steps={params.tail_steps} on "
        f"{task.n_out} points",
        fix="lower those parameters (--set NAME=VALUE) or use shorter trajectories",
    )


def _init_params(init, kind: str, task) -> ANMParams:
    """The parameters of checkpoint ``init``, after checking it can start a ``kind`` task."""
    try:
        check_input_file(
            init, max_bytes=MAX_CHECKPOINT_BYTES, raise_with="give a checkpoint.npz of a run"
        )
    except ValueError as exc:
        raise CheckpointError(f"--init {init}: {exc}") from None
    try:
        stored = ANMParams.from_dict(read_meta(init)["params"])
    except OptionError as exc:
        raise CheckpointError(f"--init {init}: the checkpoint's parameters: {exc}") from None
    beside = Path(init).parent / RUN_JSON
    try:  # the kind of task the checkpoint's run learned, if its run.json says
        saved_kind = parse_json(beside.read_bytes(), RunJson).task if beside.is_file() else None
    except (OSError, ValueError):
        saved_kind = None
    if saved_kind not in (None, kind):
        why = f"a {saved_kind} run, by the {RUN_JSON} beside it"
    elif stored.neurons_per_subnet % task.n_groups:
        why = (
            f"its {stored.neurons_per_subnet} neurons per subnet do not split into this {kind} "
            f"task's {task.n_groups} output groups"
        )
    else:
        return stored
    other = saved_kind or ("cartesian" if kind == "arm" else "arm")
    article = "an" if kind == "arm" else "a"
    raise CheckpointError(
        f"--init {init}: this checkpoint is for another task ({why}); a checkpoint starts "
        f"only a task of its own kind: use --task {other}, or a checkpoint of {article} {kind} "
        f"run"
    )


def check_fires(anm: ANM) -> None:
    """Refuse a learner none of whose neurons fires on the task's input: every output would be
    the silent one, and no cycle could change it (degenerate automata, e.g. thresholds that no
    energy reaches)."""
    if not anm.state.raster.any():
        p = anm.params
        raise OptionError(
            f"no neuron of the {p.n_subnets}×{p.neurons_per_subnet} initial population fires on "
            f"this input with these parameters (thresholds {list(p.thresholds)}, energies "
            f"{list(p.energies)}, refractory_neuron {p.refractory_neuron}): learning could "
            f"not change the output; lower thresholds or refractory_neuron, or raise energies "
            f"or n_readin"
        )


#: Cycles after which the time estimate is made, if :data:`CALIBRATION_S` has not passed.
CALIBRATION_CYCLES = 50


class _Estimate:
    """The time estimate of a run (:func:`anmrehab.resources.check_time`), made once on its
    first cycles (the very first left out when there are more: numba compiles the kernels
    then, on a fresh install tens of seconds), before anything is written: after
    :data:`CALIBRATION_S` seconds or :data:`CALIBRATION_CYCLES` cycles, or before the first
    write, whichever comes first."""

    def __init__(self, what: str, go_ahead: bool, checked: Callable[[], object] | None = None):
        self.what, self.go_ahead, self.done = what, go_ahead, False
        self._checked = checked

    def due(self, elapsed: float, cycles: int) -> bool:
        return not self.done and (
            self.go_ahead or elapsed >= CALIBRATION_S or cycles >= CALIBRATION_CYCLES
        )

    def check(self, elapsed: float, cycles: int, left: int) -> None:
        if self.done or cycles < 1:
            return
        self.done = True
        per_cycle = elapsed / cycles
        check_time(
            per_cycle * left,
            what=self.what,
            basis=f"{per_cycle * 1e3:,.2f} ms a cycle, measured on the first {cycles:,}",
            fix="lower --cycles",
            go_ahead=self.go_ahead,
        )
        if self._checked is not None:
            self._checked()


def _finite(x):
    return None if x is None or not math.isfinite(x) else float(x)


def learn_run(
    input_path,
    target_path,
    *,
    kind: str,
    cycles: int,
    seed: int,
    out,
    params: ANMParams | None = None,
    init=None,
    progress: Callable[[int, int, float, float], None] | None = None,
    checkpoint_every: int = 200,
    plot: bool = True,
    max_rows: int | None = None,
    force: bool = False,
    go_ahead: bool = False,
    checked: Callable[[], object] | None = None,
    output_range: str | None = None,
) -> RunResult:
    """Learn ``target`` from ``input`` for ``cycles`` cycles and write the run folder ``out``.

    ``output_range`` (a Cartesian task's :class:`~anmrehab.tasks.OutputRange`, short form, e.g.
    ``"residual:0.05"``) is recorded resolved, so that a resumed run has the same range.

    With ``init`` (a checkpoint path) the learner starts from that saved state on this task:
    transfer learning. ``progress(cycle, total, best_dtw, cycles_per_second)`` is called after
    each cycle. Before any work the folder is checked (:func:`anmrehab.folders.check_output`:
    ``force`` writes into a folder holding other files), the inputs are read (at most
    ``max_rows`` rows each), the learner's memory is estimated (:func:`check_fits`), a
    population none of whose neurons fires is refused (:func:`check_fires`), and a run
    whose first cycles say it would take hours is refused unless ``go_ahead``; ``checked()``
    is called once that estimate has passed (the command line starts its display then).
    """
    if cycles < 1:
        raise OptionError(f"--cycles must be ≥ 1, got {cycles}")
    out = check_output(out, COMMAND, force=force, inputs=[input_path, target_path, init])
    if (out / RUN_JSON).exists():
        raise OptionError(
            f"--out {out}: already holds a run; continue it with --resume {out}, or give "
            f"another --out folder"
        )
    inp = read_csv(input_path, max_rows=max_rows)
    tgt = read_csv(target_path, max_rows=max_rows)
    task = make_task(kind, inp, tgt, name=Path(target_path).stem, output_range=output_range)
    if init is not None:
        stored = _init_params(init, kind, task)
        check_fits(stored, task)
        anm = ANM.load(init, task, params, transfer=True)
    else:
        check_fits(params or default_params(kind), task)
        anm = ANM(task, params or default_params(kind), seed=seed)
    check_fires(anm)
    carry = anm.state.carry_over[-1][1] if anm.state.carry_over else None
    meta = {
        "anmrehab_version": __version__,
        "status": "running",
        "task": kind,
        "output_range": str(getattr(task, "output_range", "bounds")),
        "title": f"{kind} task: {Path(input_path).name} → {Path(target_path).name}",
        "input": str(Path(input_path).resolve()),
        "target": str(Path(target_path).resolve()),
        "target_dt": tgt.dt,
        "seed": None if init is not None else seed,  # a transfer continues the saved stream
        "init": None if init is None else str(Path(init).resolve()),
        "cycles": int(cycles),
        "cycles_done": 0,
        "start_cycle": int(anm.state.cycle),
        "params": anm.params.to_dict(),
        "params_digest": anm.params.digest(),
        "best_constant_dtw": float(task.best_constant_dtw()),
        "carry_over_dtw": _finite(carry),
        "wall_time_s": 0.0,
        "machine": {
            "python": platform.python_version(),
            "platform": platform.platform(),
            "processor": platform.machine(),
        },
        "provenance": collect(
            f"{COMMAND} --input {Path(input_path).name} --target {Path(target_path).name} "
            f"--task {kind} --seed {seed} --cycles {int(cycles)} --out DIR",
            [seed],
        ).to_dict(),
    }
    estimate = _Estimate(f"learning {cycles:,} cycles", go_ahead, checked)
    return _drive(anm, out, meta, progress, checkpoint_every, plot, estimate, make_output)


def resume_run(
    out,
    *,
    cycles: int | None = None,
    progress: Callable[[int, int, float, float], None] | None = None,
    checkpoint_every: int = 200,
    plot: bool = True,
    max_rows: int | None = None,
    go_ahead: bool = False,
    checked: Callable[[], object] | None = None,
) -> RunResult:
    """Continue the run in folder ``out`` (interrupted, or done and extended with ``cycles``);
    the folder must be one :func:`learn_run` wrote, and writable. The rest is refused if its
    first cycles say it would take hours, unless ``go_ahead`` (``checked`` as in
    :func:`learn_run`)."""
    out = check_resume(out, COMMAND)
    meta = read_json(
        out / RUN_JSON,
        RunJson,
        what=f"the record of an `{COMMAND}` run",
        fix="the run cannot be continued: start a new one with --out",
        max_bytes=MAX_RUN_JSON_BYTES,
    ).model_dump()
    if cycles is not None:
        if cycles < meta["cycles_done"]:
            raise OptionError(
                f"--cycles {cycles} is fewer than the {meta['cycles_done']} already done"
            )
        meta["cycles"] = int(cycles)
    try:
        params = ANMParams.from_dict(meta["params"])
    except OptionError as exc:
        raise OptionError(
            f"{out / RUN_JSON}: params: {exc}; the run cannot be continued: start a new one "
            f"with --out"
        ) from None
    inp = read_csv(meta["input"], max_rows=max_rows)
    tgt = read_csv(meta["target"], max_rows=max_rows)
    task = make_task(
        meta["task"],
        inp,
        tgt,
        name=Path(meta["target"]).stem,
        warn=False,
        output_range=meta.get("output_range", "bounds"),  # absent: written before ranges
    )
    check_fits(params, task)
    anm = ANM.load(out / CHECKPOINT, task, params)
    if anm.state.cycle - meta["start_cycle"] != meta["cycles_done"]:
        meta["cycles_done"] = anm.state.cycle - meta["start_cycle"]
    left = meta["cycles"] - meta["cycles_done"]
    estimate = _Estimate(f"the {left:,} cycles left", go_ahead, checked)
    return _drive(anm, out, meta, progress, checkpoint_every, plot, estimate)


def _undo(out: Path, existed: bool, before: set[str]) -> None:
    """Remove what a run's first write put in ``out`` (and ``out``, if the run made it)."""
    for name in set(os.listdir(out)) - before:
        p = out / name
        with contextlib.suppress(OSError):
            shutil.rmtree(p) if p.is_dir() and not p.is_symlink() else p.unlink()
    if not existed:
        with contextlib.suppress(OSError):
            out.rmdir()


def _drive(
    anm: ANM,
    out: Path,
    meta: dict,
    progress,
    checkpoint_every: int,
    plot: bool,
    estimate: _Estimate,
    make_folder: Callable[[Path], object] | None = None,
) -> RunResult:
    """Run the cycles left, checkpointing; the folder is made (``make_folder``) only at the
    first write, after the time estimate, so that a run refused by it leaves nothing."""
    total = meta["cycles"]
    done = start = meta["cycles_done"]
    wall0 = meta["wall_time_s"]
    t0 = time.perf_counter()
    t1 = None  # the end of the first cycle: the estimate leaves it out (numba compiles then)
    status = "done"

    def timed() -> tuple[float, int]:
        """Seconds and cycles the estimate is made on: after the first cycle if there is more."""
        now = time.perf_counter()
        if t1 is not None and done - start >= 2:
            return now - t1, done - start - 1
        return now - t0, done - start

    def write(**kw) -> None:
        nonlocal make_folder
        estimate.check(*timed(), total - done)
        first = make_folder is not None
        if first:
            existed = out.exists()
            before = set(os.listdir(out)) if existed else set()
            make_folder(out)
            make_folder = None
        try:
            _write_outputs(out, anm, meta, **kw)
        except WriteError:
            if first:  # the run's first files: leave the folder as it was (a full disk, say)
                _undo(out, existed, before)
            raise

    with _DeferredInterrupt() as intr:
        while done < total:
            anm.step()
            done += 1
            if t1 is None:
                t1 = time.perf_counter()
            elapsed = time.perf_counter() - t0
            if done - start >= 2 or done == total:
                secs, n = timed()
                if estimate.due(secs, done - start):  # at most CALIBRATION_CYCLES in all
                    estimate.check(secs, n, total - done)
            if progress is not None:
                progress(
                    done,
                    total,
                    anm.state.elite_fitness,
                    (done - start) / max(elapsed, 1e-9),
                )
            if intr.hit:
                status = "interrupted"
                break
            if checkpoint_every and done % checkpoint_every == 0 and done < total:
                meta.update(cycles_done=done, wall_time_s=wall0 + elapsed)
                write(plot=False)
    elapsed = time.perf_counter() - t0
    hist = anm.state.history_fitness
    first = hist[meta["start_cycle"]] if len(hist) > meta["start_cycle"] else math.nan
    final = hist[-1] if hist else math.nan
    meta.update(
        status=status,
        cycles_done=done,
        wall_time_s=wall0 + elapsed,
        first_dtw=_finite(first),
        final_dtw=_finite(final),
    )
    if meta["first_dtw"] and meta["final_dtw"] is not None:
        meta["improvement_rate"] = improvement_rate(first, final)
        meta["final_over_best_constant"] = (
            final / meta["best_constant_dtw"] if meta["best_constant_dtw"] > 0 else None
        )
    if status == "interrupted":
        estimate.done = True  # an interrupted run is saved, however long the rest would take
    write(plot=plot)
    release(out)
    return RunResult(
        out,
        status,
        done,
        first,
        final,
        meta["best_constant_dtw"],
        meta["carry_over_dtw"],
        meta["wall_time_s"],
    )
