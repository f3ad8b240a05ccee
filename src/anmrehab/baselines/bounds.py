"""Sanity bounds: three answers that need no learning, scored with the task's DTW.

- ``identity``: the learned trajectory is the input trajectory itself. On the arm there are no
  motor angles behind it: the input *trajectory* is scored as the learned trajectory (DTW of
  input against target), whether or not the arm's motors 1–4 could trace it. In the paper's
  perpetual-learning design (input = target) this is exactly 0.
- ``constant``: every point is the per-axis median of the target, the best constant under DTW
  (:func:`anmrehab.metrics.best_constant`); on the arm, again scored as a trajectory (the point
  need not be reachable). Its DTW is the ``best_constant`` every report prints.
- ``target``: the target itself; its DTW must be 0 (a check of the metric and the task).

On a Cartesian task, whose outputs are the coordinates, the bounds go through
``task.fitness`` like any learner's sequences whenever the lengths match. Each bound makes one
evaluation. They read the target, which no learner does. Transfer does not apply: a warm start
is accepted and ignored, since the answer depends on the task alone.
"""

from __future__ import annotations

import numpy as np

from anmrehab.baselines.base import (
    BOUND,
    Evaluator,
    History,
    Timer,
    check_run_args,
    finish,
    is_cartesian,
    register,
    target_of,
    unwrap,
)
from anmrehab.metrics import best_constant, dtw3

__all__ = ["Constant", "Identity", "TargetBound", "score_trajectory"]


def score_trajectory(ev: Evaluator, points: np.ndarray) -> tuple[float, np.ndarray | None]:
    """Charge one evaluation for ``points`` as the learned trajectory; return (DTW, sequences)."""
    pts = np.ascontiguousarray(np.asarray(points, dtype=np.float64))
    if is_cartesian(ev) and pts.shape[0] == int(ev.n_out):
        seqs = unwrap(ev).sequences_for(pts)  # the points, within the task's output range
        return ev.fitness(seqs), seqs
    return ev.score(dtw3(pts, target_of(ev))), None


class _Bound:
    kind = BOUND
    name = "bound"

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"

    def trajectory(self, task) -> np.ndarray:
        raise NotImplementedError

    def run(self, task, budget, rng, *, start: History | None = None) -> History:
        check_run_args(self, task, budget, rng, start)
        ev = Evaluator(task, budget)
        with Timer() as timer:
            pts = self.trajectory(ev)
            _, seqs = score_trajectory(ev, pts)
        return finish(self, ev, timer, pts, seqs, state=None, info={"warm_start": "n/a"})


@register("identity", label="identity (input)", cost_per_eval=0.0)
class Identity(_Bound):
    """Output = the input trajectory (on the arm: scored as a trajectory, no motor angles)."""

    def trajectory(self, task) -> np.ndarray:
        return np.asarray(task.input_points, dtype=np.float64)


@register("constant", label="best constant", cost_per_eval=0.0)
class Constant(_Bound):
    """Output = the per-axis median of the target, repeated: the best constant under DTW."""

    def trajectory(self, task) -> np.ndarray:
        return best_constant(target_of(task))


@register("target", label="target (check)", cost_per_eval=0.0)
class TargetBound(_Bound):
    """Output = the target itself: DTW 0 (a check of the metric)."""

    def trajectory(self, task) -> np.ndarray:
        return target_of(task)
