"""The plan's tables for a team and a robot (docs/plan.md): for every stage its target and
learned trajectories (``t,x,y,z``, the data's frame, learned timing); for an accepted stage its
joint angles (CSV and JSON: every learned point, its retimed and learned time, the fingertip
target and where it gets, the IK residual); and ``stages.csv``, one row of facts per stage.
From synthetic data every CSV starts with a ``# SYNTHETIC DATA: …`` line."""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from anmrehab.arm import joints
from anmrehab.atomic import atomic_write_json, atomic_write_text
from anmrehab.plan.model import Plan, PlanStage
from anmrehab.plan.robot.ik import IK_JOINTS

__all__ = ["stage_tables", "stages_csv", "stem"]


def _csv(rows: list[list], header: list[str], banner: str | None) -> str:
    buf = io.StringIO()
    if banner:
        buf.write(f"# {banner}\n")
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for r in rows:
        w.writerow([repr(float(v)) if isinstance(v, float | np.floating) else v for v in r])
    return buf.getvalue()


def _traj_csv(points: np.ndarray, dt: float, banner: str | None) -> str:
    rows = [[k * dt, *map(float, p)] for k, p in enumerate(points)]
    return _csv(rows, ["t", "x", "y", "z"], banner)


def stem(j: int, ps: PlanStage) -> str:
    return f"stage{j}_{ps.name}"


def _angles_rows(ps: PlanStage) -> tuple[list[str], list[list]]:
    header = [
        "t",
        "t_learned",
        *[f"{n}_deg" for n in joints.JOINT_NAMES],
        "target_x",
        "target_y",
        "target_z",
        "fingertip_x",
        "fingertip_y",
        "fingertip_z",
        "ik_residual_m",
        "reachable",
    ]
    ik = ps.ik
    rows = []
    for k, (t, tl) in enumerate(zip(ps.times, ps.learned_times)):
        rows.append(
            [
                float(t),
                float(tl),
                *map(float, ik.angles[k]),
                *map(float, ik.targets[k]),
                *map(float, ik.reached[k]),
                float(ik.residual[k]),
                "yes" if ik.reachable[k] else "no",
            ]
        )
    return header, rows


def _angles_json(plan: Plan, j: int, ps: PlanStage, banner: str | None) -> dict:
    ik = ps.ik
    return {
        "synthetic": plan.source.synthetic,
        "banner": banner,
        "patient": plan.source.patient,
        "task": plan.source.task,
        "stage": j,
        "target": ps.name,
        "units": {"t": "s", "angles": "deg", "positions": "m"},
        "timing": "t: when the retimed stage passes the point; t_learned: the learned timing",
        "frame": "arm frame: x forward, y left, z up, origin at the sternum; right arm",
        "joints": list(joints.JOINT_NAMES),
        "moved_joints": list(IK_JOINTS),
        "limits_deg": joints.LIMITS_DEG.tolist(),
        "range_of_motion_deg": plan.limits.rom_deg.tolist(),
        "dt_learned_s": ps.dt,
        "tolerance_m": ik.tol,
        "unreachable_points": ik.n_unreachable,
        "ik_residual_max_m": ik.max_residual,
        "points": [
            {
                "t": float(t),
                "t_learned": float(tl),
                "angles_deg": [round(float(a), 6) for a in ik.angles[k]],
                "target_m": [round(float(v), 6) for v in ik.targets[k]],
                "fingertip_m": [round(float(v), 6) for v in ik.reached[k]],
                "ik_residual_m": float(ik.residual[k]),
                "reachable": bool(ik.reachable[k]),
            }
            for k, (t, tl) in enumerate(zip(ps.times, ps.learned_times))
        ],
    }


def stage_tables(plan: Plan, j: int, ps: PlanStage, out: Path, banner) -> list[Path]:
    """Stage ``j``'s trajectories, and its angles when it was accepted."""
    s = stem(j, ps)
    st = ps.result
    written = [
        atomic_write_text(out / f"{s}_target.csv", _traj_csv(st.target, ps.dt, banner)),
        atomic_write_text(out / f"{s}_learned.csv", _traj_csv(st.learned, ps.dt, banner)),
    ]
    if ps.accepted:
        header, arows = _angles_rows(ps)
        written.append(atomic_write_text(out / f"{s}_angles.csv", _csv(arows, header, banner)))
        written.append(
            atomic_write_json(out / f"{s}_angles.json", _angles_json(plan, j, ps, banner))
        )
    return written


def stages_csv(plan: Plan, out: Path, banner) -> list[Path]:
    """``stages.csv``: the facts of every stage, one row each."""
    rows = plan.facts
    keys = list(rows[0])
    text = _csv([[r[k] for k in keys] for r in rows], keys, banner)
    return [atomic_write_text(out / "stages.csv", text)]
