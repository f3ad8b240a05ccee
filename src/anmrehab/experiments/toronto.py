"""The Toronto reproduction (Tables 12–19, 22–25): scales, data, runs and the run folder.

- **Scales** (:data:`SCALES`): ``smoke`` (seconds, a reduced ANM, for tests), ``quick`` and
  ``paper``. The paper gives no cycle counts for its Toronto experiments; ours [default]:
  800 cycles per adaptive run (the budget of §4.1.3's transfer learning), the same 800 as the
  fixed budget of Tables 22–23, and "until no improvement" = :class:`StopRule` (200 cycles, 1 %,
  at most 3,000 per stage).
- **Data** (:func:`prepare`): per movement and arm, the learner's bounds
  (:func:`anmrehab.rehab.plan.learner_bounds`), the clustering of the healthy participants'
  normal movements (Fig. 12), and every healthy participant's LnFwr compensatory and normal
  central trajectories.
- **Runs** (:class:`TorontoSpec`, :func:`execute`): a pure, picklable description of one run
  that carries its trajectories, so its record depends on the spec alone. ``kind="chain"`` is a
  first stage from scratch and branches from its end state (a cluster: the representative,
  then each member with transfer learning); ``kind="progressive"`` is
  :func:`anmrehab.rehab.progressive.run_progressive`. Records have the layout of
  :mod:`anmrehab.experiments.runs` and live in the same :class:`RunStore`; runs go through the
  same executors (:mod:`anmrehab.parallel`), so a reproduction resumes where it stopped.

The generator of a run is ``SeedSequence([seed, stable_hash(stream)])``. Every run of one
(task, participant) shares a stream: the representative's adaptive run, its long direct run
and its progressive runs start from the same random ANM, so they differ only in what they learn
(paired comparisons).
"""

from __future__ import annotations

import copy
import difflib
import hashlib
import json
import tempfile
import time
import warnings
from collections.abc import Callable, Iterable
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from anmrehab import __version__
from anmrehab.anm import ANM, ANMParams
from anmrehab.data.trsp import MOVEMENTS, SIDES, Dataset, TRSPWarning, centrals, load_dataset
from anmrehab.errors import DatasetError, OptionError
from anmrehab.experiments.runs import RECORD_FORMAT, RunStore, encode_history, spec_rng
from anmrehab.rehab.clustering import ClusterResult, cluster_movement
from anmrehab.rehab.plan import BOUNDS_SCOPES, learner_bounds
from anmrehab.rehab.progressive import STAGE_INPUTS, StopRule, run_progressive
from anmrehab.tasks import CartesianTask

__all__ = [
    "SCALES",
    "TStage",
    "TaskData",
    "TorontoData",
    "TorontoScale",
    "TorontoSpec",
    "banner",
    "execute",
    "get_scale",
    "load_or_synthesize",
    "make_spec",
    "prepare",
    "run_specs",
]

COMPENSATION = "LnFwr"


# ---------------------------------------------------------------------- scales
@dataclass(frozen=True)
class TorontoScale:
    """Cycle counts, stopping rule and ANM overrides of one Toronto reproduction scale."""

    name: str
    description: str
    #: Tables 12–19: cycles of each adaptive run (the representative's and each member's, with
    #: and without TL); also the fixed budget of Tables 22–23 [default: 800].
    adaptive_cycles: int
    #: Tables 24–25: "until no improvement" for every stage and single-stage run [default].
    stop: StopRule
    #: Intermediate trajectories of progressive learning [paper: 2].
    stages_k: int = 2
    #: What later stages take as input; the first is the paper's, the others are extra rows.
    stage_inputs: tuple[str, ...] = STAGE_INPUTS
    #: The arms of Tables 22–25 [paper: the left arm only].
    progressive_sides: tuple[str, ...] = ("L",)
    #: Overrides of the ANM parameters (only at smoke scale).
    overrides: tuple[tuple[str, object], ...] = ()
    default_seeds: int = 3

    def __post_init__(self):
        bad = [s for s in self.stage_inputs if s not in STAGE_INPUTS]
        if bad or not self.stage_inputs or self.stage_inputs[0] != "previous_output":
            raise OptionError(
                f"scale {self.name}: stage_inputs must start with the paper's "
                f"'previous_output' and use {STAGE_INPUTS}"
            )

    @property
    def direct_cycles(self) -> int:
        """Length of the direct run beside the progressive ones: as long as K + 1 stages that
        each ran to the cap, so any progressive total can be read off it."""
        return (self.stages_k + 1) * self.stop.max_cycles

    def params(self) -> ANMParams:
        """The Toronto configuration (33 neurons, 3 groups; SPEC §1.1) with the overrides."""
        return ANMParams(neurons_per_subnet=33).replace(**dict(self.overrides))

    def to_dict(self) -> dict:
        d = asdict(self)
        d["stop"] = self.stop.to_dict()
        d["stage_inputs"] = list(self.stage_inputs)
        d["progressive_sides"] = list(self.progressive_sides)
        d["overrides"] = {k: v for k, v in self.overrides}
        return d


SCALES: dict[str, TorontoScale] = {
    "smoke": TorontoScale(
        name="smoke",
        description="seconds, for tests: a reduced ANM (4 subnets of 9 neurons) for a few cycles",
        adaptive_cycles=6,
        stop=StopRule(patience=3, min_improvement=0.01, max_cycles=8),
        overrides=(("n_subnets", 4), ("neurons_per_subnet", 9), ("n_high_level", 4), ("block", 4)),
        default_seeds=2,
    ),
    "quick": TorontoScale(
        name="quick",
        description="a few minutes on 2 cores: a quarter of the paper-scale cycles",
        adaptive_cycles=200,
        stop=StopRule(patience=100, min_improvement=0.01, max_cycles=800),
    ),
    "paper": TorontoScale(
        name="paper",
        description="800 cycles per adaptive run and as the fixed budget (the paper gives no "
        "count; §4.1.3 uses 800); until no improvement: 1 % over 200 cycles, at most 3,000 a "
        "stage",
        adaptive_cycles=800,
        stop=StopRule(patience=200, min_improvement=0.01, max_cycles=3000),
    ),
}


def get_scale(name: str) -> TorontoScale:
    """The Toronto scale called ``name``, or :class:`OptionError` naming the closest one."""
    try:
        return SCALES[name]
    except KeyError:
        close = difflib.get_close_matches(str(name), list(SCALES), n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise OptionError(
            f"--scale {name!r}: unknown scale{hint} (choose from {', '.join(SCALES)})"
        ) from None


# ---------------------------------------------------------------------- data
def load_or_synthesize(
    path=None, *, synth_seed: int = 0, profile: str = "full"
) -> tuple[Dataset, dict]:
    """The dataset at ``path``, or (``path`` None) the synthetic stand-in of ``synth_seed``,
    written to a temporary folder, loaded, and removed. Returns the dataset and a provenance
    dict (``synthetic``, ``source``, ``synthetic_info``)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TRSPWarning)
        if path is not None:
            ds = load_dataset(path)
            source = str(ds.root)
        else:
            from anmrehab.data.trsp.synth import write_synthetic

            with tempfile.TemporaryDirectory(prefix="anmrehab-trsp-") as tmp:
                write_synthetic(Path(tmp), seed=synth_seed, profile=profile)
                ds = load_dataset(tmp)
            source = (
                f"synthetic stand-in (anmrehab trsp synth --seed {synth_seed} --profile "
                f"{profile}), generated in a temporary folder"
            )
    info = {
        "synthetic": bool(ds.synthetic),
        "source": source,
        "synthetic_info": ds.synthetic_info if ds.synthetic else None,
    }
    return ds, info


def banner(info: dict) -> str | None:
    """The one line that says the data is synthetic (None for real data)."""
    if not info.get("synthetic"):
        return None
    si = info.get("synthetic_info") or {}
    bits = ", ".join(f"{k} {si[k]}" for k in ("seed", "profile", "generator_version") if k in si)
    return (
        f"SYNTHETIC DATA: a synthetic stand-in for the TRSP recordings ({bits}); these "
        f"results say nothing about real people"
    )


@dataclass
class TaskData:
    """One movement and arm: bounds, clusters and the trajectories the runs learn."""

    movement: str
    side: str
    bounds: np.ndarray  # (2, 3) the learner's, scope ``bounds_scope``
    dataset_bounds: np.ndarray  # (2, 3) the whole dataset's (the bounds comparison)
    clusters: ClusterResult
    normal: dict[str, np.ndarray]  # healthy subject -> (30, 3) central normal movement
    compensatory: dict[str, np.ndarray]  # healthy subject -> (30, 3) central LnFwr movement
    excluded: list[str] = field(default_factory=list)  # clustered, but no LnFwr trial

    @property
    def task(self) -> str:
        return f"{self.movement}_{self.side}"

    def members(self) -> dict[int, tuple[str, list[str]]]:
        """cluster -> (representative, other members that can learn)."""
        tab = self.clusters.table()
        out = {}
        for c, rep in sorted(self.clusters.representatives.items()):
            mem = [
                s
                for s in tab.loc[tab["cluster"] == c, "subject"]
                if s != rep and s in self.compensatory
            ]
            out[int(c)] = (rep, mem)
        return out


@dataclass
class TorontoData:
    tasks: dict[str, TaskData]
    info: dict  # provenance (load_or_synthesize)
    bounds_scope: str

    def digest(self) -> str:
        """A hash of every trajectory and bound the runs use: a resumed reproduction refuses
        a folder made from other data."""
        h = hashlib.sha256()
        for name in sorted(self.tasks):
            td = self.tasks[name]
            h.update(name.encode())
            h.update(np.round(td.bounds, 12).tobytes())
            for d in (td.normal, td.compensatory):
                for s in sorted(d):
                    h.update(s.encode())
                    h.update(np.round(d[s], 12).tobytes())
        return h.hexdigest()[:16]


def prepare(
    dataset: Dataset,
    info: dict,
    *,
    bounds_scope: str = "movement_side",
    movements: Iterable[str] = MOVEMENTS,
    sides: Iterable[str] = SIDES,
) -> TorontoData:
    """Cluster each movement and arm and gather the trajectories (see the module doc)."""
    if bounds_scope not in BOUNDS_SCOPES:
        raise OptionError(f"bounds scope {bounds_scope!r}: choose {', '.join(BOUNDS_SCOPES)}")
    tasks = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TRSPWarning)
        whole = learner_bounds(dataset, "Fwr_Bck", "L", scope="dataset")
        for mv in movements:
            for side in sides:
                clusters = cluster_movement(dataset, mv, side)
                normal = {
                    k[0]: v.points
                    for k, v in centrals(
                        dataset, group="healthy", movement=mv, side=side, compensation=None
                    ).items()
                }
                comp = {
                    k[0]: v.points
                    for k, v in centrals(
                        dataset, group="healthy", movement=mv, side=side, compensation=COMPENSATION
                    ).items()
                }
                comp = {s: p for s, p in comp.items() if s in normal}
                missing = [s for s in clusters.subjects if s not in comp]
                reps_missing = [r for r in clusters.representatives.values() if r not in comp]
                if reps_missing:
                    raise DatasetError(
                        f"{mv}_{side}: representative(s) {', '.join(reps_missing)} have no "
                        f"{COMPENSATION} trial (Rch_{mv}_{COMPENSATION}_{side}); adaptive "
                        f"learning needs each representative's compensatory movement"
                    )
                b = learner_bounds(dataset, mv, side, scope=bounds_scope)
                tasks[f"{mv}_{side}"] = TaskData(
                    mv,
                    side,
                    np.stack([b.lo, b.hi]),
                    np.stack([whole.lo, whole.hi]),
                    clusters,
                    normal,
                    comp,
                    missing,
                )
    return TorontoData(tasks, info, bounds_scope)


# ---------------------------------------------------------------------- runs
@dataclass(frozen=True)
class TStage:
    """One task of a chain run: learn ``target`` from ``input`` (trajectory names of the spec)
    for ``cycles`` cycles, from scratch (``after`` None, the first stage) or from the end state
    of stage ``after``."""

    input: str
    target: str
    cycles: int
    after: int | None = None
    label: str = ""

    def to_dict(self) -> dict:
        return {
            "input": self.input,
            "target": self.target,
            "cycles": int(self.cycles),
            "after": self.after,
            "label": self.label,
        }


@dataclass(frozen=True)
class ProgressiveSpec:
    input: str  # the compensatory trajectory's name
    target: str  # the normal trajectory's name
    k: int
    stage_input: str
    cycles: int | None = None  # a fixed total budget, or
    stop: StopRule | None = None  # until no improvement

    def to_dict(self) -> dict:
        return {
            "input": self.input,
            "target": self.target,
            "k": int(self.k),
            "stage_input": self.stage_input,
            "cycles": self.cycles,
            "stop": None if self.stop is None else self.stop.to_dict(),
        }


def _points_tuple(points) -> tuple:
    return tuple(tuple(float(v) for v in row) for row in np.asarray(points, dtype=np.float64))


@dataclass(frozen=True)
class TorontoSpec:
    """A pure description of one Toronto run; :func:`execute` turns it into a record."""

    experiment: str
    key: str
    seed: int
    params: ANMParams
    bounds: tuple  # ((lo x, y, z), (hi x, y, z))
    trajectories: tuple  # ((name, ((x, y, z), ...)), ...)
    stages: tuple[TStage, ...] = ()
    progressive: ProgressiveSpec | None = None
    stream: str = ""

    def __post_init__(self):
        if (not self.stages) == (self.progressive is None):
            raise OptionError(f"run {self.name}: give chain stages or a progressive spec")
        names = {n for n, _ in self.trajectories}
        used = (
            [s.input for s in self.stages]
            + [s.target for s in self.stages]
            + ([self.progressive.input, self.progressive.target] if self.progressive else [])
        )
        if not set(used) <= names:
            raise OptionError(f"run {self.name}: unknown trajectories {sorted(set(used) - names)}")
        for i, st in enumerate(self.stages):
            if (i == 0) != (st.after is None) or (st.after is not None and not 0 <= st.after < i):
                raise OptionError(
                    f"run {self.name}: stage {i}: only the first stage starts from "
                    f"scratch; the others start after an earlier one"
                )

    @property
    def kind(self) -> str:
        return "progressive" if self.progressive is not None else "chain"

    @property
    def rng_stream(self) -> str:
        return self.stream or f"{self.experiment}/{self.key}"

    @property
    def name(self) -> str:
        return f"{self.experiment}/{self.key}.s{self.seed}"

    @property
    def cycles(self) -> int:
        """The run's cost (for "until no improvement", its largest possible cost)."""
        if self.progressive is None:
            return sum(s.cycles for s in self.stages)
        p = self.progressive
        return int(p.cycles) if p.cycles is not None else (p.k + 1) * p.stop.max_cycles

    def trajectory(self, name: str) -> np.ndarray:
        for n, pts in self.trajectories:
            if n == name:
                return np.array(pts, dtype=np.float64)
        raise KeyError(name)

    def to_dict(self, *, compact: bool = False) -> dict:
        """The spec as JSON; ``compact`` names each trajectory by a digest of its points (what
        a record keeps: the points come from the data, whose digest the manifest holds)."""

        def traj(pts):
            if not compact:
                return [list(p) for p in pts]
            return hashlib.sha256(json.dumps(pts).encode()).hexdigest()[:16]

        return {
            "experiment": self.experiment,
            "key": self.key,
            "seed": int(self.seed),
            "stream": self.rng_stream,
            "kind": self.kind,
            "bounds": [list(b) for b in self.bounds],
            "trajectories": {n: traj(pts) for n, pts in self.trajectories},
            "stages": [s.to_dict() for s in self.stages],
            "progressive": None if self.progressive is None else self.progressive.to_dict(),
            "params": self.params.to_dict(),
            "params_digest": self.params.digest(),
        }

    def digest(self) -> str:
        blob = json.dumps(self.to_dict(), sort_keys=True).encode()
        return hashlib.sha256(blob).hexdigest()[:16]


def make_spec(
    experiment: str,
    key: str,
    seed: int,
    params: ANMParams,
    bounds,
    trajectories: dict,
    *,
    stages=(),
    progressive=None,
    stream="",
) -> TorontoSpec:
    return TorontoSpec(
        experiment,
        key,
        int(seed),
        params,
        _points_tuple(bounds),
        tuple((n, _points_tuple(p)) for n, p in trajectories.items()),
        tuple(stages),
        progressive,
        stream,
    )


def _stage_record(
    hist,
    *,
    label,
    input,
    target,
    cycles,
    after,
    start_cycle,
    carry,
    best_constant,
    output,
    stopped="budget",
    weight=None,
) -> dict:
    h = np.asarray(hist, dtype=np.float64)
    return {
        "label": label,
        "input": input,
        "target": target,
        "cycles": int(cycles),
        "after": after,
        "start_cycle": int(start_cycle),
        "carry_over": carry,
        "best_constant": float(best_constant),
        "history": encode_history(h.tolist()),
        "first": float(h[0]),
        "final": float(h[-1]),
        "stopped": stopped,
        "weight": weight,
        "output": np.round(output, 6).tolist(),
    }


def execute(spec: TorontoSpec) -> dict:
    """Run ``spec`` and return its record (JSON-ready). Pure: the same spec gives the same
    ``stages`` in any process; wall times are kept apart, under ``timing``."""
    t0 = time.perf_counter()
    rng = spec_rng(spec)
    b = np.asarray(spec.bounds, dtype=np.float64)
    stages, walls = [], []
    if spec.progressive is None:
        needed = {st.after for st in spec.stages if st.after is not None}
        ends: dict[int, object] = {}
        for i, st in enumerate(spec.stages):
            task = CartesianTask(
                spec.trajectory(st.input),
                spec.trajectory(st.target),
                b,
                name=f"{st.input}->{st.target}",
            )
            if st.after is None:
                anm = ANM(task, spec.params, rng=rng)
                carry = None
            else:
                anm = ANM(task, spec.params, state=copy.deepcopy(ends[st.after]), transfer=True)
                carry = float(anm.state.carry_over[-1][1])
            start = anm.state.cycle
            w0 = time.perf_counter()
            anm.run(st.cycles)
            walls.append(time.perf_counter() - w0)
            stages.append(
                _stage_record(
                    anm.state.history_fitness[start:],
                    label=st.label,
                    input=st.input,
                    target=st.target,
                    cycles=st.cycles,
                    after=st.after,
                    start_cycle=start,
                    carry=carry,
                    best_constant=task.best_constant_dtw(),
                    output=anm.best_output(),
                )
            )
            if i in needed:
                ends[i] = anm.state
    else:
        p = spec.progressive
        res = run_progressive(
            spec.trajectory(p.input),
            spec.trajectory(p.target),
            bounds=b,
            k=p.k,
            stage_input=p.stage_input,
            cycles=p.cycles,
            stop=p.stop,
            params=spec.params,
            rng=rng,
            name=spec.key,
        )
        for st in res.stages:
            walls.append(st.wall_time_s)
            stages.append(
                _stage_record(
                    st.history,
                    label=st.name,
                    input=st.input_name,
                    target=st.name,
                    cycles=st.cycles,
                    after=None if st.index == 0 else st.index - 1,
                    start_cycle=st.start_cycle,
                    carry=st.carry_over,
                    best_constant=st.best_constant,
                    output=st.learned,
                    stopped=st.stopped,
                    weight=st.weight,
                )
            )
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


def run_specs(
    specs: Iterable[TorontoSpec],
    executor,
    store: RunStore | None = None,
    progress: Callable[[int, int, TorontoSpec | None], None] | None = None,
) -> dict[str, dict]:
    """Execute every spec not already in ``store`` through ``executor``, longest first, and
    store each record as it finishes; return ``{spec.name: record}``.

    :func:`anmrehab.experiments.runs.run_specs` with this module's :func:`execute`.
    """
    from anmrehab.experiments import runs

    return runs.run_specs(specs, executor, store, progress, fn=execute)
