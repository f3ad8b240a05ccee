"""The pictures of a plan and ``plan.html``: what a therapist looks at.

:func:`write_media` turns a :class:`~anmrehab.plan.model.Plan` into the figures
(:mod:`anmrehab.plan.views.figures`, :mod:`anmrehab.report.trsp_figures`), the animations of
the arm replayed in MuJoCo (:mod:`anmrehab.arm.render`), and the offline page
(:mod:`anmrehab.plan.views.html`). Animations play in real time (a frame every ``1/fps`` s of
the timed stage, :data:`FPS`), framed on the hand's path; the 3-D view plays in real time too,
part of a plan's time.
"""

from __future__ import annotations

import io
import time
import warnings
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from anmrehab.arm import joints
from anmrehab.arm.kinematics import chain_points_reference
from anmrehab.arm.render import CAMERA, ArmRenderer, RenderError
from anmrehab.atomic import atomic_write_bytes, atomic_write_text
from anmrehab.plan.model import Plan, PlanStage, plan_words
from anmrehab.plan.robot.ik import IK_JOINTS
from anmrehab.plan.source.frame import ROBOT_SHOULDER
from anmrehab.plan.views.figures import (
    filmstrip,
    interactive_3d,
    joints_figure,
    stage_colour,
    write_gif,
)
from anmrehab.plan.views.html import StageCard, plan_page, write_bundle
from anmrehab.report.trsp_figures import dendrogram_figure, match_heatmap

__all__ = ["FPS", "write_media"]

#: Frames per second of the animations (they play in real time), and their size.
FPS = 10.0
GIF_SIZE = (360, 270)
#: The share of the frame's height the hand's path takes in the animations.
PATH_SHARE = 0.6
#: Frames of each stage in the filmstrip, and slider steps per stage in the 3-D view.
STRIP_FRAMES = 5
VIEW_FPS = 10.0  # arm postures a second of the 3-D view (it plays in real time)
_N_IK = len(IK_JOINTS)


def _stem(j: int, ps: PlanStage) -> str:
    return f"stage{j}_{ps.name}"


def _fmt(x, nd: int = 2, unit: str = "") -> str:
    return "–" if x is None else f"{x:.{nd}f}{unit}"


def _stages_3d(plan: Plan, path: Path, banner: str | None) -> Path:
    """Every stage in 3-D: the data's frame (left) and our fingertip in the arm's (right)."""
    src = plan.source
    fig = Figure(figsize=(12.5, 5.4), dpi=150)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    ax.plot(
        *src.patient_movement.points.T,
        color="#d62728",
        lw=2.2,
        label=f"{src.patient}'s movement (start)",
    )
    for j, ps in enumerate(plan.stages):
        c = stage_colour(j)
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
        c = stage_colour(j)
        ik = ps.ik
        tag = "" if ps.accepted else " (refused)"
        ax2.plot(*ik.reached.T, color=c, lw=1.8, label=f"stage {j + 1}: fingertip{tag}")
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
    ax2.scatter(*ROBOT_SHOULDER, color="k", s=25, label="shoulder")
    ax2.set_title("our arm's fingertip (arm frame: x fwd, y left, z up, m)", fontsize=9)
    ax2.set_xlabel("x")
    ax2.set_ylabel("y")
    ax2.set_zlabel("z")
    ax2.legend(fontsize=7, loc="upper left")
    title = (
        f"{src.patient} {src.task}: {len(plan.stages)} stages towards {src.healthy}'s normal "
        f"movement (stage input: {plan.stage_input})"
    )
    if banner:
        title = "SYNTHETIC DATA — " + title
    fig.suptitle(title, fontsize=10.5, color="#b00000" if banner else "black")
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return atomic_write_bytes(path, buf.getvalue())


def _frame_indices(ps: PlanStage) -> tuple[np.ndarray, float]:
    """Which replay samples become animation frames (one every 1/FPS s), and the frame rate
    that plays them in real time."""
    t = ps.replay.times
    n = int(max(2, round(t[-1] * FPS) + 1))
    want = np.linspace(0.0, t[-1], n)
    idx = np.clip(np.searchsorted(t, want), 0, t.size - 1)
    return idx, (n - 1) / max(float(t[-1]), 1e-9)


def _camera(plan: Plan) -> dict:
    """A camera framed on the hand's path: looking at the centre of every stage's target and
    fingertip, from so far that their extent takes :data:`PATH_SHARE` of the frame."""
    pts = [ps.target_arm for ps in plan.stages if ps.target_arm is not None]
    pts += [ps.robot.fingertip for ps in plan.stages if ps.robot.fingertip is not None]
    allp = np.vstack(pts)
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    extent = float(max(np.max(hi - lo), 0.05))
    cam = dict(CAMERA)
    cam["lookat"] = tuple(float(x) for x in (lo + hi) / 2)
    # MuJoCo's free camera sees 2·tan(22.5°) ≈ 0.83 of its distance across its height
    cam["distance"] = extent / (PATH_SHARE * 0.83)
    return cam


def _joints_png(plan: Plan, j: int, ps: PlanStage, path: Path, banner) -> Path:
    r = ps.robot.retimed
    lim = plan.limits
    rp = ps.replay
    return joints_figure(
        path,
        names=IK_JOINTS,
        learned_t=ps.learned_times,
        learned_q=ps.ik.angles[:, :_N_IK],
        t=r.times,
        q=r.positions[:, :_N_IK],
        v=r.velocities[:, :_N_IK],
        a=r.accelerations[:, :_N_IK],
        rom=lim.rom_deg[:_N_IK],
        max_speed=lim.max_speed,
        max_acceleration=lim.max_acceleration,
        replay_t=None if rp is None else rp.times,
        replay_q=None if rp is None else rp.angles[:, :_N_IK],
        title=f"stage {j}: {ps.name}: joints as learned ({ps.result.learned.shape[0]} points, "
        f"{r.original_duration:.2f} s) and retimed ({r.duration:.2f} s)",
        banner=banner,
    )


def _stage_facts(ps: PlanStage, row: dict) -> list[tuple[str, str]]:
    facts = [
        ("input", row["input"]),
        ("final DTW", f"{row['final_dtw']:.3f} m (best constant {row['best_constant_dtw']:.3f} m)"),
        (
            "learned path vs target",
            f"mean {row['path_error_mean_cm']:.1f} cm ({row['path_error_mean_pct']:.0f} % of the "
            f"{row['extent_cm']:.0f} cm extent), worst {row['path_error_max_cm']:.1f} cm; "
            f"tolerance {row['tolerance_cm']:g} cm",
        ),
        (
            "duration",
            f"{row['learned_duration_s']:.2f} s as learned"
            + (
                ""
                if row["retimed_duration_s"] is None
                else f", {row['retimed_duration_s']:.2f} s exported (at rest at both ends)"
            ),
        ),
        (
            "IK residual",
            f"worst {1000 * row['ik_residual_max_m']:.2f} mm, "
            f"{row['unreachable_points']}/{row['points']} points out of reach",
        ),
    ]
    if row["peak_speed_deg_s"] is not None:
        facts += [
            ("peak joint speed", f"{row['peak_speed_deg_s']:.1f} °/s ({row['peak_speed_joint']})"),
            (
                "peak joint acceleration",
                f"{row['peak_acceleration_deg_s2']:.1f} °/s² ({row['peak_acceleration_joint']})",
            ),
            ("peak joint jerk", f"{row['peak_jerk_deg_s3']:.0f} °/s³ ({row['peak_jerk_joint']})"),
            (
                "time at ≥ 95 % of a limit",
                f"speed {row['time_at_speed_limit_pct']:.0f} %, acceleration "
                f"{row['time_at_acceleration_limit_pct']:.0f} %, jerk "
                f"{row['time_at_jerk_limit_pct']:.0f} %",
            ),
        ]
    if ps.replay is not None:
        facts += [
            (
                "replay, ideal (gravity off)",
                f"mean {row['replay_error_mean_cm']:.2f} cm, worst "
                f"{row['replay_error_max_cm']:.2f} cm",
            ),
            (
                "replay, gravity on (compensated + PD)",
                f"mean {row['gravity_replay_error_mean_cm']:.2f} cm, worst "
                f"{row['gravity_replay_error_max_cm']:.2f} cm",
            ),
        ]
    return facts


def _figure_json(plan: Plan) -> str:
    src = plan.source
    patient = src.frame.to_arm(src.patient_movement.points, src.patient_shoulder)
    healthy = src.frame.to_arm(src.healthy_normal.points, src.healthy_shoulder)
    stages, arm = [], []
    for j, ps in enumerate(plan.stages, start=1):
        label = f"stage {j} ({ps.name})" + ("" if ps.accepted else ", refused")
        tip = None
        if ps.replay is not None:
            tip = ps.robot.fingertip
            t = ps.replay.times
            n = int(max(2, round(t[-1] * VIEW_FPS) + 1))
            for k, tk in zip(np.clip(np.searchsorted(t, np.linspace(0, t[-1], n)), 0,
                                     t.size - 1), np.linspace(0, t[-1], n)):  # fmt: skip
                arm.append(
                    (f"stage {j} ({ps.name}) · {tk:.1f} s of {t[-1]:.1f} s", j,
                     chain_points_reference(ps.replay.angles[k]))
                )  # fmt: skip
        stages.append({"label": label, "target": ps.target_arm, "fingertip": tip})
    if not arm:
        arm.append(("rest", 0, chain_points_reference(joints.REST_DEG)))
    title = f"{src.patient} → {src.healthy}: fingertip paths in the arm's frame"
    return interactive_3d(
        patient=patient, healthy=healthy, stages=stages, arm_frames=arm, title=title,
        frame_ms=1000.0 / VIEW_FPS,
    )  # fmt: skip


def write_media(
    plan: Plan,
    out: Path,
    rows: list[dict],
    *,
    banner: str | None,
    command: str,
    figures: bool = True,
    animations: bool = True,
    files: list[str] | None = None,
    index_link: str | None = None,
) -> tuple[list[Path], dict]:
    """Write the figures, the animations and ``plan.html`` into ``out``; return the paths and
    the time each part took (s). ``figures=False`` writes none of them."""
    if not figures:
        return [], {}
    out = Path(out)
    written: list[Path] = []
    timings: dict[str, float] = {}
    t0 = time.perf_counter()
    src = plan.source
    written.append(_stages_3d(plan, out / "stages_3d.png", banner))
    heat = dend = None
    if src.match is not None:
        heat = match_heatmap(src.match, out / "match_heatmap.png")
        written.append(heat)
    if src.clusters is not None:
        dend = dendrogram_figure(src.clusters, out / "dendrogram.png")
        written.append(dend)
    joints_png = {}
    for j, ps in enumerate(plan.stages, start=1):
        if ps.accepted:
            joints_png[j] = _joints_png(plan, j, ps, out / f"{_stem(j, ps)}_joints.png", banner)
            written.append(joints_png[j])
    timings["figures_s"] = time.perf_counter() - t0
    t1 = time.perf_counter()
    gifs, strip_rows, strip_times, strip_labels, note = {}, [], [], [], None
    playable = [(j, ps) for j, ps in enumerate(plan.stages, start=1) if ps.replay is not None]
    if animations and playable:
        try:
            with ArmRenderer(*GIF_SIZE, camera=_camera(plan)) as renderer:
                for j, ps in playable:
                    idx, fps = _frame_indices(ps)
                    frames = renderer.frames(
                        ps.replay.angles[idx],
                        path=ps.target_arm,
                        fingertip=ps.replay.fingertip[idx],
                    )
                    gifs[j] = write_gif(frames, out / f"{_stem(j, ps)}.gif", fps)
                    written.append(gifs[j])
                    pick = np.linspace(0, len(frames) - 1, STRIP_FRAMES).round().astype(int)
                    strip_rows.append([frames[i] for i in pick])
                    strip_times.append([float(ps.replay.times[idx[i]]) for i in pick])
                    strip_labels.append(f"stage {j}: {ps.name}")
        except RenderError as exc:
            note = f"no animations: {exc}"
            warnings.warn(note, stacklevel=2)
    strip = None
    if strip_rows:
        strip = filmstrip(
            strip_rows, strip_labels, out / "stages_filmstrip.png", times=strip_times, banner=banner
        )
        written.append(strip)
    timings["render_s"] = time.perf_counter() - t1
    t2 = time.perf_counter()
    written.append(write_bundle(out))
    names = [p.name for p in written] + (files or []) + ["plan.html"]
    page = _page(plan, rows, banner, command, gifs, joints_png, heat, dend, strip, names, note,
                 index_link, plan.provenance)  # fmt: skip
    written.append(atomic_write_text(out / "plan.html", page))
    timings["html_s"] = time.perf_counter() - t2
    return written, timings


STATUS_WORDS = {
    "passed": "limits passed, within tolerance",
    "review": "limits passed; over the accuracy tolerance: needs review",
    "refused": "refused by the limit checks: nothing exported",
}


def _page(plan, rows, banner, command, gifs, joints_png, heat, dend, strip, files, note,
          index_link, provenance=None) -> str:  # fmt: skip
    src = plan.source
    words = plan_words(plan)
    header = [
        "stage", "target", "status", "path error mean / worst (cm)", "of extent (%)",
        "duration learned → exported (s)", "peak speed (°/s)", "peak accel. (°/s²)",
        "peak jerk (°/s³)", "replay error ideal / gravity (cm)",
    ]  # fmt: skip
    body = []
    for r in rows:
        body.append(
            {
                "status_class": {"passed": "ok", "review": "review", "refused": "bad"}[r["status"]],
                "cells": [
                    str(r["stage"]),
                    r["target"],
                    r["status"],
                    f"{r['path_error_mean_cm']:.1f} / {r['path_error_max_cm']:.1f}",
                    f"{r['path_error_mean_pct']:.0f}",
                    f"{r['learned_duration_s']:.2f} → {_fmt(r['retimed_duration_s'])}",
                    _fmt(r["peak_speed_deg_s"], 1),
                    _fmt(r["peak_acceleration_deg_s2"], 1),
                    _fmt(r["peak_jerk_deg_s3"], 0),
                    (
                        "–"
                        if r["replay_error_mean_cm"] is None
                        else f"{r['replay_error_mean_cm']:.2f} / "
                        f"{r['gravity_replay_error_mean_cm']:.2f}"
                    ),
                ],
            }
        )
    cards = [
        StageCard(
            title=f"Stage {r['stage']}: {r['target']}",
            status=r["status"],
            status_words=STATUS_WORDS[r["status"]],
            refusal=r["refusal"],
            facts=_stage_facts(ps, r),
            animation=None if j not in gifs else gifs[j].name,
            joints=None if j not in joints_png else joints_png[j].name,
        )
        for j, (ps, r) in enumerate(zip(plan.stages, rows), start=1)
    ]
    match_rows = [
        (
            h,
            f"{d:.3f}",
            "match"
            if h == src.healthy
            else ("passed over: no normal movement" if h in src.passed_over else ""),
        )
        for h, d in src.ranking
    ]
    lim = plan.limits
    limits_header, limits_rows = lim.table()
    notes = [
        f"Fingertip workspace (arm frame): {lim.workspace_text()}.",
        f"Range-of-motion margin {lim.rom_margin_deg:g}°, accuracy tolerance "
        f"{lim.tolerance_cm:g} cm (mean path error).",
    ] + [f"{k}: {v}" for k, v in lim.sources.items()]
    return plan_page(
        provenance=provenance,
        title=f"Progressive plan: {src.patient}, {src.movement} with the {src.side} arm",
        banner=banner,
        command=command,
        index_href=index_link,
        words=words,
        review=any(r["status"] != "passed" for r in rows),
        learner=plan.learner,
        learner_label=plan.record.label,
        seed=plan.seed,
        notes=[note] if note else [],
        stage_header=header,
        stage_rows=body,
        table_note=(
            "Path error: the distance, point by point, between the learned path and the "
            "stage's target (the data's frame), and its mean as a share of the target's "
            f"extent; a stage whose mean is over {lim.tolerance_cm:g} cm needs review. "
            "Durations as learned and as exported (jerk-limited, at rest at both ends). "
            "Replay: the mean distance between the simulated fingertip and the commanded "
            "one, gravity off with ideal servos / gravity on with gravity compensation "
            "and PD servos."
        ),
        cards=cards,
        gif_size=GIF_SIZE,
        figure_json=_figure_json(plan),
        view_note=(
            "The patient's movement (red), the healthy goal (black), each stage's target "
            "(dashed) and where the exported fingertip goes (solid), in the arm's frame "
            "(x forward, y left, z up, m). ▶ plays the arm along the stages in real time, "
            "❚❚ pauses; the slider moves through them."
        ),
        match_note=(
            f"{src.metric.capitalize()} distance between {src.patient}'s movement and "
            "each healthy participant's compensatory movement (Table 20); the "
            "heat map shows every patient, the dendrogram the healthy group's "
            "clustering (Fig. 12)."
        ),
        match_rows=match_rows,
        heatmap=None if heat is None else heat.name,
        dendrogram=None if dend is None else dend.name,
        filmstrip=None if strip is None else strip.name,
        stages_3d="stages_3d.png",
        limits_header=limits_header,
        limits_rows=limits_rows,
        limit_notes=notes,
        files=sorted(set(files)),
    )
