"""The files of a rehabilitation plan (:mod:`anmrehab.rehab.plan`), for a team and a robot.

In ``out``, for stage j (1-based) with target ``name`` (``path1`` … ``pathK``, ``normal``):

- ``stage<j>_<name>_target.csv``, ``stage<j>_<name>_learned.csv``: ``t,x,y,z`` in the data's
  frame (Kinect camera axes, metres, relative to the trial's SpineBase);
- ``stage<j>_<name>_angles.csv`` and ``.json``: the joint-angle sequence with timestamps for a
  robot to replay (degrees, all 7 joints; the wrist and fingers at rest), with the fingertip
  target in the arm's frame, where the fingertip gets to, the residual distance and whether
  the point is reachable;

and ``stages.csv`` (one row per stage), ``plan.json`` (everything, with provenance),
``stages_3d.png`` (every stage in 3-D) and ``plan.md`` (the summary). From synthetic data, every
CSV starts with a ``# SYNTHETIC DATA: …`` line (read with ``pandas.read_csv(path,
comment="#")``), the JSON says ``"synthetic": true``, ``plan.md`` starts with it in bold, and the
figure's title starts with ``SYNTHETIC DATA``.
"""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path

import numpy as np

from anmrehab import __version__
from anmrehab.arm import joints
from anmrehab.atomic import atomic_write_json, atomic_write_text
from anmrehab.metrics import dtw, improvement_rate
from anmrehab.rehab.arm_ik import IK_JOINTS, ROBOT_ARM_LENGTH
from anmrehab.rehab.plan import Plan
from anmrehab.report.plots import _plt, save_figure

__all__ = ["plan_summary", "stage_rows", "write_plan"]


def _num(x, nd: int = 4) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    return f"{x:.{nd}f}"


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


def stage_rows(plan: Plan) -> list[dict]:
    """One dict per stage: what it learned, how long, and how reachable it is."""
    out = []
    normal = plan.source.healthy_normal.points
    for j, ps in enumerate(plan.stages, start=1):
        st = ps.result
        out.append({
            "stage": j, "target": ps.name, "weight": ps.weight, "input": st.input_name,
            "start_cycle": st.start_cycle, "cycles": st.cycles, "stopped": st.stopped,
            "carry_over_dtw": st.carry_over, "first_dtw": st.first, "final_dtw": st.final,
            "improvement_rate_pct": improvement_rate(st.first, st.final) if st.first > 0
            else math.nan,
            "best_constant_dtw": st.best_constant,
            "dtw_to_normal": float(dtw(st.learned, normal)),
            "dt_s": ps.dt, "duration_s": ps.dt * (st.learned.shape[0] - 1),
            "wall_time_s": st.wall_time_s, "points": int(st.learned.shape[0]),
            "unreachable_points": ps.ik.n_unreachable, "max_residual_m": ps.ik.max_residual,
        })  # fmt: skip
    return out


def _angles_rows(ps) -> tuple[list[str], list[list]]:
    header = [
        "t",
        *[f"{n}_deg" for n in joints.JOINT_NAMES],
        "target_x",
        "target_y",
        "target_z",
        "fingertip_x",
        "fingertip_y",
        "fingertip_z",
        "residual_m",
        "reachable",
    ]
    ik = ps.ik
    rows = []
    for k, t in enumerate(ps.times):
        rows.append(
            [
                float(t),
                *map(float, ik.angles[k]),
                *map(float, ik.targets[k]),
                *map(float, ik.reached[k]),
                float(ik.residual[k]),
                "yes" if ik.reachable[k] else "no",
            ]
        )
    return header, rows


def _angles_json(plan: Plan, j: int, ps, banner: str | None) -> dict:
    ik = ps.ik
    return {
        "synthetic": plan.source.synthetic,
        "banner": banner,
        "patient": plan.source.patient,
        "task": plan.source.task,
        "stage": j,
        "target": ps.name,
        "units": {"t": "s", "angles": "deg", "positions": "m"},
        "frame": "arm frame: x forward, y left, z up, origin at the sternum; right arm",
        "joints": list(joints.JOINT_NAMES),
        "moved_joints": list(IK_JOINTS),
        "limits_deg": joints.LIMITS_DEG.tolist(),
        "dt_s": ps.dt,
        "tolerance_m": ik.tol,
        "unreachable_points": ik.n_unreachable,
        "max_residual_m": ik.max_residual,
        "points": [
            {
                "t": float(t),
                "angles_deg": [round(float(a), 6) for a in ik.angles[k]],
                "target_m": [round(float(v), 6) for v in ik.targets[k]],
                "fingertip_m": [round(float(v), 6) for v in ik.reached[k]],
                "residual_m": float(ik.residual[k]),
                "reachable": bool(ik.reachable[k]),
            }
            for k, t in enumerate(ps.times)
        ],
    }


def plan_summary(plan: Plan, *, banner: str | None, command: str = "") -> dict:
    """Everything about the plan as one JSON-ready dict (``plan.json``)."""
    src = plan.source
    return {
        "anmrehab_version": __version__,
        "command": command,
        "synthetic": src.synthetic,
        "banner": banner,
        "synthetic_info": src.synthetic_info,
        "source": src.root,
        "patient": src.patient,
        "movement": src.movement,
        "side": src.side,
        "match": {
            "healthy": src.healthy,
            "distance": src.distance,
            "metric": src.metric,
            "compensation": "LnFwr",
            "passed_over": src.passed_over,
            "ranking": [{"healthy": h, "distance": d} for h, d in src.ranking],
        },
        "settings": {
            "stages_k": plan.k,
            "seed": plan.seed,
            "stage_input": plan.stage_input,
            "warm_start": plan.warm_start,
            "stop_rule": None if plan.stop is None else plan.stop.to_dict(),
            "cycles": plan.cycles,
            "params": plan.params.to_dict(),
            "params_digest": plan.params.digest(),
            "bounds_scope": src.bounds_scope,
            "bounds": src.bounds.as_dict(),
            **plan.settings,
        },
        "warm_start_run": plan.warm,
        "body_frame": src.frame.to_dict(),
        "stages": stage_rows(plan),
        "total_cycles": plan.progressive.total_cycles + (plan.warm or {}).get("cycles", 0),
        "wall_time_s": plan.wall_time_s,
    }


def _plot(plan: Plan, path: Path, banner: str | None) -> Path:
    plt = _plt()
    src = plan.source
    fig = plt.figure(figsize=(12.5, 5.4))
    cmap = plt.get_cmap("viridis")
    n = len(plan.stages)
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    pm = src.patient_movement.points
    ax.plot(*pm.T, color="#d62728", lw=2.2, label=f"{src.patient}'s movement (start)")
    for j, ps in enumerate(plan.stages):
        c = cmap(j / max(n - 1, 1))
        ax.plot(*ps.result.target.T, color=c, lw=1.0, ls="--")
        ax.plot(
            *ps.result.learned.T,
            color=c,
            lw=1.8,
            label=f"stage {j + 1}: {ps.name} (learned; target dashed)",
        )
    ax.set_title("learned and target trajectories (data frame, m)", fontsize=9)
    ax.set_xlabel("x (camera)")
    ax.set_ylabel("y (up)")
    ax.set_zlabel("z (depth)")
    ax.legend(fontsize=7, loc="upper left")
    ax2 = fig.add_subplot(1, 2, 2, projection="3d")
    for j, ps in enumerate(plan.stages):
        c = cmap(j / max(n - 1, 1))
        ik = ps.ik
        ax2.plot(*ik.reached.T, color=c, lw=1.8, label=f"stage {j + 1}: fingertip")
        ax2.plot(*ik.targets.T, color=c, lw=0.9, ls=":")
        bad = ~ik.reachable
        if bad.any():
            ax2.scatter(
                *ik.targets[bad].T,
                color="red",
                marker="x",
                s=28,
                label=f"stage {j + 1}: {int(bad.sum())} out of reach",
            )
    ax2.scatter([0], [-0.18], [0], color="k", s=25, label="shoulder")
    ax2.set_title("our arm's fingertip (arm frame: x fwd, y left, z up, m)", fontsize=9)
    ax2.set_xlabel("x")
    ax2.set_ylabel("y")
    ax2.set_zlabel("z")
    ax2.legend(fontsize=7, loc="upper left")
    title = (
        f"{src.patient} {src.task}: {n} stages towards {src.healthy}'s normal movement "
        f"(stage input: {plan.stage_input})"
    )
    if banner:
        title = "SYNTHETIC DATA — " + title
    fig.suptitle(title, fontsize=10.5, color="#b00000" if banner else "black")
    fig.tight_layout()
    return save_figure(fig, path, dpi=90)


def _markdown(
    plan: Plan, rows: list[dict], files: list[str], banner: str | None, command: str
) -> str:
    src = plan.source
    out = []
    if banner:
        out += [f"**{banner}**", ""]
    out += [f"# Progressive plan: {src.patient}, {src.movement} with the {src.side} arm", ""]
    if command:
        out += [f"Made by `{command}` (anmrehab {__version__}).", ""]
    passed = (
        f" ({', '.join(src.passed_over)} nearer but without the normal movement on this arm)"
        if src.passed_over
        else ""
    )
    out += [
        "## Match (Table 20)",
        "",
        f"- Nearest healthy participant's LnFwr compensatory movement: **{src.healthy}** "
        f"({src.metric} distance {src.distance:.3f}){passed}.",
        "- Ranking: "
        + ", ".join(f"{h} {d:.3f}" for h, d in src.ranking[:6])
        + (" …" if len(src.ranking) > 6 else "")
        + ".",
        f"- The plan goes from {src.patient}'s own movement to {src.healthy}'s normal "
        f"movement in {plan.k + 1} stages ({plan.k} intermediate trajectories by linear "
        f"interpolation).",
        "",
    ]
    if plan.warm is not None:
        w = plan.warm
        out += [
            f"Warm start: the ANM first learned {w['healthy']}'s compensatory → normal "
            f"movement for {w['cycles']} cycles (DTW {w['first']:.3f} → {w['final']:.3f}; "
            f"best constant {w['best_constant']:.3f}).",
            "",
        ]
    else:
        out += ["Warm start: none (stage 1 starts from scratch).", ""]
    rule = (
        "each stage learns until its best DTW improves by at most "
        f"{100 * plan.stop.min_improvement:g} % over {plan.stop.patience} cycles "
        f"(at most {plan.stop.max_cycles})"
        if plan.stop is not None
        else f"{plan.cycles} cycles in total, split over the stages"
    )
    out += [f"Learning: {rule}; stage input: `{plan.stage_input}`; seed {plan.seed}.", ""]
    out += [
        "## Stages",
        "",
        "| stage | target | input | cycles | carry-over DTW | first DTW | final DTW | "
        "best-constant DTW | DTW to normal | duration (s) | out of reach | worst miss (m) |",
        "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        out.append(
            f"| {r['stage']} | {r['target']} | {r['input']} | {r['cycles']} | "
            f"{_num(r['carry_over_dtw'], 3)} | {_num(r['first_dtw'], 3)} | "
            f"{_num(r['final_dtw'], 3)} | {_num(r['best_constant_dtw'], 3)} | "
            f"{_num(r['dtw_to_normal'], 3)} | {r['duration_s']:.2f} | "
            f"{r['unreachable_points']}/{r['points']} | {r['max_residual_m']:.4f} |"
        )
    out += [
        "",
        "DTW (Eq. 3) in metres, of the learned trajectory against the stage's target; "
        "carry-over: the previous state's DTW on the new stage before any cycle; "
        "best constant: the DTW of the best flat line (a result above it learned nothing "
        "useful).",
        "",
    ]
    bad = [r for r in rows if r["unreachable_points"]]
    out += [
        "## The arm",
        "",
        f"- Each learned trajectory is taken relative to {src.patient}'s moving shoulder, "
        f"rotated into the arm's frame by {src.patient}'s body frame"
        + (", mirrored onto our right arm (y → −y)" if src.frame.mirrored else "")
        + f", and scaled by {ROBOT_ARM_LENGTH:.2f} m / {src.frame.human_arm_length:.3f} m "
        f"= {src.frame.scale:.3f}.",
        "- Joint angles: inverse kinematics with motors 1–4 and the elbow (wrist and "
        f"fingers at rest), within the joint limits; reached = within "
        f"{plan.stages[0].ik.tol:g} m.",
    ]
    if bad:
        for r in bad:
            out.append(
                f"- **Stage {r['stage']} ({r['target']}): {r['unreachable_points']} of "
                f"{r['points']} points out of reach**; the fingertip stays up to "
                f"{r['max_residual_m']:.3f} m away (see `reachable` and `residual_m` "
                f"in its angles CSV)."
            )
    else:
        out.append("- Every point of every stage is within reach.")
    out += ["", "## Files", ""] + [f"- `{f}`" for f in files] + [""]
    if banner:
        out += [
            "These numbers come from a synthetic stand-in, not from a real patient; they "
            "show that the plan can be made, not what it would do for anyone.",
            "",
        ]
    return "\n".join(out)


def write_plan(
    plan: Plan, out, *, banner: str | None = None, command: str = "", figure: bool = True
) -> list[Path]:
    """Write every file of ``plan`` to folder ``out``; return the paths written."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    rows = stage_rows(plan)
    for j, ps in enumerate(plan.stages, start=1):
        stem = f"stage{j}_{ps.name}"
        st = ps.result
        written.append(
            atomic_write_text(out / f"{stem}_target.csv", _traj_csv(st.target, ps.dt, banner))
        )
        written.append(
            atomic_write_text(out / f"{stem}_learned.csv", _traj_csv(st.learned, ps.dt, banner))
        )
        header, arows = _angles_rows(ps)
        written.append(atomic_write_text(out / f"{stem}_angles.csv", _csv(arows, header, banner)))
        written.append(
            atomic_write_json(out / f"{stem}_angles.json", _angles_json(plan, j, ps, banner))
        )
    keys = list(rows[0])
    written.append(
        atomic_write_text(
            out / "stages.csv", _csv([[r[k] for k in keys] for r in rows], keys, banner)
        )
    )
    if figure:
        written.append(_plot(plan, out / "stages_3d.png", banner))
    names = [p.name for p in written] + ["plan.json", "plan.md"]
    written.append(
        atomic_write_json(out / "plan.json", plan_summary(plan, banner=banner, command=command))
    )
    written.append(
        atomic_write_text(out / "plan.md", _markdown(plan, rows, names, banner, command))
    )
    return written
