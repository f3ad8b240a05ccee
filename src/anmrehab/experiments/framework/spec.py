"""What a run is: a pure, picklable :class:`RunSpec` of :class:`Stage` s.

A stage learns one task (an input and a target trajectory, by name) with a budget, either
from scratch (the first stage) or from the end state of an earlier stage (``after=i``): a
chain of stages is adaptive or progressive learning, several stages after the same one are
branches (transfer to many targets from one source).

A spec names its **task factory** (``task``: ``"arm"`` or ``"cartesian"``, see
:mod:`~anmrehab.experiments.framework.tasks`) and its **engine** (``engine``):

- ``"anm"``: the ANM itself, the budget counted in cycles; the record keeps the best DTW after
  every cycle, optional snapshots, and stages may learn until a :class:`StopRule` says stop;
- ``"learner"``: any learner of :mod:`anmrehab.baselines` (``learner``, built with
  ``options``), the budget counted in fitness evaluations.

Randomness: a stage with a ``stream`` draws from
``Generator(PCG64(SeedSequence([seed, stable_hash(stream)])))``. A stage without one goes on
with the generator its start state carries (the ANM's state holds it), and a first stage
without one uses the spec's stream, ``"<experiment>/<key>"`` unless ``stream`` names another.
So a run's result depends on its spec alone, never on the order, the executor or the number
of workers. :func:`stable_hash` is SHA-256 based; Python's ``hash()`` is salted per process
and is never used.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field

import numpy as np

from anmrehab.anm import ANMParams
from anmrehab.errors import OptionError
from anmrehab.rehab.progressive import StopRule
from anmrehab.tasks import CARTESIAN_RANGE, OutputRange

__all__ = [
    "ENGINES",
    "PREVIOUS",
    "Points",
    "RunSpec",
    "Stage",
    "as_points",
    "run_name",
    "stable_hash",
    "stream_rng",
]

#: A stage's ``input`` that takes the trajectory the previous stage (``after``) learned.
PREVIOUS = "@previous_output"
#: The engines that run a spec's stages (see the module docstring).
ENGINES = ("anm", "learner")

Points = tuple[tuple[float, ...], ...]


def run_name(experiment: str, key: str, seed: int) -> str:
    """A run's name, ``experiment/key.s<seed>``: how records are found (and stored)."""
    return f"{experiment}/{key}.s{seed}"


def stable_hash(text: str) -> int:
    """A 64-bit hash of ``text`` that is the same in every process and on every machine."""
    return int.from_bytes(hashlib.sha256(text.encode("utf-8")).digest()[:8], "little")


def stream_rng(seed: int, stream: str) -> np.random.Generator:
    """``Generator(PCG64(SeedSequence([seed, stable_hash(stream)])))``."""
    ss = np.random.SeedSequence([int(seed), stable_hash(stream)])
    return np.random.Generator(np.random.PCG64(ss))


def as_points(points) -> Points:
    """An array as nested tuples of floats (hashable, picklable; float64 values are exact)."""
    return tuple(tuple(float(v) for v in row) for row in np.asarray(points, dtype=np.float64))


@dataclass(frozen=True)
class Stage:
    """One task learned with ``budget`` (cycles for the ANM engine, evaluations otherwise).

    ``input`` and ``target`` name trajectories: the spec's own (``RunSpec.trajectories``),
    the task factory's (Artificial World movements such as ``"shrug+up-lift"`` or
    ``"random"``), or, for the input, :data:`PREVIOUS`. ``after`` is None for the stage that
    starts from scratch (the first one), else the index of an earlier stage whose end state
    this one starts from. ``snapshots`` are cycles, counted within the stage, at which the
    learned trajectory and its R² are recorded. With ``stop`` the stage learns until the rule
    says stop, at most ``stop.max_cycles`` cycles (which is then its budget).
    """

    input: str
    target: str
    budget: int
    after: int | None = None
    label: str = ""
    snapshots: tuple[int, ...] = ()
    stream: str = ""
    stop: StopRule | None = None

    def to_dict(self) -> dict:
        return {
            "input": self.input,
            "target": self.target,
            "budget": int(self.budget),
            "after": self.after,
            "label": self.label,
            "snapshots": list(self.snapshots),
            "stream": self.stream,
            "stop": None if self.stop is None else self.stop.to_dict(),
        }


@dataclass(frozen=True)
class RunSpec:
    """A pure description of one run; :func:`anmrehab.experiments.framework.execute` turns it
    into a record."""

    experiment: str
    key: str
    seed: int
    stages: tuple[Stage, ...]
    params: ANMParams = field(default_factory=ANMParams)
    task: str = "arm"
    engine: str = "anm"
    learner: str = "anm"
    options: str = "{}"  # JSON of the learner's options (engine "learner")
    bounds: Points | None = None  # (2, 3) fixed bounds of a cartesian task
    trajectories: tuple[tuple[str, Points], ...] = ()  # the spec's own named trajectories
    stream: str = ""  # "" means "<experiment>/<key>"
    # a cartesian task's output range (anmrehab.tasks.OutputRange), resolved once over the
    # trajectories its stages name, so that every stage of the run has the same range
    output_range: str = CARTESIAN_RANGE

    def __post_init__(self):
        OutputRange.parse(self.output_range)  # a clear error for a bad range
        if not self.stages:
            raise OptionError(f"run {self.experiment}/{self.key}: no stages")
        if self.engine not in ENGINES:
            raise OptionError(f"run {self.name}: engine {self.engine!r} is not one of {ENGINES}")
        own = {n for n, _ in self.trajectories}
        for i, st in enumerate(self.stages):
            where = f"run {self.name}: stage {i}"
            if (i == 0) != (st.after is None):
                raise OptionError(
                    f"{where}: only the first stage starts from scratch (after=None); the "
                    f"others start after an earlier one"
                )
            if st.after is not None and not 0 <= st.after < i:
                raise OptionError(f"{where} starts after stage {st.after}, not an earlier stage")
            if st.input == PREVIOUS and st.after is None:
                raise OptionError(f"{where}: a from-scratch stage has no previous output")
            if st.budget < 1 or any(not 1 <= s <= st.budget for s in st.snapshots):
                raise OptionError(f"{where}: budget must be ≥ 1 and snapshots within 1..budget")
            if st.stop is not None and (st.snapshots or st.budget != st.stop.max_cycles):
                raise OptionError(f"{where}: a stop rule's stage has budget = stop.max_cycles")
            for name in (st.input, st.target):
                if name.startswith("@") and name != PREVIOUS:
                    raise OptionError(f"{where}: unknown trajectory {name!r}")
        if self.task == "cartesian":
            used = {n for st in self.stages for n in (st.input, st.target)} - {PREVIOUS}
            if not used <= own:
                raise OptionError(f"run {self.name}: unknown trajectories {sorted(used - own)}")
        if isinstance(self.seed, bool) or int(self.seed) < 0:
            raise OptionError(f"seed must be a non-negative integer, got {self.seed!r}")

    @property
    def rng_stream(self) -> str:
        return self.stream or f"{self.experiment}/{self.key}"

    @property
    def name(self) -> str:
        return run_name(self.experiment, self.key, self.seed)

    @property
    def budget(self) -> int:
        """The run's cost: its stages' budgets (cycles or evaluations) added up; a stage with
        a stop rule counts its largest possible cost."""
        return sum(st.budget for st in self.stages)

    def trajectory(self, name: str) -> np.ndarray | None:
        """The spec's own trajectory called ``name`` (None if it has none of that name)."""
        for n, pts in self.trajectories:
            if n == name:
                return np.array(pts, dtype=np.float64)
        return None

    def to_dict(self, *, compact: bool = False) -> dict:
        """The spec as JSON; ``compact`` names each of its own trajectories by a digest of its
        points (what a record keeps: the points come from the data, whose digest the manifest
        holds)."""

        def traj(pts):
            if not compact:
                return [list(p) for p in pts]
            return hashlib.sha256(json.dumps(pts).encode()).hexdigest()[:16]

        return {
            "experiment": self.experiment,
            "key": self.key,
            "seed": int(self.seed),
            "stream": self.rng_stream,
            "task": self.task,
            "engine": self.engine,
            "learner": self.learner,
            "options": json.loads(self.options),
            "bounds": None if self.bounds is None else [list(b) for b in self.bounds],
            **({"output_range": self.output_range} if self.task == "cartesian" else {}),
            "trajectories": {n: traj(pts) for n, pts in self.trajectories},
            "stages": [st.to_dict() for st in self.stages],
            "params": self.params.to_dict(),
            "params_digest": self.params.digest(),
        }

    def digest(self) -> str:
        blob = json.dumps(self.to_dict(), sort_keys=True).encode()
        return hashlib.sha256(blob).hexdigest()[:16]
