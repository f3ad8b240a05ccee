"""Tasks: what the ANM learns against (input trajectory + target + decoder + metric).

- :class:`ArmTask`: the four output sequences are motor angles (Eq. 1, degrees) that drive the
  arm's motors 1–4; forward kinematics gives the fingertip trajectory, scored by DTW against
  the target (the Artificial World experiments).
- :class:`CartesianTask`: the three output sequences are the trajectory's x, y and z
  (Eq. 2, metres), scored by DTW (the Toronto experiments). Where those coordinates may lie is
  the task's :class:`OutputRange`: the dataset's box (the default), a box of the user's (per
  movement class, per patient), a box around the input and the target, or the input plus a
  bounded residual. Every learner sees the same task, so every learner gets the same range.

Both satisfy :class:`anmrehab.anm.task.Task`. This module is where the learner meets the arm,
the data and the metrics; the learner itself imports none of them.
"""

from __future__ import annotations

import difflib
import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from anmrehab.anm.task import EQ1, EQ2, Sigmoid
from anmrehab.arm import joints, kinematics
from anmrehab.data.trajectory import Trajectory, validate_points
from anmrehab.errors import OptionError, ShapeError, TrajectoryError
from anmrehab.metrics import best_constant_dtw, check_dtw_range, dtw3

__all__ = [
    "CARTESIAN_RANGE",
    "OUTPUT_RANGES",
    "ArmTask",
    "CartesianTask",
    "OutOfRangeWarning",
    "OutputRange",
    "make_task",
    "resample",
]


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


#: The output range a Cartesian task gets where none is given: by ``learn --task cartesian``
#: (:func:`make_task`), the Toronto experiments and every run of the experiments' framework,
#: the patient plan and :func:`anmrehab.rehab.progressive.run_progressive` (a chain resolves it
#: once over all of its trajectories). A box around input and target, 10 % margin, that also
#: normalises the input: chosen over the dataset's box, a class box, a residual and a box
#: without the input by docs/learner-screen.md. ``CartesianTask`` itself defaults to
#: ``"bounds"`` (its given box), the range of every result made before this one.
CARTESIAN_RANGE = "around+in"

#: The kinds of :class:`OutputRange`.
OUTPUT_RANGES = ("bounds", "box", "around", "residual")
_FORMS = {
    "bounds": "bounds",
    "box": "box:LX,LY,LZ,HX,HY,HZ (+in to normalise the input with it too)",
    "around": "around or around:MARGIN (+in to normalise the input with it too)",
    "residual": "residual:R or residual:RX,RY,RZ",
}


@dataclass(frozen=True)
class OutputRange:
    """Where a Cartesian task's outputs may lie (docs/model.md §5; docs/learner-screen.md
    measures the kinds).

    Every learner outputs G = 3 sequences within the task's ``output_bounds``; the range says
    what those bounds are and what a sequence means. What a user gives for each kind:

    - ``"bounds"`` (the default): the outputs span the task's ``bounds``, the box that also
      normalises the input (the dataset's box, or whatever box the task was built with).
      Nothing more to give.
    - ``"box"``: the outputs span ``box`` = ((lo x, y, z), (hi x, y, z)) in metres: the box of
      one movement class and arm, or of one patient's trajectories
      (:func:`anmrehab.data.trsp.coordinate_bounds` makes one). Give the box; the input is
      still normalised with ``bounds``.
    - ``"around"``: a box around the task's input and target, each axis widened by ``margin``
      × its range on each side (an axis whose range is under ``min_span`` metres is first
      widened to ``min_span``, around its centre). Give the margin (default 0.1). A chain of
      tasks that must share one range (a transfer, a progressive plan) :meth:`resolve`\\ s it
      once over all of the chain's trajectories and gives every task the resulting ``"box"``.
    - ``"residual"``: the output is the input, resampled to the target's length
      (:func:`resample`), plus a residual whose coordinates lie within ± ``radius`` metres (one
      value, or one per axis). Give the radius. A silent output group then outputs the input
      itself, and a target farther than ``radius`` from the input cannot be reached.

    With ``input_box`` (short form: a ``+in`` suffix, e.g. ``around+in``) a ``"box"`` or an
    ``"around"`` also normalises the input (docs/model.md §4) in place of ``bounds``, so that the
    input's levels are spent on the same box.

    ``"bounds"``, ``"box"`` and ``"residual"`` are the same for every task of a chain when their
    values are; an ``"around"`` differs from task to task until it is resolved.
    """

    kind: str = "bounds"
    box: tuple[tuple[float, float, float], tuple[float, float, float]] | None = None
    margin: float = 0.1
    min_span: float = 0.01
    radius: tuple[float, float, float] | None = None
    input_box: bool = False

    def __post_init__(self):
        if self.kind not in OUTPUT_RANGES:
            close = difflib.get_close_matches(str(self.kind), OUTPUT_RANGES, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise OptionError(
                f"output range {self.kind!r} is unknown; use one of {', '.join(OUTPUT_RANGES)}"
                f"{hint}"
            )
        for name, low in (("margin", 0.0), ("min_span", None)):
            v = getattr(self, name)
            ok = isinstance(v, int | float) and math.isfinite(v)
            if not ok or (v < low if low is not None else v <= 0):
                rule = "≥ 0" if low is not None else "> 0 m"
                raise OptionError(f"output range: {name} must be {rule}, got {v!r}")
        if self.kind == "box":
            if self.box is None:
                raise OptionError("output range 'box' needs its box: ((lo x, y, z), (hi x, y, z))")
            box = _bounds(self.box, "output range 'box'")
            object.__setattr__(self, "box", tuple(tuple(float(v) for v in row) for row in box))
        elif self.box is not None:
            raise OptionError(f"output range {self.kind!r} takes no box (only 'box' does)")
        if self.kind == "residual":
            if self.radius is None:
                raise OptionError("output range 'residual' needs its radius in metres")
            try:
                r = np.broadcast_to(np.asarray(self.radius, dtype=np.float64), (3,))
            except ValueError:
                raise OptionError(
                    f"output range 'residual': radius must be one value or three (x, y, z), "
                    f"got {self.radius!r}"
                ) from None
            if not (np.all(np.isfinite(r)) and np.all(r > 0)):
                raise OptionError(
                    f"output range 'residual': radius must be > 0 m on every axis, got "
                    f"{np.asarray(self.radius).tolist()}"
                )
            object.__setattr__(self, "radius", tuple(float(v) for v in r))
        elif self.radius is not None:
            raise OptionError(f"output range {self.kind!r} takes no radius (only 'residual' does)")
        if self.input_box and self.kind not in ("box", "around"):
            raise OptionError(
                f"output range {self.kind!r}: only a box or an around can also normalise the "
                f"input (+in)"
            )

    @classmethod
    def parse(cls, text: str | OutputRange | None) -> OutputRange:
        """A range from its short form: ``bounds``, ``box:LX,LY,LZ,HX,HY,HZ``, ``around`` or
        ``around:MARGIN``, ``residual:R`` or ``residual:RX,RY,RZ`` (metres); a box or an around
        may end in ``+in``. ``None`` and a range are returned as they are (None: ``bounds``)."""
        if text is None:
            return cls()
        if isinstance(text, OutputRange):
            return text
        body = str(text).strip()
        input_box = body.endswith("+in")
        if input_box:
            body = body[: -len("+in")]
        kind, _, rest = body.partition(":")
        if kind not in OUTPUT_RANGES:
            cls(kind)  # the unknown-kind error, with a hint
        try:
            values = [float(v) for v in rest.split(",")] if rest.strip() else []
        except ValueError:
            values = None
        shape_ok = values is not None and (
            (kind == "bounds" and not values)
            or (kind == "box" and len(values) == 6)
            or (kind == "around" and len(values) <= 1)
            or (kind == "residual" and len(values) in (1, 3))
        )
        if not shape_ok:
            raise OptionError(f"output range {text!r}: write it as {_FORMS[kind]}")
        if kind == "box":
            return cls("box", box=(tuple(values[:3]), tuple(values[3:])), input_box=input_box)
        if kind == "around":
            margin = values[0] if values else 0.1
            return cls("around", margin=margin, input_box=input_box)
        if input_box:
            cls(kind, input_box=True, radius=1.0 if kind == "residual" else None)  # the error
        if kind == "residual":
            return cls("residual", radius=tuple(values) if len(values) == 3 else values[0])
        return cls()

    def __str__(self) -> str:
        return self._short() + ("+in" if self.input_box else "")

    def _short(self) -> str:
        if self.kind == "box":
            # every digit: a box read back from its short form is the same box
            return "box:" + ",".join(repr(v) for row in self.box for v in row)
        if self.kind == "around":
            return f"around:{self.margin!r}"
        if self.kind == "residual":
            if len(set(self.radius)) == 1:
                return f"residual:{self.radius[0]!r}"
            return "residual:" + ",".join(repr(v) for v in self.radius)
        return "bounds"

    def to_dict(self) -> dict:
        """A JSON-ready record of the range (:meth:`from_dict` reads it back)."""
        return {
            "kind": self.kind,
            "box": None if self.box is None else [list(row) for row in self.box],
            "margin": self.margin,
            "min_span": self.min_span,
            "radius": None if self.radius is None else list(self.radius),
            "input_box": self.input_box,
        }

    @classmethod
    def from_dict(cls, d: dict) -> OutputRange:
        box, radius = d.get("box"), d.get("radius")
        return cls(
            d.get("kind", "bounds"),
            box=None if box is None else (tuple(box[0]), tuple(box[1])),
            margin=float(d.get("margin", 0.1)),
            min_span=float(d.get("min_span", 0.01)),
            radius=None if radius is None else tuple(radius),
            input_box=bool(d.get("input_box", False)),
        )

    def resolve(self, trajectories) -> OutputRange:
        """An ``"around"`` made into the ``"box"`` around all ``trajectories`` ((N, 3) arrays
        or :class:`Trajectory`): give it to every task of a chain so that they share one
        range. Any other kind is returned as it is."""
        if self.kind != "around":
            return self
        arrays = [_points(t, "trajectory") for t in trajectories]
        if not arrays:
            raise OptionError("output range 'around': no trajectories to put a box around")
        both = np.vstack(arrays)
        lo, hi = both.min(axis=0), both.max(axis=0)
        with np.errstate(over="ignore", invalid="ignore"):
            mid, span = 0.5 * (lo + hi), np.maximum(hi - lo, self.min_span)
            lo, hi = mid - (0.5 + self.margin) * span, mid + (0.5 + self.margin) * span
        if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
            raise TrajectoryError(
                f"output range 'around': coordinates near {np.abs(both).max():.3g} are too "
                f"large to work with (their spread overflows float64); rescale them, e.g. to "
                f"metres"
            )
        return OutputRange("box", box=(tuple(lo), tuple(hi)), input_box=self.input_box)


def resample(points, n: int) -> np.ndarray:
    """(N, 3) points → (n, 3), linear in the normalised index (point i at i / (N − 1))."""
    pts = np.asarray(points, dtype=np.float64)
    if pts.shape[0] == n:
        return np.array(pts, order="C")
    if pts.shape[0] == 1:
        return np.repeat(pts, n, axis=0)
    src = np.linspace(0.0, 1.0, pts.shape[0])
    dst = np.linspace(0.0, 1.0, n) if n > 1 else np.zeros(1)
    return np.ascontiguousarray(np.stack([np.interp(dst, src, pts[:, a]) for a in range(3)], 1))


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

    ``bounds`` (2, 3) are the fixed per-axis bounds the input is normalised with (the dataset's,
    or a movement class's). ``output_range`` (:class:`OutputRange`) says where the outputs may
    lie: by default (``"bounds"``) each axis's output spans ``bounds``; a ``"box"`` or an
    ``"around"`` spans another box; a ``"residual"`` adds a bounded residual to the input.
    """

    input: np.ndarray
    target: np.ndarray
    bounds: np.ndarray
    name: str = "cartesian"
    sigmoid: Sigmoid = EQ2
    output_range: OutputRange = field(default_factory=OutputRange)
    n_groups: int = field(default=3, init=False)

    def __post_init__(self):
        self.input = _points(self.input, f"{self.name} input")
        self.target = _points(self.target, f"{self.name} target")
        self.bounds = _bounds(self.bounds, self.name)
        self.output_range = OutputRange.parse(self.output_range).resolve([self.input, self.target])
        self.input_points = self.input
        self.input_bounds = self.bounds
        if self.output_range.input_box:
            self.input_bounds = np.asarray(self.output_range.box, dtype=np.float64)
        self.n_out = self.target.shape[0]
        kind = self.output_range.kind
        #: What the sequences are added to: the resampled input for a residual, else None.
        self.base = resample(self.input, self.n_out) if kind == "residual" else None
        if kind == "residual":
            r = np.asarray(self.output_range.radius)
            self.output_bounds = np.ascontiguousarray(np.stack([-r, r], axis=1))
            self.rest = np.zeros(3)  # a silent axis follows the input
        else:
            box = self.bounds if kind == "bounds" else np.asarray(self.output_range.box)
            self.output_bounds = np.ascontiguousarray(box.T)
            # a silent axis holds the input's start (inside the output box)
            self.rest = np.clip(self.input[0], box[0], box[1])
        self._buf = np.empty((self.n_out, 3))
        self._check_scale()

    def reach(self) -> np.ndarray:
        """(2, 3) lo, hi of every coordinate an output can take (the residual's: around the
        input's whole path)."""
        if self.base is None:
            return np.ascontiguousarray(self.output_bounds.T)
        r = np.asarray(self.output_range.radius)
        return np.stack([self.base.min(axis=0) - r, self.base.max(axis=0) + r])

    def out_of_range(self) -> dict | None:
        """Where the target leaves what the outputs can reach, if anywhere: the output box,
        or (``"residual"``) the input ± the radius, point by point."""
        if self.base is None:
            lo, hi = self.output_bounds[:, 0], self.output_bounds[:, 1]
            bad = (self.target < lo) | (self.target > hi)
        else:
            r = np.asarray(self.output_range.radius)
            lo, hi = self.base - r, self.base + r
            bad = (self.target < lo) | (self.target > hi)
            lo, hi = lo.min(axis=0), hi.max(axis=0)
        if not bad.any():
            return None
        return {"points": int(bad.any(axis=1).sum()), "lo": lo.tolist(), "hi": hi.tolist()}

    def _check_scale(self) -> None:
        check_dtw_range(self.target, np.vstack([self.bounds, self.reach()]), what=self.name)

    def output(self, seqs: np.ndarray) -> np.ndarray:
        out = np.ascontiguousarray(np.asarray(seqs, dtype=np.float64).T)
        return out if self.base is None else out + self.base

    def fitness(self, seqs: np.ndarray) -> float:
        self._buf[:] = seqs.T
        if self.base is not None:
            self._buf += self.base
        return float(dtw3(self._buf, self.target))

    def sequences_for(self, points) -> np.ndarray:
        """The (3, n_out) sequences nearest to giving ``points`` (n_out, 3) as the output:
        the points clipped into what the outputs can reach (the sanity bounds and inverse
        kinematics score a trajectory through this)."""
        pts = np.asarray(points, dtype=np.float64)
        rel = pts if self.base is None else pts - self.base
        lo, hi = self.output_bounds[:, 0], self.output_bounds[:, 1]
        return np.ascontiguousarray(np.clip(rel, lo, hi).T)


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


def make_task(
    kind: str,
    input,
    target,
    *,
    bounds=None,
    name: str | None = None,
    warn: bool = True,
    output_range: OutputRange | str | None = None,
):
    """Build an ``"arm"`` or ``"cartesian"`` task. Cartesian bounds default to a box around
    the input and target with a 10 % margin (pass the dataset's bounds to keep transfer
    consistent across tasks). ``output_range`` (:class:`OutputRange` or its short form, e.g.
    ``"residual:0.1"``; None: :data:`CARTESIAN_RANGE`) applies to Cartesian tasks; an arm's
    outputs always span its motors' working ranges."""
    if output_range is None:
        output_range = CARTESIAN_RANGE if kind == "cartesian" else "bounds"
    rng_ = OutputRange.parse(output_range)
    if kind == "arm":
        if rng_.kind != "bounds":
            raise OptionError(
                f"output range {str(rng_)!r} applies to Cartesian tasks only; an arm task's "
                f"outputs span its motors' working ranges"
            )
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
        task = CartesianTask(input, target, bounds, name=name or "cartesian", output_range=rng_)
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
