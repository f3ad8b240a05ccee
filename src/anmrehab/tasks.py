"""Tasks: what the ANM learns against (input trajectory + target + decoder + metric).

- :class:`ArmTask`: the four output sequences are motor angles (Eq. 1, degrees) that drive the
  arm's motors 1–4; forward kinematics gives the fingertip trajectory, scored by DTW against
  the target (the Artificial World experiments).
- :class:`CartesianTask`: the three output sequences are the trajectory's x, y and z
  themselves (Eq. 2, metres), scored by DTW (the Toronto experiments).

Both satisfy :class:`anmrehab.anm.task.Task`. This module is where the learner meets the arm,
the data and the metrics; the learner itself imports none of them.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np

from anmrehab.anm.task import EQ1, EQ2, Sigmoid
from anmrehab.arm import joints, kinematics
from anmrehab.data.trajectory import Trajectory, validate_points
from anmrehab.errors import OptionError, ShapeError, TrajectoryError
from anmrehab.metrics import best_constant_dtw, check_dtw_range, dtw3

__all__ = ["ArmTask", "CartesianTask", "OutOfRangeWarning", "make_task"]


class OutOfRangeWarning(UserWarning):
    """A target holds values outside what the decoder can produce."""


def _points(x, name: str) -> np.ndarray:
    if isinstance(x, Trajectory):
        return np.ascontiguousarray(x.points)
    return validate_points(x, name=name)


def _bounds(b, name: str) -> np.ndarray:
    arr = np.asarray(b, dtype=np.float64)
    if arr.shape != (2, 3) or not np.all(np.isfinite(arr)) or not np.all(arr[1] > arr[0]):
        raise ShapeError(
            f"{name}: bounds must be a (2, 3) array [lo, hi] with hi > lo, got {arr.tolist()}"
        )
    with np.errstate(over="ignore"):
        if not np.all(np.isfinite(arr[1] - arr[0])):
            raise TrajectoryError(
                f"{name}: coordinates near {np.abs(arr).max():.3g} are too large to work with "
                f"(their spread overflows float64); rescale them, e.g. to metres"
            )
    return arr


class _TargetMixin:
    """What both tasks share: the target's reach checks and its best-constant DTW."""

    target: np.ndarray
    input_bounds: np.ndarray

    def out_of_range(self) -> dict | None:
        """Where the target leaves the box the decoder can produce (the input bounds: the
        dataset's bounds, or the arm's fingertip workspace), if anywhere."""
        lo, hi = self.input_bounds
        bad = (self.target < lo) | (self.target > hi)
        if not bad.any():
            return None
        return {"points": int(bad.any(axis=1).sum()), "lo": lo.tolist(), "hi": hi.tolist()}

    def _check_scale(self) -> None:
        """Outputs stay within the input bounds: refuse a target whose DTW to them could
        overflow (:func:`anmrehab.metrics.check_dtw_range`)."""
        check_dtw_range(self.target, self.input_bounds, what=f"{self.name} target")

    def best_constant_dtw(self) -> float:
        """DTW of the per-axis median of the target (docs/model.md §9): the flat line to beat."""
        return best_constant_dtw(self.target)


@dataclass
class CartesianTask(_TargetMixin):
    """Eq. 2 outputs are the learned trajectory's x, y, z; fitness = DTW to the target.

    ``bounds`` (2, 3) are the dataset's fixed per-axis bounds: the input is normalised with
    them, and (with ``output_range="task"``) each axis's output spans them.
    """

    input: np.ndarray
    target: np.ndarray
    bounds: np.ndarray
    name: str = "cartesian"
    sigmoid: Sigmoid = EQ2
    n_groups: int = field(default=3, init=False)

    def __post_init__(self):
        self.input = _points(self.input, f"{self.name} input")
        self.target = _points(self.target, f"{self.name} target")
        self.bounds = _bounds(self.bounds, self.name)
        self.input_points = self.input
        self.input_bounds = self.bounds
        self.n_out = self.target.shape[0]
        self.output_bounds = np.ascontiguousarray(self.bounds.T)
        self.rest = self.input[0].copy()  # a silent axis holds the input's start
        self._buf = np.empty((self.n_out, 3))
        self._check_scale()

    def output(self, seqs: np.ndarray) -> np.ndarray:
        return np.ascontiguousarray(np.asarray(seqs).T)

    def fitness(self, seqs: np.ndarray) -> float:
        self._buf[:] = seqs.T
        return float(dtw3(self._buf, self.target))


@dataclass
class ArmTask(_TargetMixin):
    """Eq. 1 outputs are the angles of motors 1–4; the arm's fingertip path is scored by DTW.

    The input is normalised with the arm's fingertip workspace box; each motor's output spans
    its working range (``output_range="task"``). A silent motor group outputs its rest angle
    (``silent="rest"``, the default) or the top of its range (``silent="top"``).
    """

    input: np.ndarray
    target: np.ndarray
    name: str = "arm"
    sigmoid: Sigmoid = EQ1
    n_groups: int = field(default=4, init=False)

    def __post_init__(self):
        self.input = _points(self.input, f"{self.name} input")
        self.target = _points(self.target, f"{self.name} target")
        self.input_points = self.input
        lo, hi = kinematics.workspace_bounds()
        self.input_bounds = np.stack([np.asarray(lo, float), np.asarray(hi, float)])
        self.n_out = self.target.shape[0]
        self.output_bounds = np.ascontiguousarray(np.asarray(joints.MOTOR_RANGES, float))
        self.rest = np.asarray(joints.REST_DEG[: joints.N_MOTORS], float)
        self._fk = kinematics.fingertip_motors_nb
        self._buf = np.empty((self.n_out, 3))
        self._check_scale()

    def output(self, seqs: np.ndarray) -> np.ndarray:
        out = np.empty((self.n_out, 3))
        self._fk(np.ascontiguousarray(seqs, dtype=np.float64), out)
        return out

    def fitness(self, seqs: np.ndarray) -> float:
        self._fk(seqs, self._buf)
        return float(dtw3(self._buf, self.target))


def make_task(kind: str, input, target, *, bounds=None, name: str | None = None, warn: bool = True):
    """Build an ``"arm"`` or ``"cartesian"`` task. Cartesian bounds default to a box around
    the input and target with a 10 % margin (pass the dataset's bounds to keep transfer
    consistent across tasks)."""
    if kind == "arm":
        task = ArmTask(input, target, name=name or "arm")
    elif kind == "cartesian":
        if bounds is None:
            both = np.vstack([_points(input, "input"), _points(target, "target")])
            lo, hi = both.min(axis=0), both.max(axis=0)
            with np.errstate(over="ignore", invalid="ignore"):
                span = np.maximum(hi - lo, 1e-3)
                bounds = np.stack([lo - 0.1 * span, hi + 0.1 * span])
            if not np.all(np.isfinite(bounds)):
                raise TrajectoryError(
                    f"{name or 'cartesian'}: coordinates near {np.abs(both).max():.3g} are too "
                    f"large to work with (their spread overflows float64); rescale them, e.g. "
                    f"to metres"
                )
        task = CartesianTask(input, target, bounds, name=name or "cartesian")
    else:
        raise OptionError(f"unknown task kind {kind!r}; use 'arm' or 'cartesian'")
    if warn and (oor := task.out_of_range()) is not None:
        warnings.warn(
            f"{task.name}: {oor['points']} target point(s) lie outside what the decoder can "
            f"produce (lo {np.round(oor['lo'], 3).tolist()}, hi {np.round(oor['hi'], 3).tolist()})",
            OutOfRangeWarning,
            stacklevel=2,
        )
    return task
