"""The chain executor: a :class:`RunSpec` → :func:`execute` → a JSON-ready record.

:func:`execute` walks the spec's stages in order. Each stage builds its task (the spec's task
factory), starts from scratch or from the end state of the stage it follows (``after``), and
learns through the spec's engine:

- ``"anm"``: :class:`anmrehab.anm.ANM` itself. A stage that follows another starts from a copy
  of that stage's whole end state (genomes, spike cache, masks, elite and the generator's
  state: what a checkpoint holds) and switches task (docs/model.md §8): the carry-over DTW is
  recorded. It learns ``budget`` cycles, or until its stop rule says stop.
- ``"learner"``: a learner of :mod:`anmrehab.baselines` with a budget of fitness evaluations;
  a stage that follows another is its warm start (``start=``).

A record holds, per stage, the best DTW after every cycle (or evaluation) as change points, the
first and final DTW, the carry-over and best-constant DTWs and the learned trajectory; wall
times are kept apart (``timing``, ``elapsed_s``), so the rest of a record depends on the spec
alone.
"""

from __future__ import annotations

import copy
import json
import math
import time
from collections.abc import Callable

import numpy as np

from anmrehab import __version__
from anmrehab.anm import ANM, ANMParams
from anmrehab.baselines import make_learner
from anmrehab.experiments.framework.history import encode_history
from anmrehab.experiments.framework.spec import RunSpec, Stage, stream_rng
from anmrehab.experiments.framework.tasks import make_task, resolve
from anmrehab.metrics import r2_score
from anmrehab.rehab.progressive import learn_stage

__all__ = ["RECORD_FORMAT", "execute", "run_chain"]

#: Version of the run-record layout; a run folder with other records refuses to mix them.
RECORD_FORMAT = 2


def run_chain(stages, run_stage: Callable) -> list:
    """Run ``stages`` in order: ``run_stage(index, stage, start)`` returns ``(result, end)``,
    where ``start`` is None for a stage from scratch, else the ``end`` of stage ``after``.
    Only the ends a later stage needs are kept. Returns the results."""
    needed = {st.after for st in stages if st.after is not None}
    ends: dict[int, object] = {}
    results = []
    for i, stage in enumerate(stages):
        start = None if stage.after is None else ends[stage.after]
        result, end = run_stage(i, stage, start)
        results.append(result)
        if i in needed:
            ends[i] = end
    return results


def _stage_task(spec: RunSpec, stage: Stage, previous_output):
    inp = resolve(spec, stage.input, previous_output)
    tgt = resolve(spec, stage.target, previous_output)
    return make_task(spec, inp, tgt, stage.label or f"{stage.input}->{stage.target}")


def _common(stage: Stage, task, history, carry, output) -> dict:
    h = np.asarray(history, dtype=np.float64)
    return {
        "label": stage.label,
        "input": stage.input,
        "target": stage.target,
        "after": stage.after,
        "carry_over": carry,
        "best_constant": float(task.best_constant_dtw()),
        "history": encode_history(h.tolist()),
        "first": float(h[0]) if h.size else math.nan,
        "final": float(h[-1]) if h.size else math.nan,
        "output": np.round(output, 6).tolist(),
    }


# ----------------------------------------------------------------------------- the ANM
def _anm_stage(spec: RunSpec, stage: Stage, start: ANM | None, walls: list):
    task = _stage_task(spec, stage, None if start is None else start.best_output())
    if start is None:
        rng = stream_rng(spec.seed, stage.stream or spec.rng_stream)
        anm = ANM(task, spec.params, rng=rng)
        carry = None
    else:
        state = copy.deepcopy(start.state)
        if stage.stream:
            state.rng = stream_rng(spec.seed, stage.stream)
        anm = ANM(task, spec.params, state=state, transfer=True)
        carry = float(anm.state.carry_over[-1][1])
    st = anm.state
    begin, cycle0 = len(st.history_fitness), st.cycle
    t0 = time.perf_counter()
    snaps, stopped = {}, "budget"
    if stage.stop is not None:
        _, stopped, _ = learn_stage(anm, stop=stage.stop)
    else:
        done = 0
        for point in sorted(set(stage.snapshots) | {stage.budget}):
            anm.run(point - done)
            done = point
            if point in stage.snapshots:
                out = anm.best_output()
                snaps[str(point)] = {
                    "dtw": float(st.elite_fitness),
                    "r2": float(r2_score(task.target, out)),
                    "output": np.round(out, 6).tolist(),
                }
    walls.append(time.perf_counter() - t0)
    hist = st.history_fitness[begin:]
    rec = _common(stage, task, hist, carry, anm.best_output())
    rec.update(cycles=len(hist), start_cycle=int(cycle0), stopped=stopped, snapshots=snaps)
    return rec, anm


# ----------------------------------------------------------------------------- baselines
def _info(info: dict) -> dict:
    out = {}
    for k, v in info.items():
        if k == "unreachable":
            out["unreachable"] = len(v)
        elif isinstance(v, int | float | str | bool) or v is None:
            out[k] = v
    return out


def build_learner(spec: RunSpec):
    """The spec's baselines learner, built with its options (ANM parameters as a dict)."""
    kw = json.loads(spec.options)
    if "params" in kw:
        kw["params"] = ANMParams.from_dict(kw["params"])
    return make_learner(spec.learner, **kw)


def _learner_stage(spec: RunSpec, learner, stage: Stage, start, walls: list):
    task = _stage_task(spec, stage, None if start is None else start.output)
    rng = stream_rng(spec.seed, stage.stream or spec.rng_stream)
    h = learner.run(task, stage.budget, rng, start=start)
    walls.append(h.wall_s)
    rec = _common(stage, task, h.best, h.carry_over, h.output)
    rec.update(
        budget=int(stage.budget), n_evals=h.n_evals, wall_s=round(h.wall_s, 4), info=_info(h.info)
    )
    return rec, h


# ----------------------------------------------------------------------------- its cost
def time_per_unit(spec: RunSpec, seconds: float = 0.3) -> tuple[float, int]:
    """Seconds a cycle (the ANM) or an evaluation (another learner) of ``spec``'s first stage
    takes here, measured for about ``seconds`` after one untimed cycle or a few evaluations
    (in which numba compiles the kernels); and on how many. Nothing is recorded."""
    stage = spec.stages[0]
    task = _stage_task(spec, stage, None)
    rng = stream_rng(spec.seed, stage.stream or spec.rng_stream)
    if spec.engine == "anm":
        anm = ANM(task, spec.params, rng=rng)
        anm.step()  # not timed: numba compiles the kernels in the first cycle (fresh install)
        t0, n = time.perf_counter(), 0
        while n < min(stage.budget, 200) and (n == 0 or time.perf_counter() - t0 < seconds):
            anm.step()
            n += 1
        return (time.perf_counter() - t0) / n, n
    learner = build_learner(spec)
    learner.run(task, min(stage.budget, 8), stream_rng(spec.seed, "warm-up"))  # not timed
    h = learner.run(task, min(stage.budget, 64), rng)
    return h.wall_s / max(h.n_evals, 1), h.n_evals


# ----------------------------------------------------------------------------- a run
def execute(spec: RunSpec) -> dict:
    """Run ``spec`` and return its record (JSON-ready). Pure: the same spec gives the same
    ``stages`` in any process, whatever ran before; wall times are kept apart."""
    t0 = time.perf_counter()
    walls: list[float] = []
    if spec.engine == "anm":

        def run_stage(i, stage, start):
            return _anm_stage(spec, stage, start, walls)

    else:
        learner = build_learner(spec)

        def run_stage(i, stage, start):
            return _learner_stage(spec, learner, stage, start, walls)

    stages = run_chain(spec.stages, run_stage)
    return {
        "format": RECORD_FORMAT,
        "name": spec.name,
        "spec": spec.to_dict(compact=True),
        "spec_digest": spec.digest(),
        "version": __version__,
        "stages": stages,
        "timing": {"stage_wall_s": [round(w, 4) for w in walls]},
        "elapsed_s": round(time.perf_counter() - t0, 3),
    }
