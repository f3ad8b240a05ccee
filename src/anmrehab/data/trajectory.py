"""A 3-D trajectory: N points in space, sampled every ``dt`` seconds, with a name.

CSV format: a header line ``x,y,z`` (or ``t,x,y,z``; column order is free), then one point per
line; blank lines and comment lines starting with ``#`` are skipped. At most 20,000 points by
default, and only plain decimal numbers (:mod:`anmrehab.data.reading`). With a ``t`` column the
times must increase strictly; a non-uniform time column is resampled linearly onto a uniform
grid of the same length (and a warning says so).
"""

from __future__ import annotations

import csv
import io
import math
import os
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from anmrehab.atomic import atomic_write_text
from anmrehab.data import reading
from anmrehab.data.reading import BYTES_PER_ROW, check_input_file, parse_number
from anmrehab.errors import ShapeError, TrajectoryError
from anmrehab.schema.base import show

__all__ = ["Trajectory", "read_csv", "resample", "validate_points", "write_csv"]

#: Relative spread of time steps tolerated before a ``t`` column counts as non-uniform.
UNIFORM_TOLERANCE = 1e-6


def validate_points(points, *, name: str = "trajectory", min_points: int = 2) -> np.ndarray:
    """Return ``points`` as a C-contiguous float64 (N, 3) array, or raise a named error.

    Raises :class:`ShapeError` for a wrong shape and :class:`TrajectoryError` for NaN/inf or
    fewer than ``min_points`` points; the message gives the first bad row (0-based).
    """
    arr = np.asarray(points, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise ShapeError(
            f"{name}: expected an (N, 3) array of x, y, z points, got shape {arr.shape}"
        )
    if arr.shape[0] < min_points:
        raise TrajectoryError(
            f"{name}: has {arr.shape[0]} point(s); at least {min_points} are needed"
        )
    bad = ~np.isfinite(arr)
    if bad.any():
        row = int(np.argmax(bad.any(axis=1)))
        raise TrajectoryError(f"{name}: row {row} holds NaN or inf: {arr[row].tolist()}")
    return np.ascontiguousarray(arr)


@dataclass(frozen=True)
class Trajectory:
    """An (N, 3) float trajectory sampled every ``dt`` seconds.

    ``points`` is read-only; make a new trajectory to change it.
    """

    points: np.ndarray
    dt: float = 0.3
    name: str = ""
    t0: float = field(default=0.0)

    def __post_init__(self):
        pts = validate_points(self.points, name=self.name or "trajectory").copy()
        pts.setflags(write=False)
        object.__setattr__(self, "points", pts)
        if not (isinstance(self.dt, int | float) and math.isfinite(self.dt) and self.dt > 0):
            raise TrajectoryError(f"{self.name or 'trajectory'}: dt must be > 0, got {self.dt!r}")
        object.__setattr__(self, "dt", float(self.dt))

    def __len__(self) -> int:
        return self.points.shape[0]

    @property
    def n(self) -> int:
        return self.points.shape[0]

    @property
    def times(self) -> np.ndarray:
        """Sample times in seconds: ``t0 + k·dt``."""
        return self.t0 + self.dt * np.arange(self.n)

    @property
    def duration(self) -> float:
        return self.dt * (self.n - 1)

    def resample(self, n: int) -> Trajectory:
        """Linear resampling to ``n`` points over the same duration."""
        return resample(self, n)

    def with_name(self, name: str) -> Trajectory:
        return Trajectory(self.points, self.dt, name, self.t0)

    def __eq__(self, other) -> bool:  # arrays make the dataclass default unusable
        if not isinstance(other, Trajectory):
            return NotImplemented
        return (
            self.name == other.name
            and self.dt == other.dt
            and self.t0 == other.t0
            and np.array_equal(self.points, other.points)
        )

    __hash__ = None  # type: ignore[assignment]


def _resample_array(points: np.ndarray, n: int) -> np.ndarray:
    m = points.shape[0]
    src = np.linspace(0.0, 1.0, m)
    dst = np.linspace(0.0, 1.0, n)
    return np.stack([np.interp(dst, src, points[:, k]) for k in range(points.shape[1])], axis=1)


def resample(traj: Trajectory | np.ndarray, n: int) -> Trajectory:
    """Resample linearly to ``n`` points (n ≥ 2); the first and last points are kept."""
    if not isinstance(n, int | np.integer) or n < 2:
        raise TrajectoryError(f"resample: n must be an integer ≥ 2, got {n!r}")
    if not isinstance(traj, Trajectory):
        traj = Trajectory(traj)
    pts = _resample_array(traj.points, int(n))
    dt = traj.duration / (n - 1)
    return Trajectory(pts, dt, traj.name, traj.t0)


def _read_text(p: Path, label: str, limit: int) -> str:
    """The text of a checked regular file, or :class:`TrajectoryError`."""
    try:
        check_input_file(
            p,
            max_bytes=limit * BYTES_PER_ROW + 65_536,
            raise_with=_RAISE,
            limit=f"{limit:,} rows",
        )
    except ValueError as exc:
        raise TrajectoryError(str(exc), path=label) from None
    try:
        return p.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise TrajectoryError(f"not a UTF-8 text file ({exc.reason})", path=label) from None
    except OSError as exc:
        raise TrajectoryError(f"cannot be read ({exc.strerror})", path=label) from None


_RAISE = "raise the limit with --max-rows N (or the variable ANMREHAB_MAX_ROWS)"


def read_csv(
    path: str | os.PathLike,
    *,
    name: str | None = None,
    dt: float = 0.3,
    max_rows: int | None = None,
) -> Trajectory:
    """Read a trajectory CSV (header ``x,y,z`` with an optional ``t`` column).

    Without a ``t`` column the sampling interval is ``dt``. A file of more than ``max_rows``
    data rows (default :func:`anmrehab.data.reading.max_rows`, 20,000), a file that is not a
    regular file, and a cell that is not a plain decimal number (``1_0`` is not 10) are
    refused. Every problem raises :class:`TrajectoryError` naming the file and the line (the
    header is line 1).
    """
    p = Path(path)
    label = str(path)
    limit = reading.max_rows() if max_rows is None else int(max_rows)
    # (line number, cells) for non-blank lines that are not comments (``# ...``). The format
    # is plain numbers, so a line is split at its commas (no quoting: a cell of any length,
    # a stray quote or a NUL byte is one bad cell, never a parser error); quotes around a
    # header's names are dropped.
    numbered = [
        (i + 1, [c.strip().strip('"') for c in line.split(",")])
        for i, line in enumerate(_read_text(p, label, limit).splitlines())
        if line.strip(" \t\r\n,") and not line.lstrip().startswith("#")
    ]
    if not numbered:
        raise TrajectoryError(
            "is empty; expected a header 'x,y,z' and at least 2 points", path=label
        )
    if len(numbered) - 1 > limit:
        raise TrajectoryError(
            f"has {len(numbered) - 1:,} rows, more than the limit of {limit:,} (learning and "
            f"DTW grow with the square of the length); resample it shorter, or {_RAISE}",
            path=label,
        )
    header_line, header = numbered[0]
    cols = [c.strip().lower() for c in header]
    if (
        not set(cols) >= {"x", "y", "z"}
        or len(set(cols)) != len(cols)
        or not set(cols) <= {"t", "x", "y", "z"}
    ):
        looks_numeric = all(_is_number(c) for c in header)
        hint = " (the first line holds numbers: add a header line)" if looks_numeric else ""
        raise TrajectoryError(
            f"no valid header: expected columns x,y,z with an optional t, got "
            f"{','.join(header)!r}{hint}",
            path=label,
            line=header_line,
        )
    idx = {c: cols.index(c) for c in cols}
    ncol = len(cols)
    values = np.empty((len(numbered) - 1, ncol))
    for k, (lineno, cells) in enumerate(numbered[1:]):
        if len(cells) != ncol:
            raise TrajectoryError(
                f"has {len(cells)} column(s), the header has {ncol} ({','.join(cols)})",
                path=label,
                line=lineno,
            )
        for j, cell in enumerate(cells):
            try:
                values[k, j] = parse_number(cell)
            except ValueError as exc:
                what = (
                    f"is {show(cell.strip())} (NaN and inf are not allowed)"
                    if str(exc) == "not finite"
                    else f"is not a number: {show(cell.strip())} (write plain decimals such as "
                    f"-0.25 or 1e-3)"
                )
                raise TrajectoryError(
                    f"column {cols[j]!r} {what}", path=label, line=lineno
                ) from None
    if values.shape[0] < 2:
        raise TrajectoryError(f"has {values.shape[0]} point(s); at least 2 are needed", path=label)
    pts = values[:, [idx["x"], idx["y"], idx["z"]]]
    traj_name = name if name is not None else p.stem
    if "t" not in idx:
        return Trajectory(pts, dt, traj_name)
    t = values[:, idx["t"]]
    steps = np.diff(t)
    if (steps <= 0).any():
        k = int(np.argmax(steps <= 0))
        same = "it equals" if steps[k] == 0 else "it is below"
        raise TrajectoryError(
            f"time {float(t[k + 1]):g} does not increase ({same} the previous time "
            f"{float(t[k]):g}); times must increase strictly: remove the repeated row, or the "
            f"t column",
            path=label,
            line=numbered[k + 2][0],
        )
    step = (t[-1] - t[0]) / (len(t) - 1)
    if np.max(np.abs(steps - step)) > UNIFORM_TOLERANCE * max(step, 1e-12) + 1e-12:
        warnings.warn(
            f"{label}: the t column is not uniform; resampled linearly onto a uniform grid of "
            f"{len(t)} points every {step:g} s",
            stacklevel=2,
        )
        grid = t[0] + step * np.arange(len(t))
        pts = np.stack([np.interp(grid, t, pts[:, k]) for k in range(3)], axis=1)
    return Trajectory(pts, float(step), traj_name, float(t[0]))


def _is_number(s: str) -> bool:
    try:
        parse_number(s)
    except ValueError as exc:
        return str(exc) == "not finite"
    return True


def write_csv(traj: Trajectory, path: str | os.PathLike, *, with_time: bool = True) -> Path:
    """Write ``traj`` as CSV (``t,x,y,z``, or ``x,y,z`` without time), atomically."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    if with_time:
        w.writerow(["t", "x", "y", "z"])
        for ti, (x, y, z) in zip(traj.times, traj.points):
            w.writerow([repr(float(ti)), repr(float(x)), repr(float(y)), repr(float(z))])
    else:
        w.writerow(["x", "y", "z"])
        for x, y, z in traj.points:
            w.writerow([repr(float(x)), repr(float(y)), repr(float(z))])
    atomic_write_text(path, buf.getvalue())
    return Path(path)
