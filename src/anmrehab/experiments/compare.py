"""Honest baselines (issue 7): the ANM against random search, a plain GA, CMA-ES and the bounds.

Every learner of :mod:`anmrehab.baselines` runs the same tasks under the same budget, counted
in **fitness evaluations** (an ANM cycle is 8 of them with the default parameters: 8 subnets or
8 masks), with wall time recorded. Three comparisons:

- **world** (final DTW, the Table 3 design): each of the 15 Artificial World movements is the
  target; the input is the seed's random movement (:mod:`anmrehab.experiments.world`, as in
  :mod:`~anmrehab.experiments.perpetual`); every learner from scratch.
- **transfer** (warm against cold start, the Table 8 design of
  :mod:`~anmrehab.experiments.transfer`): the 4-DOF movement is the source, learned from
  scratch; its end state starts every other movement. *Cold* is the world run of the target
  read at the target's budget, *cold, equal total* the same run read at source + target
  budget. The source uses the random stream of the learner's world run of the 4-DOF movement,
  so it is that run's beginning, bit for bit (every learner's run of b evaluations is the
  first b evaluations of a longer one).
- **progressive** against direct (the Tables 22–23 design, :mod:`anmrehab.rehab.progressive`):
  K = 2 intermediate trajectories are interpolated between an input and a target; the K + 1
  stages are learned in sequence, each from the previous stage's end state and with the
  previous stage's output as its input (the paper's ``stage_input="previous_output"``), at the
  same total evaluations as one direct stage. Artificial World pairs: the 4-DOF movement
  towards each single movement. Toronto (``suite="toronto"``): each healthy participant's
  lean-forward compensatory movement towards their normal one (Fwr_Bck and Sd2Sd_Bck, left arm),
  which are also the Toronto suite's final-DTW tasks.

A run is a pure, picklable :class:`CompareSpec`; :func:`execute` turns it into a JSON record;
runs go through :mod:`anmrehab.parallel`'s executors and are kept in a
:class:`~anmrehab.experiments.runs.RunStore`, so an interrupted comparison resumes. The
tables are :class:`~anmrehab.report.tables.Table` s; :func:`write_report` renders them with
:mod:`anmrehab.report`'s tables and figures.
"""

from __future__ import annotations

import datetime as _dt
import difflib
import hashlib
import json
import math
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pandas as pd

from anmrehab import __version__
from anmrehab.anm import ANMParams
from anmrehab.atomic import atomic_write_json, atomic_write_text
from anmrehab.errors import DatasetError, OptionError
from anmrehab.experiments import world
from anmrehab.experiments.common import ExperimentResult, spread
from anmrehab.experiments.runs import (
    RECORD_FORMAT,
    RunStore,
    decode_history,
    encode_history,
    stable_hash,
)
from anmrehab.report.figures import Band, BarFigure, BarSeries, CurveFigure, Panel
from anmrehab.report.tables import Column, Table

__all__ = [
    "BOUNDS",
    "LEARNERS",
    "SCALES",
    "SUITES",
    "ComparePlan",
    "CompareScale",
    "CompareSpec",
    "Leg",
    "compare",
    "execute",
    "get_scale",
    "plan",
    "results",
    "run",
    "write_report",
]

SUITES = ("world", "toronto")
#: The learners compared, ANM first; and the bounds shown beside them.
LEARNERS = ("anm", "random", "ga", "cmaes")
BOUNDS = ("ik", "identity", "constant", "target")
LABELS = {
    "anm": "ANM",
    "random": "random search",
    "ga": "plain GA",
    "cmaes": "CMA-ES",
    "ik": "inverse kinematics",
    "identity": "identity (input)",
    "constant": "best constant",
    "target": "target (check)",
}
COLORS = {"anm": "#d62728", "random": "#7f7f7f", "ga": "#2ca02c", "cmaes": "#1f77b4"}
SOURCE = world.ALL4  # Table 8's source (experiments/transfer.py)
MANIFEST = "manifest.json"
RUNS = "runs"
#: Intermediate trajectories of the progressive design [paper: 2, path1 and path2].
K_INTERMEDIATE = 2


# ------------------------------------------------------------------------------- scales
@dataclass(frozen=True)
class CompareScale:
    """Budgets (in ANM cycles, turned into evaluations) and what to run at one scale."""

    name: str
    description: str
    source_cycles: int  # transfer: the 4-DOF source ...
    target_cycles: int  # ... and each target; world runs last source + target
    progressive_cycles: int  # total of the progressive stages, = one direct stage
    combos: tuple[str, ...] | None = None  # world movements (None: all 15)
    #: Toronto pairs: names (``H05_Fwr_Bck_L``), a count (the first n), or None (all).
    toronto_pairs: tuple[str, ...] | int | None = None
    trsp_profile: str = "full"  # synthetic stand-in profile when no --data is given
    overrides: tuple[tuple[str, object], ...] = ()  # ANMParams overrides
    default_seeds: int = 10

    @property
    def world_cycles(self) -> int:
        return self.source_cycles + self.target_cycles

    def params(self) -> ANMParams:
        return ANMParams().replace(**dict(self.overrides))

    def to_dict(self) -> dict:
        return {
            "name": self.name,
            "description": self.description,
            "source_cycles": self.source_cycles,
            "target_cycles": self.target_cycles,
            "world_cycles": self.world_cycles,
            "progressive_cycles": self.progressive_cycles,
            "combos": None if self.combos is None else list(self.combos),
            "toronto_pairs": (
                list(self.toronto_pairs)
                if isinstance(self.toronto_pairs, tuple)
                else self.toronto_pairs
            ),
            "trsp_profile": self.trsp_profile,
            "overrides": dict(self.overrides),
            "default_seeds": self.default_seeds,
        }


#: The healthy participants of the paper's Tables 22 (Fwr_Bck_L) and 23 (Sd2Sd_Bck_L).
PAPER_PAIRS = (
    "H05_Fwr_Bck_L",
    "H06_Fwr_Bck_L",
    "H10_Fwr_Bck_L",
    "H03_Sd2Sd_Bck_L",
    "H04_Sd2Sd_Bck_L",
    "H09_Sd2Sd_Bck_L",
)

SCALES: dict[str, CompareScale] = {
    "smoke": CompareScale(
        "smoke",
        "seconds, for tests: a reduced ANM (4 subnets of 8 neurons) on 3 movements",
        source_cycles=6,
        target_cycles=6,
        progressive_cycles=6,
        combos=(world.ALL4, "shrug+up-lift", "up-lift"),
        toronto_pairs=2,
        trsp_profile="tiny",
        overrides=(
            ("n_subnets", 4),
            ("neurons_per_subnet", 8),
            ("n_high_level", 4),
            ("block", 4),
        ),
        default_seeds=2,
    ),
    "quick": CompareScale(
        "quick",
        "a few minutes on 2 cores: 200 cycles' evaluations per world run (100 source + "
        "100 target), 200 over the progressive stages",
        source_cycles=100,
        target_cycles=100,
        progressive_cycles=200,
        toronto_pairs=PAPER_PAIRS,
    ),
    "paper": CompareScale(
        "paper",
        "the paper's Table 8 cycle counts (800 source + 800 target; world runs of 1,600 "
        "cycles' evaluations) and 600 cycles over the progressive stages (Table 3's 600)",
        source_cycles=800,
        target_cycles=800,
        progressive_cycles=600,
        toronto_pairs=PAPER_PAIRS,
    ),
}


def get_scale(name: str) -> CompareScale:
    try:
        return SCALES[name]
    except KeyError:
        close = difflib.get_close_matches(str(name), list(SCALES), n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise OptionError(
            f"--scale {name!r}: unknown scale{hint} (choose from {', '.join(SCALES)})"
        ) from None


def evals_per_cycle(params: ANMParams) -> int:
    """Fitness evaluations of one ANM cycle; budgets are cycles × this."""
    if params.n_subnets != params.n_high_level:
        raise OptionError(
            "compare counts budgets as cycles × evaluations per cycle, which needs "
            f"n_subnets == n_high_level (got {params.n_subnets} and {params.n_high_level})"
        )
    return int(params.n_subnets)


def learner_options(name: str, params: ANMParams) -> dict:
    """The options each learner is built with (JSON-ready, part of every run's digest)."""
    if name in ("anm", "random", "ga"):
        return {"params": params.to_dict()}
    return {}


def build_learner(name: str, options: dict):
    from anmrehab.baselines import make_learner

    kw = dict(options)
    if "params" in kw:
        kw["params"] = ANMParams.from_dict(kw["params"])
    return make_learner(name, **kw)


# ------------------------------------------------------------------------------- runs
Points = tuple[tuple[float, float, float], ...]


def _pts(a) -> Points:
    return tuple(tuple(float(v) for v in row) for row in np.asarray(a, float))


@dataclass(frozen=True)
class Leg:
    """One task learned with ``budget`` evaluations.

    ``input`` and ``target`` are movement names (``"random"``: the seed's random movement) or
    inline (N, 3) points; ``input == PREVIOUS`` takes the output of leg ``after``. ``after`` is
    None for a cold start, else the leg whose end state this one starts from. ``stream`` names
    the leg's random stream: ``SeedSequence([seed, stable_hash(stream)])``.
    """

    label: str
    input: str | Points
    target: str | Points
    budget: int
    stream: str
    after: int | None = None

    def to_dict(self) -> dict:
        def enc(v):
            return v if isinstance(v, str) else [list(r) for r in v]

        return {
            "label": self.label,
            "input": enc(self.input),
            "target": enc(self.target),
            "budget": self.budget,
            "stream": self.stream,
            "after": self.after,
        }


PREVIOUS = "@previous_output"


@dataclass(frozen=True)
class CompareSpec:
    """One learner's run of one or more legs; pure and picklable (see :func:`execute`)."""

    experiment: str  # "world", "transfer", "progressive", "direct"
    key: str
    seed: int
    learner: str
    options: str  # JSON of the learner's options
    legs: tuple[Leg, ...]
    kind: str = "arm"  # "arm" or "cartesian"
    bounds: Points | None = None  # (2, 3) for cartesian tasks

    @property
    def name(self) -> str:
        return f"{self.experiment}/{self.key}.s{self.seed}"

    @property
    def cost(self) -> int:
        return sum(leg.budget for leg in self.legs)

    def to_dict(self) -> dict:
        return {
            "experiment": self.experiment,
            "key": self.key,
            "seed": int(self.seed),
            "learner": self.learner,
            "options": json.loads(self.options),
            "legs": [leg.to_dict() for leg in self.legs],
            "kind": self.kind,
            "bounds": None if self.bounds is None else [list(r) for r in self.bounds],
        }

    def digest(self) -> str:
        blob = json.dumps(self.to_dict(), sort_keys=True).encode()
        return hashlib.sha256(blob).hexdigest()[:16]


def leg_rng(seed: int, stream: str) -> np.random.Generator:
    ss = np.random.SeedSequence([int(seed), stable_hash(stream)])
    return np.random.Generator(np.random.PCG64(ss))


def _resolve(ref, spec: CompareSpec, previous) -> np.ndarray:
    if isinstance(ref, str):
        if ref == PREVIOUS:
            return np.array(previous.output)
        return np.array(world.points(ref, seed=spec.seed))
    return np.array(ref, dtype=np.float64)


def _task(spec: CompareSpec, inp: np.ndarray, tgt: np.ndarray, name: str):
    from anmrehab.tasks import ArmTask, CartesianTask

    if spec.kind == "arm":
        return ArmTask(inp, tgt, name=name)
    return CartesianTask(inp, tgt, np.array(spec.bounds), name=name)


def _info(info: dict) -> dict:
    out = {}
    for k, v in info.items():
        if k == "unreachable":
            out["unreachable"] = len(v)
        elif isinstance(v, int | float | str | bool) or v is None:
            out[k] = v
    return out


def execute(spec: CompareSpec) -> dict:
    """Run every leg of ``spec``; return the JSON-ready record. Pure: same spec, same record."""
    t0 = time.perf_counter()
    learner = build_learner(spec.learner, json.loads(spec.options))
    done = []
    legs = []
    for leg in spec.legs:
        prev = None if leg.after is None else done[leg.after]
        inp = _resolve(leg.input, spec, prev)
        tgt = _resolve(leg.target, spec, prev)
        task = _task(spec, inp, tgt, leg.label)
        h = learner.run(task, leg.budget, leg_rng(spec.seed, leg.stream), start=prev)
        done.append(h)
        legs.append(
            {
                "label": leg.label,
                "budget": leg.budget,
                "n_evals": h.n_evals,
                "history": encode_history(h.best.tolist()),
                "first": float(h.best[0]) if h.n_evals else math.nan,
                "final": h.final,
                "carry_over": h.carry_over,
                "best_constant": float(task.best_constant_dtw()),
                "wall_s": round(h.wall_s, 4),
                "info": _info(h.info),
            }
        )
    return {
        "format": RECORD_FORMAT,
        "name": spec.name,
        "spec": spec.to_dict(),
        "spec_digest": spec.digest(),
        "version": __version__,
        "legs": legs,
        "elapsed_s": round(time.perf_counter() - t0, 3),
    }


def leg_history(leg: dict) -> np.ndarray:
    return decode_history(leg["history"], int(leg["n_evals"]))


def leg_at(leg: dict, evals: int) -> float:
    """Best fitness of a leg after ``evals`` evaluations (its final value past its end)."""
    h = leg_history(leg)
    if h.size == 0:
        return math.nan
    return float(h[min(int(evals), h.size) - 1])


# ------------------------------------------------------------------------------- the plan
@dataclass
class ComparePlan:
    suite: str
    scale: CompareScale
    seeds: list[int]
    out: Path
    params: ANMParams
    specs: list[CompareSpec] = field(default_factory=list)
    data: dict = field(default_factory=dict)  # what the Toronto pairs came from
    pairs: list[dict] = field(default_factory=list)  # progressive pairs (name, input, target)

    @property
    def per_cycle(self) -> int:
        return evals_per_cycle(self.params)

    @property
    def store(self) -> RunStore:
        return RunStore(self.out / RUNS)

    @property
    def cost(self) -> int:
        return sum(s.cost for s in self.specs)

    def settings(self) -> dict:
        return {
            "anmrehab_version": __version__,
            "record_format": RECORD_FORMAT,
            "suite": self.suite,
            "scale": self.scale.to_dict(),
            "seeds": list(self.seeds),
            "params": self.params.to_dict(),
            "params_digest": self.params.digest(),
            "evals_per_cycle": self.per_cycle,
            "learners": list(LEARNERS),
            "bounds": list(BOUNDS),
            "data": self.data,
        }


def _spec(p: ComparePlan, experiment, key, seed, learner, legs, **kw) -> CompareSpec:
    opts = json.dumps(learner_options(learner, p.params), sort_keys=True)
    return CompareSpec(experiment, key, seed, learner, opts, tuple(legs), **kw)


def _world_specs(p: ComparePlan) -> list[CompareSpec]:
    sc, b = p.scale, p.per_cycle
    combos = [c for c in world.combos() if sc.combos is None or c in sc.combos]
    out = []
    for name in (*LEARNERS, *BOUNDS):
        for c in combos:
            for s in p.seeds:
                leg = Leg(c, world.RANDOM, c, sc.world_cycles * b, f"compare/world/{name}/{c}")
                out.append(_spec(p, "world", f"{name}/{c}", s, name, [leg]))
        if name in LEARNERS and SOURCE in combos:
            targets = [c for c in combos if c != SOURCE]
            for s in p.seeds:
                legs = [
                    Leg(
                        SOURCE,
                        world.RANDOM,
                        SOURCE,
                        sc.source_cycles * b,
                        f"compare/world/{name}/{SOURCE}",
                    )
                ]
                legs += [
                    Leg(
                        c,
                        world.RANDOM,
                        c,
                        sc.target_cycles * b,
                        f"compare/transfer/{name}/{c}",
                        after=0,
                    )
                    for c in targets
                ]
                out.append(_spec(p, "transfer", f"{name}/from-{SOURCE}", s, name, legs))
    return out


def _world_pairs(p: ComparePlan) -> list[dict]:
    combos = [c for c in world.combos() if p.scale.combos is None or c in p.scale.combos]
    singles = [c for c in combos if world.dof(c) == 1]
    return [
        {"name": f"{SOURCE}>{c}", "input": world.points(SOURCE), "target": world.points(c)}
        for c in singles
        if SOURCE in combos
    ]


def _toronto_pairs(p: ComparePlan, data: str | None) -> tuple[list[dict], np.ndarray, dict]:
    """(compensatory LnFwr → normal) central trajectories per healthy participant, left arm."""
    import tempfile

    from anmrehab.data import trsp
    from anmrehab.data.trsp.synth import write_synthetic

    with tempfile.TemporaryDirectory() as tmp:
        if data is None:
            path = write_synthetic(tmp, seed=0, profile=p.scale.trsp_profile)
            info = {"source": "synthetic stand-in", "seed": 0, "profile": p.scale.trsp_profile}
        else:
            path = data
            info = {"source": str(data)}
        ds = trsp.load_dataset(path)
        info["synthetic"] = bool(ds.synthetic)
        normal = trsp.centrals(ds, group="healthy", side="L", compensation=None)
        comp = trsp.centrals(ds, group="healthy", side="L", compensation="LnFwr")
        bounds = trsp.dataset_bounds(ds)
    pairs = []
    for (subj, mov, side, _), traj in sorted(comp.items()):
        key = (subj, mov, side, None)
        if key in normal:
            pairs.append(
                {
                    "name": f"{subj}_{mov}_{side}",
                    "input": np.array(traj.points),
                    "target": np.array(normal[key].points),
                }
            )
    if not pairs:
        raise DatasetError(
            f"{path}: no healthy participant has both a normal and a lean-forward (LnFwr) "
            f"left-arm movement; the Toronto comparison needs such pairs"
        )
    wanted = p.scale.toronto_pairs
    if isinstance(wanted, int):
        pairs = pairs[:wanted]
    elif wanted is not None:
        have = {x["name"] for x in pairs}
        info["missing_pairs"] = [n for n in wanted if n not in have]
        pairs = sorted(
            (x for x in pairs if x["name"] in wanted), key=lambda x: wanted.index(x["name"])
        )
        if not pairs:
            raise DatasetError(
                f"{path}: none of the pairs {', '.join(wanted)} (the paper's Tables 22–23) "
                f"has both movements; available: {', '.join(sorted(have)[:8])} …"
            )
    b = np.stack([bounds.lo, bounds.hi])
    return pairs, b, info


def _progressive_specs(p: ComparePlan, kind: str, bounds) -> list[CompareSpec]:
    from anmrehab.rehab.progressive import interpolate_stages, split_budget, stage_names

    total, b = p.scale.progressive_cycles, p.per_cycle
    per_stage = split_budget(total, K_INTERMEDIATE + 1)
    names = stage_names(K_INTERMEDIATE)
    kw = {"kind": kind, "bounds": None if bounds is None else _pts(bounds)}
    out = []
    for name in LEARNERS:
        for pair in p.pairs:
            stages = interpolate_stages(pair["input"], pair["target"], K_INTERMEDIATE)
            base = f"compare/progressive/{name}/{pair['name']}"
            for s in p.seeds:
                direct = Leg(
                    "direct", _pts(pair["input"]), _pts(pair["target"]), total * b, f"{base}/direct"
                )
                out.append(_spec(p, "direct", f"{name}/{pair['name']}", s, name, [direct], **kw))
                legs = []
                for j, (tgt, cyc) in enumerate(zip(stages, per_stage)):
                    inp = _pts(pair["input"]) if j == 0 else PREVIOUS
                    legs.append(
                        Leg(
                            names[j],
                            inp,
                            _pts(tgt),
                            cyc * b,
                            f"{base}/stage{j}",
                            after=None if j == 0 else j - 1,
                        )
                    )
                out.append(_spec(p, "progressive", f"{name}/{pair['name']}", s, name, legs, **kw))
    return out


def _toronto_bound_specs(p: ComparePlan, bounds) -> list[CompareSpec]:
    total, b = p.scale.progressive_cycles, p.per_cycle
    kw = {"kind": "cartesian", "bounds": _pts(bounds)}
    out = []
    for name in BOUNDS:
        for pair in p.pairs:
            leg = Leg(
                "direct",
                _pts(pair["input"]),
                _pts(pair["target"]),
                total * b,
                f"compare/progressive/{name}/{pair['name']}/direct",
            )
            out += [
                _spec(p, "direct", f"{name}/{pair['name']}", s, name, [leg], **kw) for s in p.seeds
            ]
    return out


def plan(
    suite: str, scale: str | CompareScale, seeds: int, out, *, data: str | None = None
) -> ComparePlan:
    """Every run of the comparison for ``suite`` at ``scale`` and seeds ``0 .. seeds − 1``."""
    if suite not in SUITES:
        close = difflib.get_close_matches(str(suite), SUITES, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise OptionError(f"--suite {suite!r}: unknown suite{hint} (choose from world, toronto)")
    sc = get_scale(scale) if isinstance(scale, str) else scale
    if isinstance(seeds, bool) or int(seeds) < 1:
        raise OptionError(f"--seeds must be an integer ≥ 1, got {seeds!r}")
    if suite == "world" and data is not None:
        raise OptionError("--data is for --suite toronto (a TRSP folder); the world suite has none")
    p = ComparePlan(suite, sc, list(range(int(seeds))), Path(out), sc.params())
    if suite == "world":
        p.data = {"source": "Artificial World (built in)"}
        p.pairs = _world_pairs(p)
        p.specs = _world_specs(p) + _progressive_specs(p, "arm", None)
    else:
        try:
            import anmrehab.data.trsp  # noqa: F401
        except ImportError:
            raise OptionError(
                "--suite toronto needs the Toronto data module (anmrehab.data.trsp, issues 5/6)"
            ) from None
        p.pairs, bounds, p.data = _toronto_pairs(p, data)
        p.data["pairs"] = [x["name"] for x in p.pairs]
        p.data["bounds"] = bounds.tolist()
        p.specs = _progressive_specs(p, "cartesian", bounds) + _toronto_bound_specs(p, bounds)
    return p


# ------------------------------------------------------------------------------- running
def _machine() -> dict:
    from anmrehab.experiments.reproduce import machine

    return machine()


def open_folder(p: ComparePlan, *, executor: str = "") -> dict:
    """Check (or start) ``DIR/manifest.json``; a folder made with other settings is refused."""
    out = p.out
    if out.exists() and not out.is_dir():
        raise OptionError(f"--out {out}: is a file; give a folder (it is created if missing)")
    path = out / MANIFEST
    now = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
    settings = json.loads(json.dumps(p.settings()))
    if path.is_file():
        try:
            manifest = json.loads(path.read_text())
        except (OSError, json.JSONDecodeError) as exc:
            raise OptionError(f"{path}: unreadable manifest ({exc}); use a new --out") from None
        if manifest.get("settings") != settings:
            old = manifest.get("settings", {})
            diffs = [k for k in sorted(set(old) | set(settings)) if old.get(k) != settings.get(k)]
            raise OptionError(
                f"--out {out}: holds a comparison made with other settings (differs in "
                f"{', '.join(diffs[:4])}); refusing to mix them: use another --out folder"
            )
    elif (out / RUNS).exists():
        raise OptionError(
            f"--out {out}: has a runs/ folder but no {MANIFEST}; use another --out folder"
        )
    else:
        manifest = {
            "format": 1,
            "command": "anmrehab compare",
            "settings": settings,
            "started": now,
            "invocations": [],
        }
    manifest.update(
        status="running", runs_total=len(p.specs), evals_total=p.cost, machine=_machine()
    )
    manifest["invocations"].append({"started": now, "executor": executor})
    out.mkdir(parents=True, exist_ok=True)
    atomic_write_json(path, manifest)
    return manifest


def run(p: ComparePlan, executor, progress=None) -> dict[str, dict]:
    """Execute every run not yet in ``DIR/runs``, most expensive first; return all records.

    ``progress(runs_done, runs_total, evals_done, evals_total)`` is called at the start and
    after each run. Each finished run is written at once, so an interruption loses only the
    runs in flight.
    """
    from anmrehab.experiments.runs import run_plan

    return run_plan(
        p.specs,
        executor,
        p.store,
        progress,
        total=p.cost,
        size=lambda s: s.cost,
        fn=execute,
        priority=lambda s: -_weight(s),
    )


def _weight(spec: CompareSpec) -> float:
    """Rough relative cost of a run, to start the longest first (random search simulates a
    whole fresh subnet per evaluation; a bound makes one)."""
    per_eval = {"random": 6.0, "anm": 1.0, "cmaes": 0.3, "ga": 0.2, "ik": 0.0}
    return spec.cost * per_eval.get(spec.learner, 0.0) + (500 if spec.learner == "ik" else 0)


def finish(p: ComparePlan, manifest: dict, records: dict, *, wall_time_s: float) -> dict:
    now = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
    manifest["invocations"][-1].update(finished=now, wall_time_s=round(wall_time_s, 2))
    manifest.update(status="done", finished=now)
    manifest["wall_time_s"] = round(
        sum(i.get("wall_time_s", 0.0) for i in manifest["invocations"]), 2
    )
    manifest["run_time_s"] = round(sum(r.get("elapsed_s", 0.0) for r in records.values()), 2)
    atomic_write_json(p.out / MANIFEST, manifest)
    return manifest


# ------------------------------------------------------------------------------- tables
def _rec(records, experiment, key, seed):
    return records.get(f"{experiment}/{key}.s{seed}")


def _fmt_wins(v) -> str:
    v = np.asarray(v, bool)
    return f"{int(v.sum())}/{v.size}"


def _ratio(a: float, b: float) -> float:
    return a / b if b > 0 and math.isfinite(a) else math.nan


def _quant(frame: pd.DataFrame, keys: list[str], cols: list[str]) -> pd.DataFrame:
    rows = []
    for kv, g in frame.groupby(keys, sort=False):
        kv = kv if isinstance(kv, tuple) else (kv,)
        row = dict(zip(keys, kv, strict=True))
        row["n"] = len(g)
        for c in cols:
            s = spread(g[c].tolist())
            row[c], row[f"{c}_q25"], row[f"{c}_q75"] = s["median"], s["q25"], s["q75"]
        rows.append(row)
    return pd.DataFrame(rows)


def world_frame(p: ComparePlan, records: dict) -> pd.DataFrame:
    """One row per (learner, task, seed) of the final-DTW runs: final and at the target
    budget, over the best constant, wall time and evaluations."""
    rows = []
    exp = "world" if p.suite == "world" else "direct"
    keys = [c for c in world.combos() if p.scale.combos is None or c in p.scale.combos]
    if p.suite != "world":
        keys = [x["name"] for x in p.pairs]
    for name in (*LEARNERS, *BOUNDS):
        for k in keys:
            for s in p.seeds:
                rec = _rec(records, exp, f"{name}/{k}", s)
                if rec is None:
                    continue
                leg = rec["legs"][0]
                bc = leg["best_constant"]
                rows.append(
                    {
                        "learner": name,
                        "task": k,
                        "seed": s,
                        "final": leg["final"],
                        "at_target_budget": leg_at(leg, p.scale.target_cycles * p.per_cycle),
                        "best_constant": bc,
                        "final_over_constant": _ratio(leg["final"], bc),
                        "n_evals": leg["n_evals"],
                        "budget": leg["budget"],
                        "wall_s": leg["wall_s"],
                        "unreachable": leg["info"].get("unreachable"),
                    }
                )
    return pd.DataFrame(rows)


def _wins_against_anm(wf: pd.DataFrame) -> pd.DataFrame:
    """Per (learner, task, seed): does the ANM end lower, and ANM / learner."""
    anm = wf[wf.learner == "anm"].set_index(["task", "seed"])["final"]
    out = wf.copy()
    idx = list(zip(out.task, out.seed, strict=True))
    out["anm_final"] = [anm.get(i, math.nan) for i in idx]
    out["anm_lower"] = out["anm_final"] < out["final"]
    # ANM / this, where "this" is a learner or a bound above zero (IK and the target reach ~0)
    out["anm_over_learner"] = [
        _ratio(a, b) if b > 1e-6 * c else math.nan
        for a, b, c in zip(out["anm_final"], out["final"], out["best_constant"], strict=True)
    ]
    is_anm = out.learner == "anm"
    out.loc[is_anm, "anm_over_learner"] = math.nan
    return out


def _world_tables(p: ComparePlan, records: dict) -> tuple[list[Table], pd.DataFrame]:
    wf = _wins_against_anm(world_frame(p, records))
    if wf.empty:
        return [], wf
    budget = int(wf["budget"].max())
    names = [n for n in (*LEARNERS, *BOUNDS) if n in set(wf.learner)]
    # the headline: one row per learner
    summ = _quant(wf, ["learner"], ["final", "final_over_constant", "wall_s", "anm_over_learner"])
    g = wf.groupby("learner", sort=False)
    summ["anm_wins"] = [
        "" if n == "anm" else _fmt_wins(g.get_group(n)["anm_lower"]) for n in summ["learner"]
    ]
    summ["evals"] = [int(g.get_group(n)["n_evals"].median()) for n in summ["learner"]]
    summ["anm_seed_wins"] = [_seed_wins(wf, n) for n in summ["learner"]]
    summ.insert(1, "label", [LABELS[n] for n in summ["learner"]])
    head = Table(
        f"compare_{p.suite}_summary",
        f"Final DTW after {budget:,} fitness evaluations, every learner ({len(p.seeds)} seeds)",
        ["label"],
        ["learner"],
        summ,
        wf,
        [
            Column("evaluations", "evals", fmt=",.0f", spread=False),
            Column("final DTW", "final", fmt=".3f"),
            Column("final / best constant", "final_over_constant", fmt=".3f"),
            Column("ANM / this (per task and seed)", "anm_over_learner", fmt=".2f"),
            Column("ANM lower (task × seed)", "anm_wins", fmt="", spread=False),
            Column("ANM lower (seeds)", "anm_seed_wins", fmt="", spread=False),
            Column("wall time per run, s", "wall_s", fmt=".3f"),
        ],
        notes=[
            "Median [q25–q75] over every (task, seed); 'ANM / this' > 1 means the ANM ends "
            "higher (worse) than this learner. 'ANM lower (seeds)': seeds whose median over "
            "tasks of final / best constant is lower for the ANM.",
            "Bounds (inverse kinematics, identity, best constant, target) read the target and "
            "make one evaluation; they are floors and checks, not learners.",
        ],
        findings=_world_findings(wf),
    )
    # per task: the median final DTW of every learner
    per = _quant(wf, ["task", "learner"], ["final"])
    wide = per.pivot(index="task", columns="learner", values="final")
    q25 = per.pivot(index="task", columns="learner", values="final_q25")
    q75 = per.pivot(index="task", columns="learner", values="final_q75")
    order = list(dict.fromkeys(wf.task))
    rows = []
    for t in order:
        row = {"task": t, "best_constant": float(wf[wf.task == t]["best_constant"].median())}
        for n in names:
            row[n], row[f"{n}_q25"], row[f"{n}_q75"] = wide.at[t, n], q25.at[t, n], q75.at[t, n]
        rows.append(row)
    tab = pd.DataFrame(rows)
    if p.suite == "world":
        tab.insert(1, "movement", [world.label(t) for t in tab["task"]])
        keys, headers = ["movement"], ["target"]
    else:
        keys, headers = ["task"], ["pair"]
    cols = [Column("best constant", "best_constant", fmt=".2f", spread=False)]
    cols += [Column(LABELS[n], n, fmt=".2f") for n in names if n not in ("constant", "target")]
    per_task = Table(
        f"compare_{p.suite}_tasks",
        f"Final DTW per task after {budget:,} evaluations (median [IQR] over seeds)",
        keys,
        headers,
        tab,
        wf[["learner", "task", "seed", "final", "best_constant"]],
        cols,
        notes=[
            "World: the input is the seed's random movement, the target the movement (the "
            "Table 3 design); Toronto: the compensatory movement is the input, the normal one "
            "the target."
        ],
    )
    budgets = _budget_table(p, records, wf)
    return [head] + ([budgets] if budgets is not None else []) + [per_task], wf


#: Fractions of the world budget at which the budget table reads every learner's curve.
CHECKPOINTS = (1 / 200, 1 / 100, 1 / 40, 1 / 20, 1 / 10, 1 / 4, 1 / 2, 1.0)


def _budget_table(p: ComparePlan, records: dict, wf: pd.DataFrame) -> Table | None:
    """Best DTW / best constant at a few evaluation counts: where along the budget each
    learner stands, and in how many (task, seed) pairs the ANM is lower than each."""
    exp = "world" if p.suite == "world" else "direct"
    budget = int(wf["budget"].max())
    evals = sorted({max(1, round(f * budget)) for f in CHECKPOINTS})
    rows = []
    for name in LEARNERS:
        for t, s in dict.fromkeys(zip(wf.task, wf.seed, strict=True)):
            rec = _rec(records, exp, f"{name}/{t}", s)
            if rec is None:
                continue
            leg = rec["legs"][0]
            row = {"learner": name, "task": t, "seed": s}
            for e in evals:
                row[f"e{e}"] = _ratio(leg_at(leg, e), leg["best_constant"])
            rows.append(row)
    per = pd.DataFrame(rows)
    if per.empty:
        return None
    cols = [f"e{e}" for e in evals]
    summ = _quant(per, ["learner"], cols)
    anm = per[per.learner == "anm"].set_index(["task", "seed"])
    lines = []
    for name in LEARNERS[1:]:
        x = per[per.learner == name].set_index(["task", "seed"])
        both = anm.index.intersection(x.index)
        wins = [f"{int((anm.loc[both, c] < x.loc[both, c]).sum())}" for c in cols]
        lines.append(
            f"ANM lower than {LABELS[name]} in (of {len(both)}): "
            + ", ".join(f"{w} at {e:,}" for w, e in zip(wins, evals, strict=True))
            + " evaluations."
        )
    summ.insert(1, "label", [LABELS[n] for n in summ["learner"]])
    return Table(
        f"compare_{p.suite}_budgets",
        "Best DTW / best constant along the budget (median [IQR] over task and seed)",
        ["label"],
        ["learner"],
        summ,
        per,
        [Column(f"{e:,} evals", f"e{e}", fmt=".3f") for e in evals],
        notes=[
            f"Read from the same runs as the final-DTW table ({budget:,} evaluations each); "
            f"{p.per_cycle} evaluations are one ANM cycle."
        ],
        findings=lines,
    )


def _seed_wins(wf: pd.DataFrame, name: str) -> str:
    """Seeds where the ANM's median (over tasks) of final / best constant is the lower."""
    if name == "anm":
        return ""
    per = wf.groupby(["learner", "seed"])["final_over_constant"].median()
    seeds = sorted(set(wf[wf.learner == name].seed) & set(wf[wf.learner == "anm"].seed))
    return _fmt_wins([per[("anm", s)] < per[(name, s)] for s in seeds])


def _world_findings(wf: pd.DataFrame) -> list[str]:
    out = []
    anm = wf[wf.learner == "anm"]
    if anm.empty:
        return out
    out.append(
        f"ANM: median final DTW {anm['final'].median():.3f}, "
        f"{anm['final_over_constant'].median():.3f}× the best constant."
    )
    for n in ("random", "ga", "cmaes", "ik", "identity"):
        x = wf[wf.learner == n]
        if x.empty:
            continue
        ratio = x["anm_over_learner"].median()
        how = f"; median ANM / {LABELS[n]} = {ratio:.2f}" if math.isfinite(ratio) else ""
        out.append(
            f"Against {LABELS[n]}: the ANM ends lower in {_fmt_wins(x['anm_lower'])} "
            f"(task, seed) pairs{how}."
        )
    return out


def transfer_frame(p: ComparePlan, records: dict) -> pd.DataFrame:
    rows = []
    b = p.per_cycle
    for name in LEARNERS:
        for s in p.seeds:
            rec = _rec(records, "transfer", f"{name}/from-{SOURCE}", s)
            if rec is None:
                continue
            for leg in rec["legs"][1:]:
                c = leg["label"]
                wrec = _rec(records, "world", f"{name}/{c}", s)
                if wrec is None:
                    continue
                wl = wrec["legs"][0]
                cold = leg_at(wl, p.scale.target_cycles * b)
                total = leg_at(wl, p.scale.world_cycles * b)
                bc = leg["best_constant"]
                rows.append(
                    {
                        "learner": name,
                        "target": c,
                        "seed": s,
                        "best_constant": bc,
                        "carry_over": leg["carry_over"],
                        "warm": leg["final"],
                        "cold": cold,
                        "cold_total": total,
                        "carry_over_c": _ratio(leg["carry_over"], bc),
                        "warm_c": _ratio(leg["final"], bc),
                        "cold_c": _ratio(cold, bc),
                        "cold_total_c": _ratio(total, bc),
                        "warm_wins": leg["final"] < cold,
                        "warm_wins_total": leg["final"] < total,
                    }
                )
    return pd.DataFrame(rows)


def _transfer_table(p: ComparePlan, records: dict) -> tuple[Table | None, pd.DataFrame]:
    tf = transfer_frame(p, records)
    if tf.empty:
        return None, tf
    sc, b = p.scale, p.per_cycle
    summ = _quant(tf, ["learner"], ["carry_over_c", "cold_c", "warm_c", "cold_total_c"])
    g = tf.groupby("learner", sort=False)
    summ["warm_wins"] = [_fmt_wins(g.get_group(n)["warm_wins"]) for n in summ["learner"]]
    summ["warm_wins_total"] = [
        _fmt_wins(g.get_group(n)["warm_wins_total"]) for n in summ["learner"]
    ]
    summ.insert(1, "label", [LABELS[n] for n in summ["learner"]])
    n_t, n_s = sc.target_cycles * b, sc.world_cycles * b
    findings = []
    for _, r in summ.iterrows():
        findings.append(
            f"{r['label']}: warm beats cold at {n_t:,} evaluations in {r['warm_wins']} "
            f"(target, seed) pairs and cold at {n_s:,} in {r['warm_wins_total']}; median "
            f"warm {r['warm_c']:.3f}×, cold {r['cold_c']:.3f}× the best constant."
        )
    t = Table(
        "compare_transfer",
        f"Transfer (Table 8 design): warm start from the 4-DOF movement against cold start, "
        f"every learner ({len(tf.target.unique())} targets × {len(p.seeds)} seeds)",
        ["label"],
        ["learner"],
        summ,
        tf,
        [
            Column("carry-over / best constant", "carry_over_c", fmt=".3f"),
            Column(f"cold, {n_t:,} evals / b.c.", "cold_c", fmt=".3f"),
            Column(f"warm, {n_t:,} evals / b.c.", "warm_c", fmt=".3f"),
            Column(f"cold, {n_s:,} evals / b.c.", "cold_total_c", fmt=".3f"),
            Column("warm < cold", "warm_wins", fmt="", spread=False),
            Column(f"warm < cold at {n_s:,}", "warm_wins_total", fmt="", spread=False),
        ],
        notes=[
            f"Source: the 4-DOF movement learned from scratch for {sc.source_cycles * b:,} "
            f"evaluations (the beginning of the learner's world run of it); each other "
            f"movement then learns {n_t:,} evaluations from its end state. Input: the seed's "
            f"random movement throughout (as in experiments/transfer.py).",
            "DTWs are divided by the target's best-constant DTW (b.c.), then the median over "
            "(target, seed) is taken. The carry-over is the carried solution on the new target "
            "before any evaluation (not charged to the budget).",
        ],
        findings=findings,
    )
    return t, tf


def progressive_frame(p: ComparePlan, records: dict) -> pd.DataFrame:
    rows = []
    for name in LEARNERS:
        for pair in p.pairs:
            for s in p.seeds:
                d = _rec(records, "direct", f"{name}/{pair['name']}", s)
                pr = _rec(records, "progressive", f"{name}/{pair['name']}", s)
                if d is None or pr is None:
                    continue
                dl, last = d["legs"][0], pr["legs"][-1]
                bc = dl["best_constant"]
                rows.append(
                    {
                        "learner": name,
                        "pair": pair["name"],
                        "seed": s,
                        "best_constant": bc,
                        "direct": dl["final"],
                        "progressive": last["final"],
                        "direct_c": _ratio(dl["final"], bc),
                        "progressive_c": _ratio(last["final"], bc),
                        "last_carry_over_c": _ratio(last["carry_over"] or math.nan, bc),
                        "progressive_wins": last["final"] < dl["final"],
                        "evals_direct": dl["n_evals"],
                        "evals_progressive": sum(x["n_evals"] for x in pr["legs"]),
                    }
                )
    return pd.DataFrame(rows)


def _progressive_table(p: ComparePlan, records: dict) -> tuple[Table | None, pd.DataFrame]:
    pf = progressive_frame(p, records)
    if pf.empty:
        return None, pf
    summ = _quant(pf, ["learner"], ["direct_c", "progressive_c", "last_carry_over_c"])
    g = pf.groupby("learner", sort=False)
    summ["wins"] = [_fmt_wins(g.get_group(n)["progressive_wins"]) for n in summ["learner"]]
    summ["evals"] = [int(g.get_group(n)["evals_direct"].median()) for n in summ["learner"]]
    summ.insert(1, "label", [LABELS[n] for n in summ["learner"]])
    findings = [
        f"{r['label']}: progressive ends lower than direct in {r['wins']} (pair, seed) "
        f"runs; median {r['progressive_c']:.3f}× against {r['direct_c']:.3f}× the best constant."
        for _, r in summ.iterrows()
    ]
    pairs = ", ".join(x["name"] for x in p.pairs)
    t = Table(
        f"compare_{p.suite}_progressive",
        f"Progressive against direct learning (Tables 22–23 design), every learner, at equal "
        f"total evaluations ({len(p.pairs)} pairs × {len(p.seeds)} seeds)",
        ["label"],
        ["learner"],
        summ,
        pf,
        [
            Column("evaluations", "evals", fmt=",.0f", spread=False),
            Column("direct / best constant", "direct_c", fmt=".3f"),
            Column("progressive / best constant", "progressive_c", fmt=".3f"),
            Column("last stage's carry-over / b.c.", "last_carry_over_c", fmt=".3f"),
            Column("progressive < direct", "wins", fmt="", spread=False),
        ],
        notes=[
            f"Pairs (input > target): {pairs}. Progressive: {K_INTERMEDIATE} intermediate "
            f"trajectories by linear interpolation (anmrehab.rehab.progressive), "
            f"{K_INTERMEDIATE + 1} stages of equal budget, each starting from the previous "
            f"stage's end state with the previous stage's output as its input (the paper's "
            f"§4.2.3). Direct: one stage from the input to the target with the whole budget.",
            "Both are scored against the final target, divided by its best-constant DTW.",
        ],
        findings=findings,
    )
    return t, pf


# ------------------------------------------------------------------------------- figures
def _curve_band(legs: list[dict], label: str, color: str | None, scale: float = 1.0, n=240):
    h = np.vstack([leg_history(x) / scale for x in legs])
    x = np.unique(np.linspace(1, h.shape[1], min(n, h.shape[1])).astype(int))
    q25, med, q75 = np.quantile(h[:, x - 1], [0.25, 0.5, 0.75], axis=0)
    return Band(label, x, med, q25, q75, color=color)


def _world_curves(p: ComparePlan, records: dict, wf: pd.DataFrame) -> list[CurveFigure]:
    exp = "world" if p.suite == "world" else "direct"
    tasks = list(dict.fromkeys(wf.task))
    panels, pooled = [], {n: [] for n in LEARNERS}
    for t in tasks:
        bands, bc = [], float(wf[wf.task == t]["best_constant"].median())
        for n in LEARNERS:
            legs = [
                r["legs"][0]
                for s in p.seeds
                if (r := _rec(records, exp, f"{n}/{t}", s)) is not None
            ]
            if legs:
                bands.append(_curve_band(legs, LABELS[n], COLORS[n]))
                pooled[n] += [dict(x, _bc=x["best_constant"]) for x in legs]
        ik = wf[(wf.task == t) & (wf.learner == "ik")]["final"]
        hl = [(bc, "best-constant DTW")]
        if not ik.empty and ik.median() > 1e-3 * bc:
            hl.append((float(ik.median()), "inverse kinematics"))
        title = world.label(t) if p.suite == "world" else t
        panels.append(Panel(title, bands, hlines=hl))
    pooled_bands = []
    for n, legs in pooled.items():
        if legs:
            h = np.vstack([leg_history(x) / x["_bc"] for x in legs])
            x = np.unique(np.linspace(1, h.shape[1], min(240, h.shape[1])).astype(int))
            q25, med, q75 = np.quantile(h[:, x - 1], [0.25, 0.5, 0.75], axis=0)
            pooled_bands.append(Band(LABELS[n], x, med, q25, q75, color=COLORS[n]))
    return [
        CurveFigure(
            f"compare_{p.suite}_pooled",
            "Best DTW / best-constant DTW against fitness evaluations, all tasks pooled",
            [Panel("all tasks and seeds", pooled_bands, hlines=[(1.0, "best constant")])],
            ncols=1,
            xlabel="fitness evaluations",
            ylabel="best DTW / best constant",
            panel_size=(6.0, 3.6),
            caption="Median and inter-quartile band over every (task, seed).",
        ),
        CurveFigure(
            f"compare_{p.suite}_curves",
            "Best DTW against fitness evaluations, per task (median and IQR over seeds)",
            panels,
            ncols=5 if len(panels) > 8 else 4,
            xlabel="fitness evaluations",
            caption="Dashed: the best-constant DTW (and the inverse-kinematics floor where it "
            "is above zero).",
        ),
    ]


def _bars(fig_id, title, frame, cols, labels, colors) -> BarFigure:
    series = []
    for c, lab, col in zip(cols, labels, colors, strict=True):
        med, lo, hi = [], [], []
        for n in LEARNERS:
            s = spread(frame[frame.learner == n][c].tolist())
            med.append(s["median"])
            lo.append(s["q25"])
            hi.append(s["q75"])
        series.append(BarSeries(lab, np.array(med), np.array(lo), np.array(hi), color=col))
    return BarFigure(
        fig_id,
        title,
        [LABELS[n] for n in LEARNERS],
        series,
        ylabel="DTW / best constant",
        markers=[(np.ones(len(LEARNERS)), "best constant")],
        caption="Median with IQR whiskers over (task, seed).",
    )


# ------------------------------------------------------------------------------- results
def results(p: ComparePlan, records: dict) -> list[ExperimentResult]:
    """The comparison's sections: tables and figures, ready for :func:`write_report`."""
    sections = []
    world_tabs, wf = _world_tables(p, records)
    b = p.per_cycle
    if world_tabs:
        what = (
            "the 15 Artificial World movements (input: the seed's random movement)"
            if p.suite == "world"
            else "the Toronto pairs (input: the compensatory movement, target: the normal one)"
        )
        sections.append(
            ExperimentResult(
                name=f"compare_{p.suite}",
                title="Final DTW at equal evaluations",
                description=(
                    f"Every learner on {what}, from scratch, with "
                    f"{int(wf['budget'].max()):,} fitness evaluations ({b} per ANM cycle); "
                    f"{len(p.seeds)} seeds."
                ),
                tables=world_tabs,
                figures=_world_curves(p, records, wf),
            )
        )
    if p.suite == "world":
        t, tf = _transfer_table(p, records)
        if t is not None:
            sections.append(
                ExperimentResult(
                    name="compare_transfer",
                    title="Transfer: warm against cold start",
                    description="The Table 8 design for every learner (see the table notes).",
                    tables=[t],
                    figures=[
                        _bars(
                            "compare_transfer_bars",
                            "Transfer: warm against cold start, per learner",
                            tf,
                            ["cold_c", "warm_c", "cold_total_c"],
                            ["cold", "warm (from the 4-DOF state)", "cold, equal total"],
                            ["#1f77b4", "#d62728", "#7f7f7f"],
                        )
                    ],
                )
            )
    t, pf = _progressive_table(p, records)
    if t is not None:
        sections.append(
            ExperimentResult(
                name=f"compare_{p.suite}_progressive",
                title="Progressive against direct learning",
                description="The Tables 22–23 design for every learner (see the table notes).",
                tables=[t],
                figures=[
                    _bars(
                        f"compare_{p.suite}_progressive_bars",
                        "Progressive against direct, per learner",
                        pf,
                        ["direct_c", "progressive_c"],
                        ["direct", f"progressive ({K_INTERMEDIATE + 1} stages)"],
                        ["#1f77b4", "#d62728"],
                    )
                ],
            )
        )
    return sections


# ------------------------------------------------------------------------------- report
def header_lines(manifest: dict) -> list[str]:
    st = manifest.get("settings", {})
    sc = st.get("scale", {})
    m = manifest.get("machine", {})
    inv = manifest.get("invocations", [{}])[-1]
    seeds = st.get("seeds", [])
    per = st.get("evals_per_cycle", 8)
    data = st.get("data", {})
    lines = [
        f"- anmrehab {st.get('anmrehab_version', '?')}, suite **{st.get('suite', '?')}**, "
        f"scale **{sc.get('name', '?')}** ({sc.get('description', '')}), {len(seeds)} seeds.",
        f"- Command: `anmrehab compare --suite {st.get('suite', '?')} --scale "
        f"{sc.get('name', '?')} --seeds {len(seeds)} --out DIR`; executor: "
        f"{inv.get('executor', '?')}.",
        f"- Budgets in fitness evaluations, {per} per ANM cycle: "
        + (
            f"world runs {sc.get('world_cycles', 0) * per:,}; transfer source "
            f"{sc.get('source_cycles', 0) * per:,} and target "
            f"{sc.get('target_cycles', 0) * per:,}; "
            if st.get("suite") == "world"
            else ""
        )
        + f"direct runs and the progressive stages together "
        f"{sc.get('progressive_cycles', 0) * per:,}.",
        f"- Data: {data.get('source', '?')}"
        + (" (**synthetic**: not the real TRSP data)" if data.get("synthetic") else "")
        + ".",
        f"- Machine: {m.get('cpu', '?')}, {m.get('cores', '?')} cores; wall time "
        f"{manifest.get('wall_time_s', '?')} s, run time summed over runs "
        f"{manifest.get('run_time_s', '?')} s ({manifest.get('runs_total', '?')} runs).",
        f"- ANM parameters digest `{st.get('params_digest', '?')}`"
        + (
            "; overrides: " + ", ".join(f"`{k}={v}`" for k, v in sc["overrides"].items())
            if sc.get("overrides")
            else " (the defaults)"
        )
        + ".",
    ]
    return lines


def render_markdown(sections, manifest: dict, *, title: str) -> str:
    """``compare.md``: the shared renderer with this comparison's header."""
    from anmrehab.report.markdown import render_markdown as render

    return render(sections, manifest, title=title, header=header_lines(manifest), reading=[])


def render_html(sections, manifest: dict, *, title: str) -> str:
    """``compare.html``: the shared renderer with this comparison's header."""
    from anmrehab.report.html import render_html as render

    return render(sections, manifest, title=title, header=header_lines(manifest), reading=[])


def write_report(out, sections, manifest: dict, *, figures: bool = True) -> list[Path]:
    """Write every table (CSV, per-seed CSV, Markdown), figure (PNG), ``compare.md`` and
    ``compare.html`` to ``out``."""
    from anmrehab.report.figures import draw
    from anmrehab.report.tables import write_table

    out = Path(out)
    title = "Baselines: the ANM against random search, a plain GA and CMA-ES "
    title += f"({manifest.get('settings', {}).get('suite', '?')})"
    if not figures:
        sections = [replace(s, figures=[]) for s in sections]
    written: list[Path] = []
    for sec in sections:
        for t in sec.tables:
            written += write_table(t, out)
        for f in sec.figures:
            written.append(draw(f, out / f"{f.id}.png"))
    written.append(
        atomic_write_text(out / "compare.md", render_markdown(sections, manifest, title=title))
    )
    written.append(
        atomic_write_text(out / "compare.html", render_html(sections, manifest, title=title))
    )
    return written


def compare(suite, scale, seeds, out, executor, *, data=None, progress=None):
    """Plan, check the folder, run, tabulate: ``(plan, records, sections, manifest)``."""
    t0 = time.perf_counter()
    p = plan(suite, scale, seeds, out, data=data)
    manifest = open_folder(p, executor=getattr(executor, "description", ""))
    records = run(p, executor, progress)
    sections = results(p, records)
    manifest = finish(p, manifest, records, wall_time_s=time.perf_counter() - t0)
    return p, records, sections, manifest
