"""Inverse kinematics: the floor of what the decoder can reach, scored with the same DTW.

**Arm.** Each target point ``p_j`` is solved for the angles of motors 1–4 (joints 5–7 rest, as
in every Artificial World task) by bounded least squares,

    q_j = argmin_{lo ≤ q ≤ hi} ‖fingertip(q) − p_j‖²,

within the joints' working ranges (the task's ``output_bounds``), with
:func:`scipy.optimize.least_squares` (``dogbox``, polished by ``trf`` where it falls
short). Point j starts from point j − 1's solution, so the angle sequences are continuous
where the path allows; the first starts from rest. Where a start leaves a residual above
``tol``, a fixed set of other starts (rest, the middle of the ranges, and the 16
configurations at a quarter and three quarters of each range) is tried and the best kept. The
angle sequences then go through ``task.fitness`` like a learner's. Points still above ``tol``
are **unreachable**: ``info["unreachable"]`` lists them and ``info["max_residual_m"]`` says how
far off the worst is.

**Cartesian.** The outputs are the coordinates, so the reachable set is the ``output_bounds``
box: each target point is clipped into it, and the points that had to move are unreachable.

One evaluation, deterministic (``rng`` is not drawn from). Transfer does not apply: a warm start
is accepted and ignored, since the answer depends on the target alone.
"""

from __future__ import annotations

import itertools

import numpy as np
from scipy.optimize import least_squares

from anmrehab.arm.kinematics import fingertip_motors_nb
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
from anmrehab.errors import OptionError
from anmrehab.schema.base import Above, Count, option, validated
from anmrehab.tasks import ArmTask

__all__ = ["InverseKinematics", "solve_arm"]


def _fingertip_fn():
    q_buf = np.zeros((4, 1))
    out = np.zeros((1, 3))

    def tip(q: np.ndarray) -> np.ndarray:
        q_buf[:, 0] = q
        fingertip_motors_nb(q_buf, out)
        return out[0].copy()

    return tip


def _starts(lo: np.ndarray, hi: np.ndarray, rest: np.ndarray) -> list[np.ndarray]:
    starts = [np.clip(rest, lo, hi), (lo + hi) / 2]
    for f in itertools.product((0.25, 0.75), repeat=lo.size):
        starts.append(lo + np.asarray(f) * (hi - lo))
    return starts


def solve_arm(
    target: np.ndarray,
    bounds: np.ndarray,
    rest: np.ndarray,
    *,
    tol: float = 1e-6,
    max_nfev: int = 400,
) -> tuple[np.ndarray, np.ndarray]:
    """Motor angles (4, N), deg, and residuals (N,), m, for an (N, 3) fingertip target."""
    tip = _fingertip_fn()
    lo, hi = np.asarray(bounds, float)[:, 0], np.asarray(bounds, float)[:, 1]
    rest = np.asarray(rest, float)
    fallback = _starts(lo, hi, rest)
    pts = np.asarray(target, float)
    angles = np.empty((lo.size, pts.shape[0]))
    resid = np.empty(pts.shape[0])
    prev = np.clip(rest, lo, hi)

    def solve(x0, p, method):
        r = least_squares(
            lambda q: tip(q) - p,
            np.clip(x0, lo, hi),
            bounds=(lo, hi),
            method=method,
            x_scale="jac",
            xtol=1e-15,
            ftol=1e-15,
            gtol=1e-15,
            max_nfev=max_nfev,
        )
        return r.x, float(np.linalg.norm(tip(r.x) - p))

    for j, p in enumerate(pts):
        x, e = solve(prev, p, "dogbox")
        if e > tol:  # polish with the other method, then try the fixed starts
            x, e = min([(x, e), solve(x, p, "trf")], key=lambda r: r[1])
            for x0 in fallback:
                if e <= tol:
                    break
                x, e = min([(x, e), solve(x0, p, "dogbox")], key=lambda r: r[1])
        angles[:, j] = x
        resid[j] = e
        prev = x
    return angles, resid


def _is_arm(task) -> bool:
    return isinstance(unwrap(task), ArmTask)


@register("ik", label="inverse kinematics", cost_per_eval=0.0, fixed_cost=500.0)
@validated(label="ik")
class InverseKinematics:
    """The per-point inverse kinematics bound (see the module docstring)."""

    tol: Above[0, 1] = option(
        1e-6, "A point is reached when the fingertip is within this distance, m."
    )
    max_nfev: Count[1, 1_000_000] = option(
        400, "Function evaluations of one least-squares solve (kinematics, not fitness)."
    )

    kind = BOUND
    name = "ik"

    def run(self, task, budget, rng, *, start: History | None = None) -> History:
        check_run_args(self, task, budget, rng, start)
        ev = Evaluator(task, budget)
        target = target_of(ev)
        bounds = np.asarray(ev.output_bounds, float)
        with Timer() as timer:
            if is_cartesian(ev):
                seqs = unwrap(ev).sequences_for(target)  # clipped into the output range
                resid = np.linalg.norm(target - unwrap(ev).output(seqs), axis=1)
            elif _is_arm(ev):
                seqs, resid = solve_arm(
                    target,
                    bounds,
                    np.asarray(ev.rest, float),
                    tol=self.tol,
                    max_nfev=self.max_nfev,
                )
            else:
                raise OptionError(
                    f"ik: task {ev.name!r} is neither an arm task (4 motors) nor a Cartesian "
                    f"task; inverse kinematics does not apply to it"
                )
            seqs = np.ascontiguousarray(seqs)
            ev.fitness(seqs)
            output = ev.output(seqs)
        unreachable = np.flatnonzero(resid > self.tol)
        info = {
            "warm_start": "n/a",
            "unreachable": unreachable.tolist(),
            "max_residual_m": float(resid.max()) if resid.size else 0.0,
            "residuals_m": resid,
        }
        return finish(self, ev, timer, output, seqs, state=None, info=info)
