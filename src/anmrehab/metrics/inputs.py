"""The metrics' checked inputs: trajectories as (N, 3) float64 arrays, the FastDTW radius."""

from __future__ import annotations

import numpy as np

from anmrehab.data.trajectory import Trajectory, validate_points
from anmrehab.errors import OptionError, TrajectoryError

__all__ = ["as_points", "check_radius"]


def as_points(x, *, name: str) -> np.ndarray:
    """Return ``x`` (a :class:`Trajectory` or an array) as a checked C-contiguous float64 (N, 3).

    Raises :class:`ShapeError` for a wrong shape and :class:`TrajectoryError` for non-numeric
    values, NaN/inf or fewer than 2 points.
    """
    if isinstance(x, Trajectory):
        return x.points  # validated on construction; C-contiguous float64, read-only
    try:
        arr = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise TrajectoryError(
            f"{name}: cannot be read as an (N, 3) array of numbers ({exc})"
        ) from None
    return validate_points(arr, name=name)


def check_radius(radius) -> int:
    if isinstance(radius, bool) or not isinstance(radius, int | np.integer) or radius < 1:
        raise OptionError(f"FastDTW radius must be an integer ≥ 1, got {radius!r}")
    return int(radius)
