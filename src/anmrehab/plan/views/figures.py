"""Figures of a rehabilitation plan: animations, joint plots, the filmstrip and the 3-D view.

Every function takes arrays (no plan objects) and writes one file atomically, or returns a
figure as JSON-ready data; nothing here computes the plan.

- :func:`write_gif`: an animation from RGB frames (Pillow; one palette for all frames).
- :func:`joints_figure`: joint angles, speeds and accelerations against time for one stage,
  as learned and as retimed, with the range of motion and the limits drawn in.
- :func:`filmstrip`: a few frames of every stage side by side.
- :func:`interactive_3d`: a Plotly figure of the fingertip paths of every stage against the
  patient's and the healthy movement, with the arm's links and a stage/time slider.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import plotly.graph_objects as go
import plotly.io as pio
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from PIL import Image

from anmrehab.atomic import atomic_write_bytes

__all__ = ["filmstrip", "interactive_3d", "joints_figure", "write_gif"]

_STAGE_COLOURS = ("#1f77b4", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22")


def stage_colour(j: int) -> str:
    return _STAGE_COLOURS[j % len(_STAGE_COLOURS)]


def _png(fig: Figure, path, *, tight: bool = True) -> Path:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", bbox_inches="tight" if tight else None)
    return atomic_write_bytes(path, buf.getvalue())


def write_gif(frames, path, fps: float) -> Path:
    """An endlessly looping GIF of ``frames`` (RGB arrays) at ``fps`` frames per second."""
    if not frames:
        raise ValueError("write_gif: no frames")
    # one palette for the whole animation, from its first and last frames (the arm and both
    # ends of the path), mapped without dithering: 20 times faster than a palette per frame
    first, last = (np.asarray(frames[i], dtype=np.uint8) for i in (0, -1))
    palette = Image.fromarray(np.concatenate([first, last], axis=0)).quantize(colors=128)
    images = [
        Image.fromarray(np.asarray(f, dtype=np.uint8)).quantize(
            palette=palette, dither=Image.Dither.NONE
        )
        for f in frames
    ]
    buf = io.BytesIO()
    images[0].save(
        buf,
        format="GIF",
        save_all=True,
        append_images=images[1:],
        duration=max(20, round(1000 / fps)),
        loop=0,
        disposal=1,
    )
    return atomic_write_bytes(path, buf.getvalue())


def joints_figure(
    path,
    *,
    names,
    learned_t,
    learned_q,
    t,
    q,
    v,
    a,
    rom,
    max_speed,
    max_acceleration,
    replay_t=None,
    replay_q=None,
    title: str = "",
    banner: str | None = None,
) -> Path:
    """Joint angles (deg; one panel per joint in ``names``), speeds (°/s) and accelerations
    (°/s²) against time: the learned timing (``learned_t``, ``learned_q``; grey, speeds by
    finite differences), the retimed trajectory (``t``, ``q``, ``v``, ``a``) and, if given, the
    replay's angles. The range of motion ``rom`` (J, 2) is shaded; the speed and acceleration
    limits (J,) are dashed, in each joint's colour."""
    J = len(names)
    fig = Figure(figsize=(2.3 * J + 0.6, 5.8), dpi=150)
    FigureCanvasAgg(fig)
    # a fixed layout: tight_layout costs more than drawing the axes
    grid = fig.add_gridspec(2, 2 * J, left=0.06, right=0.99, bottom=0.09, top=0.88,
                            wspace=0.9, hspace=0.32)  # fmt: skip
    lt = np.asarray(learned_t)
    lq = np.asarray(learned_q)
    lv = np.gradient(lq, lt, axis=0) if lt.size > 1 else np.zeros_like(lq)
    colours = [f"C{j}" for j in range(J)]
    for j, name in enumerate(names):
        ax = fig.add_subplot(grid[0, 2 * j : 2 * j + 2])
        ax.axhspan(rom[j][0], rom[j][1], color="#2ca02c", alpha=0.10, lw=0)
        for y in rom[j]:
            ax.axhline(y, color="#2ca02c", lw=0.9, ls="--")
        ax.plot(lt, lq[:, j], color="0.6", lw=1.0, label="as learned")
        ax.plot(t, q[:, j], color=colours[j], lw=1.6, label="retimed")
        if replay_q is not None:
            ax.plot(replay_t, replay_q[:, j], color="k", lw=0.8, ls=":", label="replayed")
        lo = min(float(q[:, j].min()), float(lq[:, j].min()), float(rom[j][0]))
        hi = max(float(q[:, j].max()), float(lq[:, j].max()), float(rom[j][1]))
        pad = 0.06 * max(hi - lo, 5.0)
        ax.set_ylim(lo - pad, hi + pad)
        ax.set_title(f"{name} (°)", fontsize=10)
        ax.tick_params(labelsize=9)
        ax.grid(alpha=0.25)
        if j == 0:
            ax.set_ylabel("angle (°), range shaded", fontsize=8)
            ax.legend(fontsize=8, loc="best")
    half = J  # the speed panel takes the left half of the second row, accelerations the right
    ax_v = fig.add_subplot(grid[1, :half])
    ax_a = fig.add_subplot(grid[1, half:])
    for j, name in enumerate(names):
        ax_v.plot(lt, np.abs(lv[:, j]), color=colours[j], lw=0.8, alpha=0.35)
        ax_v.plot(t, np.abs(v[:, j]), color=colours[j], lw=1.5, label=name)
        ax_a.plot(t, a[:, j], color=colours[j], lw=1.1, label=name)
    for j in range(J):
        ax_v.axhline(max_speed[j], color=colours[j], lw=0.9, ls="--")
        for y in (-max_acceleration[j], max_acceleration[j]):
            ax_a.axhline(y, color=colours[j], lw=0.9, ls="--")
    ax_v.set_ylabel("|speed| (°/s)", fontsize=8)
    ax_v.set_title("speed: retimed (solid), as learned (faint), limit (dashed)", fontsize=8.5)
    ax_a.set_ylabel("acceleration (°/s²)", fontsize=8)
    ax_a.set_title("acceleration, retimed; limits dashed", fontsize=8.5)
    ax_v.legend(fontsize=8, ncol=J, loc="upper right")
    for ax in (ax_v, ax_a):
        ax.set_xlabel("time (s)", fontsize=8)
        ax.tick_params(labelsize=9)
        ax.grid(alpha=0.25)
    text = title
    if banner:
        text = "SYNTHETIC DATA — " + text
    fig.suptitle(text, fontsize=10, color="firebrick" if banner else "black")
    return _png(fig, path, tight=False)


def filmstrip(rows, labels, path, *, times=None, banner: str | None = None) -> Path:
    """A grid of frames: one row per stage (``rows``: lists of RGB arrays), labelled."""
    n_rows = len(rows)
    n_cols = max((len(r) for r in rows), default=1)
    h, w = (np.asarray(rows[0][0]).shape[:2]) if rows and rows[0] else (300, 400)
    scale = 2.3 / w
    fig = Figure(figsize=(n_cols * w * scale, n_rows * h * scale + 0.5), dpi=150)
    FigureCanvasAgg(fig)
    axes = fig.subplots(n_rows, n_cols, squeeze=False)
    for i, row in enumerate(rows):
        for c in range(n_cols):
            ax = axes[i, c]
            ax.set_axis_off()
            if c < len(row):
                ax.imshow(row[c])
                if times is not None:
                    ax.set_title(f"t = {times[i][c]:.1f} s", fontsize=8)
        axes[i, 0].text(
            -0.04,
            0.5,
            labels[i],
            transform=axes[i, 0].transAxes,
            rotation=90,
            ha="right",
            va="center",
            fontsize=8,
        )
    text = "the arm along each stage (retimed, replayed in MuJoCo)"
    if banner:
        text = "SYNTHETIC DATA — " + text
    fig.suptitle(text, fontsize=9, color="firebrick" if banner else "black")
    fig.tight_layout()
    return _png(fig, path)


def _line(points, name, colour, *, dash=None, width=4, visible=True, group=None, showlegend=True):
    p = np.asarray(points)
    return go.Scatter3d(
        x=p[:, 0],
        y=p[:, 1],
        z=p[:, 2],
        mode="lines",
        name=name,
        legendgroup=group,
        line={"color": colour, "width": width, "dash": dash},
        visible=visible,
        showlegend=showlegend,
    )


def interactive_3d(
    *,
    patient,
    healthy,
    stages,
    arm_frames,
    title: str,
    frame_ms: float = 100.0,
) -> str:
    """A Plotly figure in the arm's frame, as JSON text for ``Plotly.newPlot``.

    ``patient`` and ``healthy``: (N, 3) the patient's and the healthy movement; ``stages``: one
    dict per stage with ``label``, ``target`` (N, 3), ``fingertip`` (M, 3), ``refused``;
    ``arm_frames``: ``(label, stage, chain (9, 3))``, the arm's links at each step, one every
    ``frame_ms`` of the stages' time: ▶ plays them in real time, ❚❚ pauses, the slider names
    each stage where it starts and the title says where the arm is.
    """
    traces = [
        _line(patient, "patient's movement", "#d62728", width=6),
        _line(healthy, "healthy movement (goal)", "#000000", width=6),
    ]
    for j, st in enumerate(stages):
        c = stage_colour(j)
        group = f"s{j}"
        traces.append(
            _line(st["target"], f"{st['label']}: target", c, dash="dash", width=3, group=group)
        )
        if st.get("fingertip") is not None:
            traces.append(
                _line(
                    st["fingertip"], f"{st['label']}: fingertip (retimed)", c, width=5, group=group
                )
            )
    arm_index = len(traces)
    first = np.asarray(arm_frames[0][2]) if arm_frames else np.zeros((2, 3))
    traces.append(
        go.Scatter3d(
            x=first[:, 0],
            y=first[:, 1],
            z=first[:, 2],
            mode="lines+markers",
            name="arm",
            line={"color": "#c98b5e", "width": 10},
            marker={"size": 3, "color": "#6b4a2f"},
        )
    )
    frames = [
        go.Frame(
            name=str(k),
            data=[
                go.Scatter3d(x=np.asarray(ch)[:, 0], y=np.asarray(ch)[:, 1], z=np.asarray(ch)[:, 2])
            ],
            traces=[arm_index],
            layout={"title": {"text": f"{title}<br><sub>arm at {label}</sub>"}},
        )
        for k, (label, _, ch) in enumerate(arm_frames)
    ]
    anim = {"mode": "immediate", "transition": {"duration": 0}}
    steps = []
    for k, (_, stage, _) in enumerate(arm_frames):
        starts = k == 0 or arm_frames[k - 1][1] != stage
        steps.append(
            {
                "label": f"stage {stage}" if starts else "",
                "method": "animate",
                "args": [[str(k)], {**anim, "frame": {"duration": 0, "redraw": True}}],
            }
        )
    fig = go.Figure(data=traces, frames=frames)
    fig.update_layout(
        title={"text": f"{title}<br><sub>arm at {arm_frames[0][0]}</sub>", "font": {"size": 15}},
        height=680,
        margin={"l": 0, "r": 0, "t": 70, "b": 0},
        legend={"x": 0.0, "y": 1.0, "font": {"size": 12}},
        scene={
            "xaxis_title": "x forward (m)",
            "yaxis_title": "y left (m)",
            "zaxis_title": "z up (m)",
            "aspectmode": "data",
            "camera": {"eye": {"x": 1.3, "y": -1.5, "z": 0.6}},
        },
        sliders=[
            {
                "active": 0,
                "steps": steps,
                "currentvalue": {"visible": False},
                "font": {"size": 12},
                "pad": {"t": 10, "l": 110},
                "len": 0.92,
                "x": 0.08,
            }
        ],
        updatemenus=[
            {
                "type": "buttons",
                "direction": "left",
                "showactive": False,
                "x": 0.0,
                "y": 0.0,
                "xanchor": "left",
                "yanchor": "top",
                "pad": {"t": 10},
                "font": {"size": 14},
                "buttons": [
                    {
                        "label": "▶ play",
                        "method": "animate",
                        "args": [
                            None,
                            {
                                **anim,
                                "fromcurrent": True,
                                "frame": {"duration": frame_ms, "redraw": True},
                            },
                        ],
                    },
                    {
                        "label": "❚❚ pause",
                        "method": "animate",
                        "args": [[None], {**anim, "frame": {"duration": 0, "redraw": False}}],
                    },
                ],
            }
        ],
    )
    return pio.to_json(fig, validate=False, pretty=False)
