"""Progressive rehabilitation learning (paper §4.2.3, Figs. 14–15, Tables 22–25; docs/model.md §12).

Between a compensatory trajectory ``C`` and a normal one ``H`` (both N points, index-aligned)
lie ``K`` intermediate trajectories, by linear interpolation point by point [paper]:

    path_j = C + w_j · (H − C),      w_j = j / (K + 1),   j = 1 … K,

and the last stage's target is ``H`` itself (w = 1). The paper uses K = 2 (path1, path2), so
it learns three stages; K is a parameter, and K = 0 is single-stage (adaptive) learning.

The stages are learned in sequence on **one** ANM: each stage starts from the state the
previous one ended in, through :meth:`anmrehab.anm.ANM.set_task` (docs/model.md §8:
re-encode the input, re-evaluate the elite, the cycle counter carries on). The **carry-over
DTW**, the transferred elite's DTW on the new stage before any cycle, is recorded at every
stage start. The first stage's input is ``C``; what later stages see as input is
``stage_input`` (docs/model.md §12):

- ``"previous_output"`` (the paper's, default): the trajectory the previous stage learned.
  Because the ANM's input is a time code, a new input re-simulates every neuron and the
  carry-over falls back to about the level of a random start;
- ``"compensatory"``: keep ``C`` as the input of every stage (the time code stays);
- ``"previous_target"``: the previous stage's target.

How long a stage learns is either a fixed number of cycles (a total budget split evenly over
the stages, the remainder going to the last ones: Tables 22–23), or "until no improvement"
(:class:`StopRule`, Tables 24–25).
"""

from __future__ import annotations

import difflib
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from anmrehab.anm import ANM, ANMParams
from anmrehab.data.trajectory import validate_points
from anmrehab.errors import OptionError, ShapeError
from anmrehab.tasks import CARTESIAN_RANGE, CartesianTask, OutputRange

__all__ = [
    "STAGE_INPUTS",
    "ProgressiveResult",
    "StageResult",
    "StopRule",
    "interpolate_stages",
    "learn_stage",
    "run_progressive",
    "split_budget",
    "stage_names",
    "stage_weights",
]

#: What later stages take as input (docs/model.md §12); the first is the paper's (§4.2.3).
STAGE_INPUTS = ("previous_output", "compensatory", "previous_target")


def _check_k(k) -> int:
    if isinstance(k, bool) or not isinstance(k, int | np.integer) or k < 0:
        raise OptionError(
            f"the number of intermediate trajectories K must be an integer ≥ 0, got {k!r}"
        )
    return int(k)


def stage_weights(k: int) -> np.ndarray:
    """The interpolation weight of each stage's target: ``j / (K + 1)`` for j = 1 … K + 1."""
    k = _check_k(k)
    return np.arange(1, k + 2, dtype=np.float64) / (k + 1)


def stage_names(k: int) -> list[str]:
    """Names of the stage targets: ``path1`` … ``pathK``, then ``normal``."""
    return [f"path{j}" for j in range(1, _check_k(k) + 1)] + ["normal"]


def interpolate_stages(start, end, k: int) -> list[np.ndarray]:
    """The K + 1 stage targets from ``start`` towards ``end`` (both (N, 3), index-aligned):
    ``start + w_j (end − start)`` for the weights of :func:`stage_weights`; the last is ``end``
    exactly."""
    a = validate_points(start, name="compensatory trajectory")
    b = validate_points(end, name="normal trajectory")
    if a.shape != b.shape:
        raise ShapeError(
            f"interpolation needs two trajectories of the same length, got {a.shape[0]} and "
            f"{b.shape[0]} points; resample them to the same N first"
        )
    out = [a + w * (b - a) for w in stage_weights(k)[:-1]]
    return [*out, b.copy()]


def split_budget(total: int, n_stages: int) -> list[int]:
    """``total`` cycles over ``n_stages`` stages as evenly as possible, the remainder going to
    the last stages (which are closest to the normal movement)."""
    if n_stages < 1:
        raise OptionError(f"need at least one stage, got {n_stages}")
    if isinstance(total, bool) or int(total) < n_stages:
        raise OptionError(
            f"a budget of {total} cycles cannot give each of {n_stages} stages a cycle; "
            f"give at least {n_stages}"
        )
    base, rest = divmod(int(total), n_stages)
    return [base + (1 if j >= n_stages - rest else 0) for j in range(n_stages)]


@dataclass(frozen=True)
class StopRule:
    """ "Until no improvement" [default; the paper does not define it]: a stage stops after
    cycle ``c`` (counted within the stage, c > ``patience``) when its best DTW improved by at
    most ``min_improvement`` (a fraction) over the last ``patience`` cycles,

        best[c − patience] − best[c] ≤ min_improvement · best[c − patience],

    or at ``max_cycles``, whichever comes first. The best DTW never rises, so the rule depends
    only on the stage's history: :meth:`length` applied afterwards to a longer run's history
    gives the cycle at which the same run would have stopped.
    """

    patience: int = 200
    min_improvement: float = 0.01
    max_cycles: int = 3000

    def __post_init__(self):
        if isinstance(self.patience, bool) or int(self.patience) < 1:
            raise OptionError(f"StopRule.patience must be an integer ≥ 1, got {self.patience!r}")
        if not (math.isfinite(self.min_improvement) and 0 <= self.min_improvement < 1):
            raise OptionError(
                f"StopRule.min_improvement must be in [0, 1), got {self.min_improvement!r}"
            )
        if int(self.max_cycles) <= int(self.patience):
            raise OptionError(
                f"StopRule.max_cycles ({self.max_cycles}) must exceed patience ({self.patience})"
            )

    def _flat(self, history: Sequence[float], c: int) -> bool:
        """Whether the best DTW improved by at most ``min_improvement`` over the ``patience``
        cycles up to cycle ``c`` (1-based)."""
        if c <= self.patience:
            return False
        old, new = history[c - 1 - self.patience], history[c - 1]
        return bool(old - new <= self.min_improvement * old)

    def should_stop(self, history: Sequence[float]) -> bool:
        """Whether a stage whose best DTW after each of its cycles is ``history`` stops now."""
        c = len(history)
        return c >= self.max_cycles or self._flat(history, c)

    def reason(self, history: Sequence[float]) -> str:
        """Why a stage that stopped after ``history`` stopped: ``"no_improvement"`` if the
        rule holds (even at the cap), else ``"max_cycles"``."""
        return "no_improvement" if self._flat(history, len(history)) else "max_cycles"

    def length(self, history: Sequence[float]) -> tuple[int, str]:
        """The cycles a stage with this ``history`` would have run, and why it stopped:
        ``"no_improvement"``, ``"max_cycles"``, or ``"history_end"`` if ``history`` ends
        before the rule or the cap is met."""
        h = list(history)
        for c in range(1, min(len(h), self.max_cycles) + 1):
            if self._flat(h, c):
                return c, "no_improvement"
            if c == self.max_cycles:
                return c, "max_cycles"
        return len(h), "history_end"

    def to_dict(self) -> dict:
        return {
            "patience": int(self.patience),
            "min_improvement": float(self.min_improvement),
            "max_cycles": int(self.max_cycles),
        }


@dataclass
class StageResult:
    """One learned stage. DTWs are of the learned trajectory against this stage's target."""

    index: int  # 0-based
    name: str  # target name: path1 … pathK, normal
    weight: float  # interpolation weight of the target (1 = the normal movement)
    input_name: str
    input: np.ndarray  # (N, 3) the input this stage was given
    target: np.ndarray  # (N, 3)
    learned: np.ndarray  # (N, 3) the elite's output at the end of the stage
    start_cycle: int  # the learner's cycle count when the stage began
    cycles: int  # cycles this stage ran
    carry_over: float | None  # DTW of the transferred elite before any cycle (None: scratch)
    history: np.ndarray  # best DTW after each of the stage's cycles
    best_constant: float  # DTW of the best flat line on the target (docs/model.md §9)
    stopped: str  # "budget", "no_improvement" or "max_cycles"
    wall_time_s: float

    @property
    def first(self) -> float:
        return float(self.history[0])

    @property
    def final(self) -> float:
        return float(self.history[-1])


@dataclass
class ProgressiveResult:
    """Every stage of one progressive run, and the learner in its final state."""

    stages: list[StageResult]
    anm: ANM
    k: int
    stage_input: str
    stop: StopRule | None = None
    budget: list[int] | None = None
    extra: dict = field(default_factory=dict)

    @property
    def total_cycles(self) -> int:
        return sum(s.cycles for s in self.stages)

    @property
    def wall_time_s(self) -> float:
        return sum(s.wall_time_s for s in self.stages)

    @property
    def final_dtw(self) -> float:
        """The last stage's final DTW: the learned trajectory against the normal movement."""
        return self.stages[-1].final

    @property
    def carry_overs(self) -> list[float | None]:
        return [s.carry_over for s in self.stages]


def learn_stage(
    anm: ANM,
    *,
    cycles: int | None = None,
    stop: StopRule | None = None,
    callback: Callable[[ANM], object] | None = None,
) -> tuple[np.ndarray, str, float]:
    """Run ``anm`` on its current task for ``cycles`` cycles, or until ``stop`` says so.

    Returns the stage's history (best DTW after each cycle), why it stopped (``"budget"``,
    ``"no_improvement"``, ``"max_cycles"``) and its wall time in seconds.
    """
    if (cycles is None) == (stop is None):
        raise OptionError("learn_stage: give either cycles or a stop rule, not both or neither")
    if cycles is not None and (isinstance(cycles, bool) or int(cycles) < 1):
        raise OptionError(f"a stage needs at least one cycle, got {cycles!r}")
    st = anm.state
    start = len(st.history_fitness)
    t0 = time.perf_counter()
    reason = "budget"
    if cycles is not None:
        anm.run(int(cycles), callback)
    else:
        while True:
            anm.step()
            if callback is not None:
                callback(anm)
            h = st.history_fitness[start:]
            if stop.should_stop(h):
                reason = stop.reason(h)
                break
    wall = time.perf_counter() - t0
    return np.asarray(st.history_fitness[start:], dtype=np.float64), reason, wall


def _check_bounds(bounds) -> np.ndarray:
    b = getattr(bounds, "lo", None)
    if b is not None:  # a data.trsp.Bounds
        return np.stack([np.asarray(bounds.lo, float), np.asarray(bounds.hi, float)])
    return np.asarray(bounds, dtype=np.float64)


def run_progressive(
    compensatory,
    normal,
    *,
    bounds,
    k: int = 2,
    stage_input: str = "previous_output",
    cycles: int | Sequence[int] | None = None,
    stop: StopRule | None = None,
    params: ANMParams | None = None,
    rng: np.random.Generator | None = None,
    seed: int | None = None,
    anm: ANM | None = None,
    name: str = "progressive",
    callback: Callable[[ANM], object] | None = None,
    output_range: OutputRange | str = CARTESIAN_RANGE,
) -> ProgressiveResult:
    """Learn the K + 1 stages from ``compensatory`` towards ``normal`` on one ANM.

    ``bounds`` (2, 3) or a :class:`~anmrehab.data.trsp.Bounds`: the fixed normalisation of
    every stage (the same for all, so transfer sees one encoding). Give ``cycles``, a total
    budget (split by :func:`split_budget`) or one count per stage, or ``stop``, a
    :class:`StopRule` applied to every stage. The first stage starts from scratch (a new ANM
    with ``params`` and ``rng`` or ``seed``) unless ``anm`` is given: then it continues from
    that learner's state (transfer learning), and its carry-over DTW is recorded too.
    ``output_range`` (:class:`~anmrehab.tasks.OutputRange`) is resolved once over the
    compensatory and normal movements (every stage's target lies between them), so that every
    stage has the same range.
    """
    k = _check_k(k)
    if stage_input not in STAGE_INPUTS:
        close = difflib.get_close_matches(str(stage_input), STAGE_INPUTS, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise OptionError(
            f"stage_input {stage_input!r} is unknown{hint} (choose from {', '.join(STAGE_INPUTS)})"
        )
    n_stages = k + 1
    budget = None
    if (cycles is None) == (stop is None):
        raise OptionError("run_progressive: give either cycles (a budget) or a stop rule")
    if cycles is not None:
        if isinstance(cycles, int | np.integer) and not isinstance(cycles, bool):
            budget = split_budget(int(cycles), n_stages)
        else:
            budget = [int(c) for c in cycles]
            if len(budget) != n_stages or min(budget) < 1:
                raise OptionError(
                    f"give {n_stages} stage cycle counts, each ≥ 1, got {list(cycles)}"
                )
    b = _check_bounds(bounds)
    comp = validate_points(compensatory, name="compensatory trajectory")
    targets = interpolate_stages(comp, normal, k)
    names = stage_names(k)
    weights = stage_weights(k)
    chain_range = OutputRange.parse(output_range).resolve([comp, np.asarray(normal, float)])
    stages: list[StageResult] = []
    inp, inp_name = comp, "compensatory"
    for j in range(n_stages):
        if j > 0:
            prev = stages[-1]
            if stage_input == "previous_output":
                inp, inp_name = prev.learned, f"{prev.name} learned"
            elif stage_input == "previous_target":
                inp, inp_name = prev.target, prev.name
        task = CartesianTask(
            inp, targets[j], b, name=f"{name}/{names[j]}", output_range=chain_range
        )
        if anm is None:
            if rng is None and seed is None:
                raise OptionError("run_progressive: give rng or seed (or a learner to continue)")
            anm = ANM(task, params, rng=rng, seed=seed if rng is None else None)
            carry = None
        else:
            carry = float(anm.set_task(task))
        start_cycle = int(anm.state.cycle)
        hist, reason, wall = learn_stage(
            anm, cycles=None if budget is None else budget[j], stop=stop, callback=callback
        )
        stages.append(StageResult(
            index=j, name=names[j], weight=float(weights[j]), input_name=inp_name,
            input=np.array(inp), target=np.array(targets[j]),
            learned=np.array(anm.best_output()), start_cycle=start_cycle, cycles=len(hist),
            carry_over=carry, history=hist, best_constant=float(task.best_constant_dtw()),
            stopped=reason, wall_time_s=wall,
        ))  # fmt: skip
    return ProgressiveResult(stages, anm, k, stage_input, stop=stop, budget=budget)
