"""A plan's inputs from a clinic's own recordings: trajectory CSVs or C3D files (docs/plan.md).

The patient's recording (``--patient-file``) is matched against each healthy participant's
compensatory recording, as a TRSP patient is against the LnFwr trials (Table 20), and the
nearest participant's normal recording is the plan's goal. A healthy participant is given as
``NAME=COMPENSATORY,NORMAL`` (or ``COMPENSATORY,NORMAL``: the name is the normal file's stem).

- **CSV**: the trajectory CSV format (:func:`anmrehab.data.trajectory.read_csv`): a header
  ``t,x,y,z`` (``t`` optional), one point a row.
- **C3D** (``.c3d``, read by ``ezc3d``): the marker named by ``marker`` (its label in the
  file's ``POINT:LABELS``), at the file's ``POINT:RATE``, in the file's ``POINT:UNITS``;
  frames where the marker is missing (NaN, or C3D's residual < 0) are left out.

Coordinates: the hand relative to the moving arm's shoulder, in the patient's body frame
(x forward, y left, z up), in ``units`` (for C3D, the file's units unless ``units`` is
given). The shoulder is taken to stay put, and the arm is used at its own length (scale 1)
[our defaults: a recording has no skeleton to estimate them from]; a left arm is mirrored
onto our right arm, as for TRSP. Every recording is resampled to the plan's 30 points
(:data:`anmrehab.data.trsp.N_POINTS`). A file that cannot be read, a C3D without the marker,
a recording of fewer than 2 points or an empty healthy set is one line, before any learning.
"""

from __future__ import annotations

from pathlib import Path

import ezc3d
import numpy as np

from anmrehab.data.reading import check_input_file
from anmrehab.data.trajectory import Trajectory, TrajectoryError, read_csv, resample
from anmrehab.data.trsp import N_POINTS, coordinate_bounds
from anmrehab.errors import DatasetError
from anmrehab.plan.request.settings import RecordingsSource
from anmrehab.plan.source.frame import ROBOT_ARM_LENGTH, BodyFrame
from anmrehab.plan.source.model import PlanSource
from anmrehab.rehab.clustering import trajectory_distance

__all__ = ["parse_healthy", "prepare_recordings", "read_recording"]

_SCALE = {"m": 1.0, "cm": 0.01, "mm": 0.001}
#: The largest C3D file read.
MAX_C3D_BYTES = 256 << 20


def parse_healthy(text: str) -> tuple[str, str, str]:
    """``NAME=COMP,NORMAL`` or ``COMP,NORMAL`` → (name, compensatory file, normal file)."""
    name, eq, rest = text.partition("=")
    if not eq:
        name, rest = "", text
    parts = [p.strip() for p in rest.split(",")]
    if len(parts) != 2 or not all(parts):
        raise DatasetError(
            f"--healthy {text!r}: give NAME=COMPENSATORY,NORMAL (two recordings of one "
            f"healthy participant, CSV or C3D)"
        )
    return (name.strip() or Path(parts[1]).stem), parts[0], parts[1]


def _c3d(path: Path, marker: str | None, units: str | None) -> Trajectory:
    if marker is None:
        raise DatasetError(f"{path}: a C3D recording needs --marker, the hand marker's label")
    try:
        check_input_file(path, max_bytes=MAX_C3D_BYTES, raise_with="give a smaller one")
        c = ezc3d.c3d(str(path))
    except (ValueError, OSError, RuntimeError) as exc:
        raise DatasetError(f"{path}: cannot read it as C3D ({exc})") from None
    point = c["parameters"]["POINT"]
    labels = [str(x).strip() for x in point["LABELS"]["value"]]
    if marker not in labels:
        raise DatasetError(
            f"{path}: no marker {marker!r}; markers in the file: {', '.join(labels) or 'none'}"
        )
    i = labels.index(marker)
    xyz = np.asarray(c["data"]["points"][:3, i, :], dtype=np.float64).T
    ok = np.all(np.isfinite(xyz), axis=1)
    resid = c["data"].get("meta_points", {}).get("residuals")
    if resid is not None and np.size(resid):
        ok &= np.asarray(resid)[0, i, :] >= 0
    file_units = str((point.get("UNITS", {}).get("value") or ["m"])[0]).strip() or "m"
    unit = units or file_units
    if unit not in _SCALE:
        raise DatasetError(f"{path}: units {unit!r}; give --units m, cm or mm")
    rate = float(point["RATE"]["value"][0])
    if not rate > 0:
        raise DatasetError(f"{path}: POINT:RATE is {rate:g}; a recording needs a frame rate > 0")
    pts = xyz[ok] * _SCALE[unit]
    if pts.shape[0] < 2:
        raise DatasetError(f"{path}: marker {marker!r} has {pts.shape[0]} frame(s); need ≥ 2")
    return Trajectory(pts, dt=1.0 / rate, name=path.stem)


def read_recording(path, *, marker: str | None = None, units: str | None = None) -> Trajectory:
    """One recording (CSV or C3D), in metres, resampled to the plan's points."""
    p = Path(path)
    if p.suffix.lower() == ".c3d":
        traj = _c3d(p, marker, units)
    else:
        try:
            traj = read_csv(p, name=p.stem)
        except TrajectoryError as exc:
            raise DatasetError(str(exc)) from None
        if units not in (None, "m"):
            traj = Trajectory(traj.points * _SCALE[units], dt=traj.dt, name=traj.name)
    out = resample(traj, N_POINTS)
    dt = traj.duration / (N_POINTS - 1) if traj.duration > 0 else traj.dt
    return Trajectory(out.points, dt=dt, name=traj.name)


def prepare_recordings(spec: RecordingsSource, *, metric: str = "euclidean") -> PlanSource:
    """Read and match the recordings of ``spec`` (module doc)."""
    healthy = [parse_healthy(h) for h in spec.healthy]
    if not healthy:
        raise DatasetError("--healthy: give at least one healthy participant's recordings")
    read = {"marker": spec.marker, "units": spec.units if spec.units != "m" else None}
    patient = read_recording(spec.patient, **read)
    comp = {n: read_recording(c, **read) for n, c, _ in healthy}
    normal = {n: read_recording(h, **read) for n, _, h in healthy}
    ranking = sorted(
        ((n, float(trajectory_distance(patient, comp[n], metric))) for n in comp),
        key=lambda x: x[1],
    )
    best, dist = ranking[0]
    frame = BodyFrame(np.eye(3), spec.side, 1.0, ROBOT_ARM_LENGTH)
    zeros = np.zeros((N_POINTS, 3))
    bounds = coordinate_bounds([patient, *comp.values(), *normal.values()])
    return PlanSource(
        patient=Path(spec.patient).stem,
        movement="recording",
        side=spec.side,
        healthy=best,
        distance=dist,
        metric=metric,
        passed_over=[],
        ranking=ranking,
        patient_movement=patient,
        healthy_compensatory=comp[best],
        healthy_normal=normal[best],
        patient_shoulder=zeros,
        healthy_shoulder=zeros,
        frame=frame,
        bounds=bounds,
        bounds_scope="recordings",
        synthetic=False,
        root=str(Path(spec.patient).resolve().parent),
        kind="recordings",
    )
