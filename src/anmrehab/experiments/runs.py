"""Runs: a pure, picklable spec → :func:`execute` → a JSON-ready record, and a resumable store.

A :class:`RunSpec` names one independent learning run: its experiment, key and seed, the ANM
parameters and a list of :class:`Stage` s. Each stage learns one Artificial World task (an input
movement and a target movement) for some cycles, either from scratch (the first stage) or from
the state another stage ended in (``after=i``): a chain of stages is adaptive learning, several
stages after the same one are branches (transfer to many targets from one source).

Determinism: the learner's generator is
``Generator(PCG64(SeedSequence([seed, stable_hash(stream)])))``, where ``stream`` defaults to
``"<experiment>/<key>"``, so a run's result depends on its spec alone, never on the order, the
executor or the number of workers. :func:`stable_hash` is SHA-256 based; Python's ``hash()``
is salted per process and is never used. A stage that starts ``after`` another copies that
stage's whole end state (genomes, spike cache, masks, elite and the generator's state), which
is exactly what a checkpoint holds, and switches task (SPEC §1.4, "Switching task").

:class:`RunStore` keeps one JSON file per finished run,
``DIR/runs/<experiment>/<key>.s<seed>.json``, written atomically, so an interrupted
reproduction resumes where it stopped.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from anmrehab import __version__
from anmrehab.anm import ANM, ANMParams
from anmrehab.atomic import atomic_write_json
from anmrehab.errors import OptionError
from anmrehab.metrics import r2_score

__all__ = [
    "RECORD_FORMAT",
    "RunSpec",
    "RunStore",
    "Stage",
    "decode_history",
    "encode_history",
    "execute",
    "run_specs",
    "spec_rng",
    "stable_hash",
]

#: Version of the run-record layout; a store with other records refuses to mix them.
RECORD_FORMAT = 1


def stable_hash(text: str) -> int:
    """A 64-bit hash of ``text`` that is the same in every process and on every machine."""
    return int.from_bytes(hashlib.sha256(text.encode("utf-8")).digest()[:8], "little")


@dataclass(frozen=True)
class Stage:
    """One task learned for ``cycles`` cycles.

    ``input`` and ``target`` name Artificial World movements (see
    :func:`anmrehab.experiments.world.trajectory`), e.g. ``"shrug+up-lift"`` or ``"random"``.
    ``after`` is None for the stage that starts from scratch (the first one), else the index of
    an earlier stage whose end state this one starts from. ``snapshots`` are cycles, counted
    within the stage, at which the learned trajectory and its R² are recorded.
    """

    input: str
    target: str
    cycles: int
    after: int | None = None
    snapshots: tuple[int, ...] = ()
    label: str = ""

    def to_dict(self) -> dict:
        return {
            "input": self.input,
            "target": self.target,
            "cycles": self.cycles,
            "after": self.after,
            "snapshots": list(self.snapshots),
            "label": self.label,
        }


@dataclass(frozen=True)
class RunSpec:
    """A pure description of one run; :func:`execute` turns it into a record."""

    experiment: str
    key: str
    seed: int
    stages: tuple[Stage, ...]
    params: ANMParams = field(default_factory=ANMParams)
    stream: str = ""  # RNG stream name; "" means "<experiment>/<key>"

    def __post_init__(self):
        if not self.stages:
            raise OptionError(f"run {self.experiment}/{self.key}: no stages")
        for i, st in enumerate(self.stages):
            if (i == 0) != (st.after is None):
                raise OptionError(
                    f"run {self.experiment}/{self.key}: stage {i}: only the first "
                    f"stage starts from scratch (after=None)"
                )
            if st.after is not None and not 0 <= st.after < i:
                raise OptionError(
                    f"run {self.experiment}/{self.key}: stage {i} starts after "
                    f"stage {st.after}, which is not an earlier stage"
                )
            if st.cycles < 1 or any(not 1 <= s <= st.cycles for s in st.snapshots):
                raise OptionError(
                    f"run {self.experiment}/{self.key}: stage {i}: cycles must be "
                    f"≥ 1 and snapshots within 1..cycles"
                )
        if isinstance(self.seed, bool) or int(self.seed) < 0:
            raise OptionError(f"seed must be a non-negative integer, got {self.seed!r}")

    @property
    def rng_stream(self) -> str:
        return self.stream or f"{self.experiment}/{self.key}"

    @property
    def name(self) -> str:
        return f"{self.experiment}/{self.key}.s{self.seed}"

    @property
    def cycles(self) -> int:
        """Total cycles of all stages (the run's cost)."""
        return sum(st.cycles for st in self.stages)

    def to_dict(self) -> dict:
        return {
            "experiment": self.experiment,
            "key": self.key,
            "seed": int(self.seed),
            "stream": self.rng_stream,
            "stages": [st.to_dict() for st in self.stages],
            "params": self.params.to_dict(),
            "params_digest": self.params.digest(),
        }

    def digest(self) -> str:
        blob = json.dumps(self.to_dict(), sort_keys=True).encode()
        return hashlib.sha256(blob).hexdigest()[:16]


def spec_rng(spec: RunSpec) -> np.random.Generator:
    """The learner's generator of ``spec``: ``SeedSequence([seed, stable_hash(stream)])``."""
    ss = np.random.SeedSequence([int(spec.seed), stable_hash(spec.rng_stream)])
    return np.random.Generator(np.random.PCG64(ss))


# ---------------------------------------------------------------------- history encoding
def encode_history(history: Sequence[float]) -> list[list]:
    """A best-so-far history as its change points ``[[index, value], ...]`` (lossless).

    Best-DTW histories are flat most of the time, so this is far smaller than the full list.
    """
    out: list[list] = []
    for i, v in enumerate(history):
        if not out or v != out[-1][1]:
            out.append([i, float(v)])
    return out


def decode_history(points: Sequence[Sequence], n: int) -> np.ndarray:
    """The full length-``n`` history back from :func:`encode_history`'s change points."""
    h = np.empty(n)
    for k, (i, v) in enumerate(points):
        end = points[k + 1][0] if k + 1 < len(points) else n
        h[int(i) : int(end)] = v
    return h


# ---------------------------------------------------------------------- execution
def _run_stage(anm: ANM, stage: Stage, task) -> dict:
    """Run one stage on ``anm`` (already on ``task``); return its part of the record."""
    st = anm.state
    start = len(st.history_fitness)
    snaps = {}
    done = 0
    for point in sorted(set(stage.snapshots) | {stage.cycles}):
        anm.run(point - done)
        done = point
        if point in stage.snapshots:
            out = anm.best_output()
            snaps[str(point)] = {
                "dtw": float(st.elite_fitness),
                "r2": float(r2_score(task.target, out)),
                "output": np.round(out, 6).tolist(),
            }
    hist = st.history_fitness[start:]
    return {
        "history": encode_history(hist),
        "first": float(hist[0]),
        "final": float(hist[-1]),
        "snapshots": snaps,
    }


def execute(spec: RunSpec) -> dict:
    """Run ``spec`` and return its record (JSON-ready; no wall-clock data inside ``stages``).

    Pure: the same spec gives the same record in any process, whatever ran before.
    """
    from anmrehab.experiments import world

    t0 = time.perf_counter()
    rng = spec_rng(spec)
    needed = {st.after for st in spec.stages if st.after is not None}
    ends: dict[int, object] = {}  # stage index -> its end state (only if a later stage needs it)
    stages = []
    anm = None
    for i, stage in enumerate(spec.stages):
        task = world.task(stage.input, stage.target, seed=spec.seed)
        if stage.after is None:
            anm = ANM(task, spec.params, rng=rng)
            carry = None
        else:
            state = copy.deepcopy(ends[stage.after])
            anm = ANM(task, spec.params, state=state, transfer=True)
            carry = float(anm.state.carry_over[-1][1])
        cycle0 = anm.state.cycle
        rec = _run_stage(anm, stage, task)
        rec.update(
            {
                "label": stage.label,
                "input": stage.input,
                "target": stage.target,
                "cycles": stage.cycles,
                "after": stage.after,
                "start_cycle": cycle0,
                "carry_over": carry,
                "best_constant": float(task.best_constant_dtw()),
            }
        )
        stages.append(rec)
        if i in needed:
            ends[i] = anm.state
    return {
        "format": RECORD_FORMAT,
        "name": spec.name,
        "spec": spec.to_dict(),
        "spec_digest": spec.digest(),
        "version": __version__,
        "stages": stages,
        "elapsed_s": round(time.perf_counter() - t0, 3),
    }


# ---------------------------------------------------------------------- the store
class RunStore:
    """Finished runs under ``root`` (``root/<experiment>/<key>.s<seed>.json``)."""

    def __init__(self, root: str | Path):
        self.root = Path(root)

    def path(self, spec: RunSpec) -> Path:
        return self.root / spec.experiment / f"{spec.key}.s{int(spec.seed)}.json"

    def load(self, spec: RunSpec) -> dict | None:
        """The stored record of ``spec``, or None if it has not finished.

        A record that exists but belongs to another spec (other parameters, stages or
        version) raises :class:`OptionError`: results made with other settings are never mixed.
        """
        p = self.path(spec)
        if not p.is_file():
            return None
        try:
            rec = json.loads(p.read_text())
        except (OSError, json.JSONDecodeError):
            return None  # unreadable: run it again (records are written atomically)
        if (
            rec.get("format") != RECORD_FORMAT
            or rec.get("spec_digest") != spec.digest()
            or rec.get("version") != __version__
        ):
            raise OptionError(
                f"{p}: this finished run was made with other settings or another anmrehab "
                f"version ({rec.get('version')}); use a new --out folder or delete the old one"
            )
        return rec

    def save(self, spec: RunSpec, record: dict) -> Path:
        return atomic_write_json(self.path(spec), record, indent=None)


def run_specs(
    specs: Iterable[RunSpec],
    executor,
    store: RunStore | None = None,
    progress: Callable[[int, int, RunSpec | None], None] | None = None,
    *,
    fn: Callable | None = None,
    priority: Callable | None = None,
) -> dict[str, dict]:
    """Execute every spec not already in ``store``; return ``{spec.name: record}``.

    Runs start in order of ``priority(spec)`` (default: longest first, ``-spec.cycles``).

    ``fn(spec) -> record`` runs one spec (default :func:`execute`); it must be a module-level
    function so process and Dask executors can send it. Specs need ``name`` and ``cycles``.

    Runs go to ``executor`` (see :mod:`anmrehab.parallel`), longest first. Each finished run is
    written to ``store`` at once, so an interruption loses only the runs in flight.
    ``progress(done, total, spec)`` is called once at the start (spec None) and after each run.
    """
    specs = list(specs)
    names = [s.name for s in specs]
    if len(set(names)) != len(names):
        dup = sorted({n for n in names if names.count(n) > 1})
        raise OptionError(f"duplicate run names: {dup[:3]}")
    records: dict[str, dict] = {}
    todo = []
    for s in specs:
        rec = store.load(s) if store is not None else None
        if rec is None:
            todo.append(s)
        else:
            records[s.name] = rec
    total = len(specs)
    if progress is not None:
        progress(len(records), total, None)
    todo.sort(key=lambda s: (-s.cycles if priority is None else priority(s), s.name))
    for spec, rec in executor.map_unordered(execute if fn is None else fn, todo):
        if store is not None:
            store.save(spec, rec)
        records[spec.name] = rec
        if progress is not None:
            progress(len(records), total, spec)
    return {n: records[n] for n in names}


def run_plan(
    specs,
    executor,
    store: RunStore,
    progress: Callable[[int, int, int, int], None] | None = None,
    *,
    total: int,
    size: Callable | None = None,
    fn: Callable | None = None,
    priority: Callable | None = None,
) -> dict[str, dict]:
    """:func:`run_specs`, reporting ``progress(done, n, units_done, total)`` in work units.

    A spec's units are ``size(spec)`` (default its cycles); the runs already recorded in
    ``store`` count as done from the start.
    """
    specs = list(specs)
    size = (lambda s: s.cycles) if size is None else size
    seen: set[str] = set()
    state = {"units": 0}

    def on(done, n, spec):
        if spec is None:
            state["units"] = sum(size(s) for s in specs if store.path(s).is_file())
        elif spec.name not in seen:
            seen.add(spec.name)
            state["units"] += size(spec)
        if progress is not None:
            progress(done, n, state["units"], total)

    return run_specs(specs, executor, store, on, fn=fn, priority=priority)


def stage_history(stage_record: dict) -> np.ndarray:
    """The full best-DTW history of one stage of a record."""
    return decode_history(stage_record["history"], int(stage_record["cycles"]))


def at_cycle(stage_record: dict, cycle: int) -> float:
    """The best DTW after ``cycle`` cycles of the stage (1-based)."""
    pts = stage_record["history"]
    if not 1 <= cycle <= int(stage_record["cycles"]):
        return math.nan
    value = math.nan
    for i, v in pts:
        if i <= cycle - 1:
            value = v
        else:
            break
    return float(value)
