"""The files of a rehabilitation plan (:mod:`anmrehab.rehab.plan`), for a team and a robot.

In ``out``, for stage j (1-based) with target ``name`` (``path1`` … ``pathK``, ``normal``):

- ``stage<j>_<name>_target.csv``, ``stage<j>_<name>_learned.csv``: ``t,x,y,z`` in the data's
  frame (Kinect camera axes, metres, relative to the trial's SpineBase), at the learned timing;

and, only for a stage that passed the limit checks (nothing a robot could play is written for
a refused stage):

- ``stage<j>_<name>_angles.csv`` and ``.json``: the joint angles of every learned point (deg,
  all 7 joints; the wrist and fingers at rest), when the retimed stage passes it (``t``) and
  when it was learned to (``t_learned``), the fingertip target in the arm's frame, where the
  fingertip gets to, the inverse-kinematics residual and whether the point is reachable;
- ``stage<j>_<name>_trajectory.json`` and ``.yaml``: the retimed stage sampled every
  ``sample_period`` as a ROS 2 ``trajectory_msgs/JointTrajectory`` (:mod:`~anmrehab.rehab.export`);
- ``stage<j>_<name>.gif`` (the arm moving, replayed in MuJoCo) and ``stage<j>_<name>_joints.png``;

and ``arm.urdf`` (the arm), ``stages.csv`` (one row per stage), ``plan.json`` (everything: the
limits used, the check of every stage, provenance), ``plan.md`` (the summary), ``plan.html``
with ``plotly.min.js`` beside it (:mod:`~anmrehab.rehab.plan_media`), and the figures
``stages_3d.png``, ``stages_filmstrip.png``, ``match_heatmap.png``, ``dendrogram.png``. From
synthetic data every CSV starts with a ``# SYNTHETIC DATA: …`` line (read with
``pandas.read_csv(path, comment="#")``), the JSON and YAML say so, ``plan.md`` starts with it in
bold, and the figures' titles and ``plan.html`` carry it.
"""

from __future__ import annotations

import csv
import io
import math
import time
from pathlib import Path

import numpy as np

from anmrehab import __version__
from anmrehab.arm import joints
from anmrehab.arm.urdf import build_urdf
from anmrehab.atomic import atomic_write_json, atomic_write_text
from anmrehab.folders import replace_folder
from anmrehab.metrics import dtw, improvement_rate
from anmrehab.rehab.arm_ik import IK_JOINTS, ROBOT_ARM_LENGTH
from anmrehab.rehab.export import joint_trajectory, to_yaml
from anmrehab.rehab.plan import Plan, PlanStage
from anmrehab.rehab.plan_media import write_media

__all__ = ["EXIT_REFUSED", "plan_summary", "stage_rows", "write_plan"]

#: Exit status of ``anmrehab plan`` when at least one stage was refused (the rest written).
EXIT_REFUSED = 3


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


def stem(j: int, ps: PlanStage) -> str:
    return f"stage{j}_{ps.name}"


def _peak(values: np.ndarray) -> tuple[float, str]:
    j = int(np.argmax(values))
    return float(values[j]), joints.JOINT_NAMES[j]


def stage_rows(plan: Plan) -> list[dict]:
    """One dict per stage: what it learned, how close, how it was made safe, its replay."""
    out = []
    normal = plan.source.healthy_normal.points
    per_cycle = int(plan.params.n_subnets)
    for j, ps in enumerate(plan.stages, start=1):
        st, rb, rp = ps.result, ps.robot, ps.replay
        err = ps.path_error_cm
        anm = plan.learner == "anm"
        row = {
            "stage": j,
            "target": ps.name,
            "weight": ps.weight,
            "input": st.input_name,
            "learner": plan.learner,
            "start_cycle": st.start_cycle if anm else None,
            "cycles": st.cycles if anm else None,
            "evaluations": st.cycles * per_cycle if anm else st.cycles,
            "stopped": st.stopped,
            "carry_over_dtw": st.carry_over,
            "first_dtw": st.first,
            "final_dtw": st.final,
            "improvement_rate_pct": improvement_rate(st.first, st.final)
            if st.first > 0
            else math.nan,
            "best_constant_dtw": st.best_constant,
            "dtw_to_normal": float(dtw(st.learned, normal)),
            "path_error_mean_cm": float(err.mean()),
            "path_error_max_cm": float(err.max()),
            "dt_s": ps.dt,
            "learned_duration_s": ps.dt * (st.learned.shape[0] - 1),
            "wall_time_s": st.wall_time_s,
            "points": int(st.learned.shape[0]),
            "unreachable_points": ps.ik.n_unreachable,
            "ik_residual_max_m": ps.ik.max_residual,
            "accepted": rb.accepted,
            "refusal": rb.refusal,
            "retimed_duration_s": None,
            "peak_speed_deg_s": None,
            "peak_speed_joint": None,
            "peak_acceleration_deg_s2": None,
            "peak_acceleration_joint": None,
            "replay_error_mean_cm": None,
            "replay_error_max_cm": None,
            "replay_peak_speed_deg_s": None,
        }
        if rb.retimed is not None and rb.accepted:
            r = rb.retimed
            row["retimed_duration_s"] = r.duration
            row["peak_speed_deg_s"], row["peak_speed_joint"] = _peak(r.peak_speed)
            pa, pj = _peak(r.peak_acceleration)
            row["peak_acceleration_deg_s2"], row["peak_acceleration_joint"] = pa, pj
        if rp is not None:
            row["replay_error_mean_cm"] = rp.mean_error_cm
            row["replay_error_max_cm"] = rp.max_error_cm
            row["replay_peak_speed_deg_s"] = float(rp.peak_speed.max())
        out.append(row)
    return out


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


def _stage_check(ps: PlanStage) -> dict:
    out = ps.robot.check()
    out["replay"] = None if ps.replay is None else ps.replay.summary()
    return out


def plan_summary(plan: Plan, *, banner: str | None, command: str = "") -> dict:
    """Everything about the plan as one JSON-ready dict (``plan.json``)."""
    src = plan.source
    rows = stage_rows(plan)
    for row, ps in zip(rows, plan.stages):
        row["check"] = _stage_check(ps)
    return {
        "anmrehab_version": __version__,
        "command": command,
        "synthetic": src.synthetic,
        "banner": banner,
        "synthetic_info": src.synthetic_info,
        "source": src.root,
        "data_warnings": list(src.warnings),
        "patient": src.patient,
        "movement": src.movement,
        "side": src.side,
        "learner": plan.learner,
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
            "learner": plan.learner,
            "stage_evals": plan.stage_evals,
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
        "limits": plan.limits.to_dict(),
        "warm_start_run": plan.warm,
        "body_frame": src.frame.to_dict(),
        "stages": rows,
        "accepted_stages": [r["stage"] for r in rows if r["accepted"]],
        "refused_stages": [r["stage"] for r in rows if not r["accepted"]],
        "total_cycles": (
            plan.progressive.total_cycles + ((plan.warm or {}).get("cycles") or 0)
            if plan.learner == "anm"
            else None
        ),
        "wall_time_s": plan.wall_time_s,
        "timings_s": dict(plan.timings),
    }


def _peak_cell(value, joint) -> str:
    return "–" if value is None else f"{value:.1f} ({joint})"


def _md_table(header: list[str], rows: list[list[str]], align: str) -> list[str]:
    return [
        "| " + " | ".join(header) + " |",
        "|" + "|".join("---:" if a == "r" else "---" for a in align) + "|",
        *["| " + " | ".join(r) + " |" for r in rows],
    ]


def _limits_md(plan: Plan) -> list[str]:
    lim = plan.limits
    header, rows = lim.table()
    ws = lim.workspace_text()
    out = _md_table(header, rows, "lrrrr")
    out += ["", f"Fingertip workspace (arm frame): {ws}.", "", "Where the numbers come from:", ""]
    out += [f"- `{k}`: {v}" for k, v in lim.sources.items()]
    return out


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
    n_ref = sum(not r["accepted"] for r in rows)
    verdict = (
        f"All {len(rows)} stages passed the limit checks and are exported."
        if not n_ref
        else f"**{n_ref} of {len(rows)} stages refused** (nothing exported for them; see "
        "below); the others are exported."
    )
    out += [
        f"Learner: **{plan.learner}**"
        + (
            " (the ANM system)"
            if plan.learner == "anm"
            else f", {plan.stage_evals} fitness evaluations per stage"
        )
        + ". "
        + verdict,
        "",
    ]
    passed = (
        f" ({', '.join(src.passed_over)} nearer but without the normal movement on this arm)"
        if src.passed_over
        else ""
    )
    if src.warnings:
        out += ["## Data warnings", ""]
        out += [f"- {w}" for w in src.warnings]
        out += ["", "The plan was made from the data as trimmed (see `anmrehab trsp info`).", ""]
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
        spent = (
            f"{w['cycles']} cycles"
            if w.get("cycles") is not None
            else f"{w['evaluations']} evaluations"
        )
        who = "the ANM" if plan.learner == "anm" else f"the {plan.learner} learner"
        out += [
            f"Warm start: {who} first learned {w['healthy']}'s "
            f"compensatory → normal movement for {spent} (DTW {w['first']:.3f} → "
            f"{w['final']:.3f}; best constant {w['best_constant']:.3f}).",
            "",
        ]
    else:
        out += ["Warm start: none (stage 1 starts from scratch).", ""]
    if plan.learner != "anm":
        rule = f"each stage gets {plan.stage_evals} fitness evaluations"
    elif plan.stop is not None:
        rule = (
            "each stage learns until its best DTW improves by at most "
            f"{100 * plan.stop.min_improvement:g} % over {plan.stop.patience} cycles "
            f"(at most {plan.stop.max_cycles})"
        )
    else:
        rule = f"{plan.cycles} cycles in total, split over the stages"
    out += [f"Learning: {rule}; stage input: `{plan.stage_input}`; seed {plan.seed}.", ""]
    spent_col = "cycles" if plan.learner == "anm" else "evaluations"
    out += ["## What was learned", ""]
    out += _md_table(
        [
            "stage",
            "target",
            "input",
            spent_col,
            "carry-over DTW",
            "first DTW",
            "final DTW",
            "best-constant DTW",
            "DTW to normal",
            "path error mean (cm)",
            "path error worst (cm)",
        ],
        [
            [
                str(r["stage"]),
                r["target"],
                r["input"],
                str(r[spent_col]),
                _num(r["carry_over_dtw"], 3),
                _num(r["first_dtw"], 3),
                _num(r["final_dtw"], 3),
                _num(r["best_constant_dtw"], 3),
                _num(r["dtw_to_normal"], 3),
                _num(r["path_error_mean_cm"], 1),
                _num(r["path_error_max_cm"], 1),
            ]
            for r in rows
        ],
        "lllrrrrrrrr",
    )
    out += [
        "",
        "DTW (Eq. 3) in metres, of the learned trajectory against the stage's target; "
        "carry-over: the previous state's DTW on the new stage before any cycle; "
        "best constant: the DTW of the best flat line (a result above it learned nothing "
        "useful). Path error: the distance between the learned path and the stage's target, "
        "point by point (the data's frame).",
        "",
        "## What the robot would do",
        "",
    ]

    out += _md_table(
        [
            "stage",
            "checks",
            "learned duration (s)",
            "retimed duration (s)",
            "peak speed (°/s)",
            "peak acceleration (°/s²)",
            "IK residual worst (mm)",
            "out of reach",
            "replay error mean (cm)",
            "replay error worst (cm)",
            "replay peak speed (°/s)",
        ],
        [
            [
                str(r["stage"]),
                "passed" if r["accepted"] else "**refused**",
                f"{r['learned_duration_s']:.2f}",
                _num(r["retimed_duration_s"], 2),
                _peak_cell(r["peak_speed_deg_s"], r["peak_speed_joint"]),
                _peak_cell(r["peak_acceleration_deg_s2"], r["peak_acceleration_joint"]),
                f"{1000 * r['ik_residual_max_m']:.2f}",
                f"{r['unreachable_points']}/{r['points']}",
                _num(r["replay_error_mean_cm"], 2),
                _num(r["replay_error_max_cm"], 2),
                _num(r["replay_peak_speed_deg_s"], 1),
            ]
            for r in rows
        ],
        "llrrrrrrrrr",
    )
    out += [
        "",
        "Peak speed and acceleration: of the exported (retimed) joint angles, the largest over "
        "the joints (which one in brackets). IK residual: how far the fingertip stays from a "
        "learned point (inverse kinematics). Replay: the retimed stage played on the MuJoCo arm "
        "in servo mode; its error is the distance between the simulated fingertip and the "
        "commanded one.",
        "",
    ]
    for r in rows:
        if not r["accepted"]:
            out += [f"- **Stage {r['stage']} ({r['target']}) refused:** {r['refusal']}.", ""]
    out += ["## Limits", "", *_limits_md(plan), ""]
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
        f"fingers at rest), within the patient's range of motion; reached = within "
        f"{plan.stages[0].ik.tol:g} m.",
        "- Retiming: TOPP-RA under the speed and acceleration limits, never faster than "
        "learned, from rest to rest; the path in space is unchanged.",
    ]
    for r in bad:
        out.append(
            f"- **Stage {r['stage']} ({r['target']}): {r['unreachable_points']} of "
            f"{r['points']} points out of reach**; the fingertip stays up to "
            f"{r['ik_residual_max_m']:.3f} m away (see `reachable` and `ik_residual_m` "
            f"in its angles CSV)."
        )
    if not bad:
        out.append("- Every point of every stage is within reach.")
    tm = plan.timings
    if tm:
        out += [
            "",
            "## Time",
            "",
            "- "
            + ", ".join(
                f"{k.removesuffix('_s').replace('_', ' ')} {v:.1f} s" for k, v in tm.items()
            )
            + ".",
        ]
    out += ["", "## Files", ""] + [f"- `{f}`" for f in files] + [""]
    if banner:
        out += [
            "These numbers come from a synthetic stand-in, not from a real patient; they "
            "show that the plan can be made, not what it would do for anyone.",
            "",
        ]
    return "\n".join(out)


def write_plan(
    plan: Plan,
    out,
    *,
    banner: str | None = None,
    command: str = "",
    figure: bool = True,
    media: bool = True,
) -> list[Path]:
    """Write every file of ``plan`` to folder ``out``; return the paths written.

    The plan is written into a fresh folder that then takes ``out``'s place
    (:func:`anmrehab.folders.replace_folder`), so no file of an earlier plan survives; files
    a plan does not write are kept. ``figure=False`` skips the static PNGs, ``media=False``
    the animations, the renders and ``plan.html``. The time each part took goes into
    ``plan.timings``.
    """
    return replace_folder(
        out,
        lambda fresh: _write_plan(plan, fresh, banner, command, figure, media),
        "anmrehab plan",
    )


def _write_plan(plan: Plan, out: Path, banner, command: str, figure: bool, media: bool):
    t0 = time.perf_counter()
    written: list[Path] = []
    rows = stage_rows(plan)
    for j, ps in enumerate(plan.stages, start=1):
        s = stem(j, ps)
        st = ps.result
        written.append(
            atomic_write_text(out / f"{s}_target.csv", _traj_csv(st.target, ps.dt, banner))
        )
        written.append(
            atomic_write_text(out / f"{s}_learned.csv", _traj_csv(st.learned, ps.dt, banner))
        )
        if not ps.accepted:
            continue
        header, arows = _angles_rows(ps)
        written.append(atomic_write_text(out / f"{s}_angles.csv", _csv(arows, header, banner)))
        written.append(
            atomic_write_json(out / f"{s}_angles.json", _angles_json(plan, j, ps, banner))
        )
        msg = joint_trajectory(ps.robot.retimed)
        written.append(atomic_write_json(out / f"{s}_trajectory.json", msg))
        written.append(atomic_write_text(out / f"{s}_trajectory.yaml", to_yaml(msg, banner)))
    written.append(atomic_write_text(out / "arm.urdf", build_urdf(plan.limits.max_speed)))
    keys = list(rows[0])
    written.append(
        atomic_write_text(
            out / "stages.csv", _csv([[r[k] for k in keys] for r in rows], keys, banner)
        )
    )
    plan.timings["export_s"] = time.perf_counter() - t0
    names = [p.name for p in written]
    planned = ["plan.json", "plan.md"]
    media_files, media_timings = write_media(
        plan,
        out,
        rows,
        banner=banner,
        command=command,
        figures=figure,
        animations=media,
        files=names + planned,
    )
    plan.timings.update(media_timings)
    written += media_files
    names = [p.name for p in written] + planned
    written.append(
        atomic_write_json(out / "plan.json", plan_summary(plan, banner=banner, command=command))
    )
    written.append(
        atomic_write_text(out / "plan.md", _markdown(plan, rows, names, banner, command))
    )
    return written
