"""What every learner shares: the :class:`History` a run returns, the :class:`Learner` API, the
evaluation counter that enforces equal budgets, and the registry.

**The API.** A learner is an object with a ``name`` and one method::

    history = learner.run(task, budget, rng, start=None)

``task`` is any :class:`anmrehab.anm.task.Task` (the ANM's own interface); ``budget`` is the
number of fitness evaluations (calls to ``task.fitness``) the learner may make; ``rng`` is a
:class:`numpy.random.Generator`, the only source of randomness (nothing touches NumPy's global
RNG). ``start`` is the :class:`History` of an earlier run of the same learner: a **warm start**
(transfer learning). The learner's end state (``history.state``) then starts the new task.

**Counting.** Every learner sees the task through an :class:`Evaluator`, which counts calls to
``fitness`` and refuses any beyond the budget. ``history.best[i]`` is the best fitness after
evaluation ``i + 1``. A warm start first evaluates the carried solution on the new task, the
**carry-over** DTW (docs/model.md §8). That one evaluation is recorded in
``history.carry_over`` and is *not* charged to the budget, for every learner alike; the
best-so-far starts from it.

**Oracles.** The sanity bounds and inverse kinematics read the target itself, which no learner
does. They make one evaluation and ignore warm starts (``kind == "bound"``).
"""

from __future__ import annotations

import difflib
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

import numpy as np

from anmrehab.errors import AnmRehabError, OptionError
from anmrehab.tasks import CartesianTask

__all__ = [
    "REGISTRY",
    "Budget",
    "BudgetExceeded",
    "EvaluationChain",
    "Evaluator",
    "History",
    "Learner",
    "LearnerRecord",
    "Leg",
    "Timer",
    "check_run_args",
    "finish",
    "is_cartesian",
    "learner_names",
    "learner_record",
    "make_learner",
    "register",
    "target_of",
    "unwrap",
]

LEARNER = "learner"
BOUND = "bound"


class BudgetExceeded(AnmRehabError, RuntimeError):
    """A learner asked for more fitness evaluations than its budget (a bug in the learner)."""


@dataclass(frozen=True, eq=False)
class History:
    """One run of one learner on one task.

    ``best[i]`` is the best fitness (DTW) found after ``i + 1`` evaluations, counting the
    carry-over on a warm start. ``output`` is the learned (n_out, 3) trajectory and
    ``sequences`` the (G, n_out) output sequences behind it (motor angles or coordinates;
    None for a bound that has no sequences, e.g. the identity on the arm). ``state`` is the
    learner's end state: pass this History as ``start=`` to warm-start another task.
    """

    learner: str
    task: str
    budget: int
    best: np.ndarray
    wall_s: float
    output: np.ndarray
    sequences: np.ndarray | None
    carry_over: float | None = None
    state: Any = field(default=None, repr=False, compare=False)
    info: dict = field(default_factory=dict)

    @property
    def n_evals(self) -> int:
        """Fitness evaluations made (the carry-over not counted)."""
        return int(self.best.size)

    @property
    def final(self) -> float:
        """The best fitness at the end of the run."""
        return float(self.best[-1]) if self.best.size else math.nan

    def best_at(self, evals) -> np.ndarray:
        """Best fitness after each of ``evals`` evaluations (a step function).

        Past the last evaluation the final value holds (a learner that stopped early, or a
        bound that needs one evaluation); before the first it is the carry-over (or NaN).
        """
        e = np.asarray(evals, dtype=np.int64)
        before = math.nan if self.carry_over is None else float(self.carry_over)
        if self.best.size == 0:
            return np.full(e.shape, before)
        idx = np.clip(e, 1, self.best.size) - 1
        return np.where(e >= 1, self.best[idx], before)


@runtime_checkable
class Learner(Protocol):
    """``run(task, budget, rng, start=None) -> History``; see the module docstring."""

    name: str
    kind: str  # "learner" or "bound"

    def run(
        self,
        task,
        budget: int,
        rng: np.random.Generator,
        *,
        start: History | None = None,
    ) -> History: ...


class Evaluator:
    """A task seen through a counter: ``fitness`` calls are counted, capped and recorded.

    Every other attribute is the wrapped task's, so the ANM (which reads ``n_groups``,
    ``output_bounds``, ``sigmoid`` …) can learn against it unchanged.
    """

    def __init__(self, task, budget: int):
        self._task = task
        self.budget = int(budget)
        self.values: list[float] = []
        self.carry_over: float | None = None
        self._charging = True

    def __getattr__(self, name):  # everything but fitness is the task's
        if name.startswith("__") or name == "_task":
            raise AttributeError(name)
        return getattr(self._task, name)

    @property
    def task(self):
        return self._task

    @property
    def used(self) -> int:
        return len(self.values)

    @property
    def remaining(self) -> int:
        return self.budget - len(self.values)

    def fitness(self, seqs) -> float:
        value = float(self._task.fitness(seqs))
        if not self._charging:
            if self.carry_over is not None:
                raise BudgetExceeded("a warm start evaluated its carried solution twice")
            self.carry_over = value
            return value
        if len(self.values) >= self.budget:
            raise BudgetExceeded(
                f"{self._task.name}: evaluation {len(self.values) + 1} is over the budget of "
                f"{self.budget}"
            )
        self.values.append(value)
        return value

    def score(self, value: float) -> float:
        """Charge one evaluation computed outside ``fitness`` (a bound's trajectory DTW)."""
        if len(self.values) >= self.budget:
            raise BudgetExceeded(f"{self._task.name}: over the budget of {self.budget}")
        self.values.append(float(value))
        return float(value)

    def carry(self, fn: Callable[[], Any]):
        """Run ``fn`` with the next ``fitness`` call recorded as the carry-over, not charged."""
        self._charging = False
        try:
            return fn()
        finally:
            self._charging = True

    def best_so_far(self) -> np.ndarray:
        v = np.asarray(self.values, dtype=np.float64)
        if self.carry_over is not None:
            v = np.minimum(v, self.carry_over)
        return np.minimum.accumulate(v) if v.size else v


def unwrap(task):
    """The task under any :class:`Evaluator`."""
    while isinstance(task, Evaluator):
        task = task.task
    return task


def is_cartesian(task) -> bool:
    """Whether the task's output sequences are the trajectory's coordinates themselves."""
    return isinstance(unwrap(task), CartesianTask)


def target_of(task) -> np.ndarray:
    t = unwrap(task)
    if not hasattr(t, "target"):
        raise OptionError(
            f"task {getattr(t, 'name', t)!r} has no .target: the sanity bounds and inverse "
            f"kinematics are oracles that read it (use an ArmTask or a CartesianTask)"
        )
    return np.ascontiguousarray(np.asarray(t.target, dtype=np.float64))


class Timer:
    """Wall time of a run (``time.perf_counter``)."""

    def __enter__(self) -> Timer:
        self.t0 = time.perf_counter()
        self.elapsed = 0.0
        return self

    def __exit__(self, *exc) -> None:
        self.elapsed = time.perf_counter() - self.t0


def check_run_args(learner, task, budget, rng, start) -> None:
    """The checks every ``run`` makes, with messages that say what to do."""
    if isinstance(budget, bool) or not isinstance(budget, int | np.integer) or budget < 1:
        raise OptionError(
            f"{learner.name}: budget must be an integer ≥ 1 evaluation, got {budget!r}"
        )
    if not isinstance(rng, np.random.Generator):
        raise OptionError(
            f"{learner.name}: rng must be a numpy.random.Generator "
            f"(np.random.default_rng(seed)), got {type(rng).__name__}"
        )
    if start is not None:
        if not isinstance(start, History):
            raise OptionError(f"{learner.name}: start must be the History of an earlier run")
        if start.learner != learner.name:
            raise OptionError(
                f"{learner.name}: cannot warm-start from a {start.learner!r} run; a learner "
                f"starts only from its own end state"
            )


def finish(
    learner,
    ev: Evaluator,
    timer: Timer,
    output,
    sequences,
    state,
    info: dict | None = None,
) -> History:
    """Build the History of a run from its evaluator."""
    return History(
        learner=learner.name,
        task=str(getattr(ev.task, "name", "")),
        budget=ev.budget,
        best=ev.best_so_far(),
        wall_s=float(timer.elapsed),
        output=np.ascontiguousarray(np.asarray(output, dtype=np.float64)),
        sequences=None if sequences is None else np.array(sequences, dtype=np.float64),
        carry_over=ev.carry_over,
        state=state,
        info=dict(info or {}),
    )


# --------------------------------------------------------------------------- chains
@dataclass(frozen=True)
class Budget:
    """How long one task of a chain learns: ``evaluations`` fitness evaluations, or, for a
    learner counted in cycles, until ``stop`` (a :class:`~anmrehab.rehab.progressive.StopRule`)
    says it stopped improving."""

    evaluations: int | None = None
    stop: Any = None

    def __post_init__(self):
        if (self.evaluations is None) == (self.stop is None):
            raise OptionError("a budget is either fitness evaluations or a stop rule")
        if self.evaluations is not None and (
            isinstance(self.evaluations, bool) or int(self.evaluations) < 1
        ):
            raise OptionError(f"a budget needs ≥ 1 evaluation, got {self.evaluations!r}")


@dataclass(frozen=True, eq=False)
class Leg:
    """One task of a chain, learned: its output, the best fitness after each unit (cycle or
    evaluation) of it, what it spent, and why it stopped."""

    output: np.ndarray
    history: np.ndarray
    unit: str  # "cycles" or "evaluations"
    start: int  # units the chain had spent before this task
    spent: int  # units this task spent
    evaluations: int  # fitness evaluations: spent × evaluations per cycle for the ANM
    carry_over: float | None  # the carried solution's fitness on this task (None: scratch)
    stopped: str  # "budget", "no_improvement" or "max_cycles"
    wall_s: float


class EvaluationChain:
    """Tasks learned one after another by a learner counted in evaluations, each from the end
    state of the one before (its ``run(..., start=previous)``)."""

    def __init__(self, learner: Learner, rng: np.random.Generator):
        self.learner = learner
        self.rng = rng
        self.previous: History | None = None

    def learn(self, task, budget: Budget, callback=None) -> Leg:
        if budget.evaluations is None:
            raise OptionError(
                f"the {self.learner.name} learner counts its budget in fitness evaluations and "
                f"has no stop rule; give it a number of evaluations (--evals)"
            )
        h = self.learner.run(task, int(budget.evaluations), self.rng, start=self.previous)
        self.previous = h
        return Leg(
            output=np.array(h.output),
            history=np.asarray(h.best, dtype=np.float64),
            unit="evaluations",
            start=0,
            spent=h.n_evals,
            evaluations=h.n_evals,
            carry_over=h.carry_over,
            stopped="budget",
            wall_s=h.wall_s,
        )


# --------------------------------------------------------------------------- the registry
@dataclass(frozen=True)
class LearnerRecord:
    """Everything the rest of the package knows about one learner, in one place: adding a
    learner is its module and its ``@register`` line (docs/baselines.md).

    ``label`` and ``colour`` are how tables and figures show it; ``cost_per_eval`` is the
    rough wall time of one fitness evaluation relative to the ANM's (``fixed_cost`` is paid
    once a run), so that the longest runs start first; ``options`` are the keyword options
    it is built with from a run's settings (``"params"``: the ANM parameters); ``extra`` is
    the optional module it needs (checked by :meth:`require` before any work);
    ``evals_per_cycle`` is, for a learner whose budget is counted in cycles (the ANM), how many
    fitness evaluations one cycle costs, and None for a learner counted in evaluations;
    ``chain`` makes its own chain of tasks (:meth:`start_chain`).
    """

    name: str
    factory: Callable[..., Learner]
    kind: str
    label: str
    colour: str | None = None
    cost_per_eval: float = 1.0
    fixed_cost: float = 0.0
    options: tuple[str, ...] = ()
    extra: str | None = None
    evals_per_cycle: Callable[[Any], int] | None = None
    chain: Callable[..., Any] | None = None

    @property
    def unit(self) -> str:
        """What its budget and its history are counted in: ``"cycles"`` or ``"evaluations"``."""
        return "cycles" if self.evals_per_cycle is not None else "evaluations"

    def settings(self, params) -> dict:
        """The options it is built with, JSON-ready (part of every run's digest)."""
        return {"params": params.to_dict()} if "params" in self.options else {}

    def build(self, params=None) -> Learner:
        """The learner, with the options it takes from ``params`` (the ANM parameters)."""
        kw = {"params": params} if "params" in self.options and params is not None else {}
        return self.factory(**kw)

    def start_chain(self, params, rng: np.random.Generator, callback=None):
        """A chain of tasks for this learner (``.learn(task, budget) -> Leg``): its own when it
        has one (the ANM learns a chain on one system, :meth:`ANM.set_task`), else an
        :class:`EvaluationChain`. ``callback`` is called after each cycle where there are
        cycles."""
        if self.chain is not None:
            return self.chain(params, rng, callback)
        return EvaluationChain(self.build(params), rng)

    def require(self) -> None:
        """Refuse, before any work, a learner whose optional module is missing."""
        if self.extra is not None:
            self.factory.require()


#: name -> :class:`LearnerRecord`; every learner passes the same API test.
REGISTRY: dict[str, LearnerRecord] = {}


def register(name: str, *, label: str, **record):
    """Class decorator: put a learner class in :data:`REGISTRY` under ``name``, with the
    fields of its :class:`LearnerRecord`."""

    def deco(cls):
        if name in REGISTRY:
            raise AssertionError(f"learner {name!r} registered twice")
        cls.name = name
        REGISTRY[name] = LearnerRecord(name, cls, cls.kind, label, **record)
        return cls

    return deco


def learner_names(kind: str | None = None) -> list[str]:
    """Registered learner names (only ``"learner"`` s or ``"bound"`` s if ``kind`` is given)."""
    return [n for n, c in REGISTRY.items() if kind is None or c.kind == kind]


def learner_record(name: str) -> LearnerRecord:
    """The record of learner ``name``; an unknown name suggests the closest."""
    try:
        return REGISTRY[name]
    except KeyError:
        close = difflib.get_close_matches(str(name), list(REGISTRY), n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise OptionError(
            f"unknown learner {name!r}{hint} (learners: {', '.join(REGISTRY)})"
        ) from None


def make_learner(name: str, **options) -> Learner:
    """The learner called ``name`` with ``options``; an unknown name suggests the closest."""
    return learner_record(name).factory(**options)
