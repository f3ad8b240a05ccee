"""Figures of the arm and its movements (matplotlib's Agg canvas: no display, no pyplot state).

Each function draws from data it is given and writes one PNG atomically.
"""

from __future__ import annotations

import io
import os
from collections.abc import Mapping
from pathlib import Path

import matplotlib as mpl
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from anmrehab.arm.joints import MOTOR_NAMES, MOTOR_RANGES, REST_DEG
from anmrehab.arm.kinematics import chain_points_reference
from anmrehab.atomic import atomic_write_bytes

__all__ = ["plot_angles", "plot_world"]

#: Line style per number of moving motors (1-4), so the degree of freedom reads at a glance.
_DOF_STYLE = {1: "-", 2: "--", 3: "-.", 4: ":"}


def _figure(width: float, height: float):
    fig = Figure(figsize=(width, height), dpi=110)
    FigureCanvasAgg(fig)
    return fig


def _save(fig, path: str | os.PathLike) -> Path:
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return atomic_write_bytes(path, buf.getvalue())


def plot_world(
    trajectories: Mapping[str, object], path: str | os.PathLike, *, title: str | None = None
) -> Path:
    """Fingertip paths (``{name: Trajectory}``) with the arm drawn at rest; writes a PNG.

    A 3-D view and three projections (front, side, top), all at equal scale. Paths are coloured
    per combination and styled by the number of moving motors; a triangle marks each path's
    farthest point from the rest pose, where the fingertip starts and ends.
    """
    fig = _figure(15, 10)
    fig.subplots_adjust(left=0.065, right=0.80, bottom=0.06, top=0.92, wspace=0.25, hspace=0.22)
    ax3 = fig.add_subplot(2, 2, 1, projection="3d")
    views = [  # (subplot, horizontal axis, vertical axis, title)
        (fig.add_subplot(2, 2, 2), 1, 2, "front view (facing the person)"),
        (fig.add_subplot(2, 2, 3), 0, 2, "side view (seen from the right)"),
        (fig.add_subplot(2, 2, 4), 0, 1, "top view"),
    ]
    labels = ("x forward (m)", "y left (m)", "z up (m)")

    arm = chain_points_reference(REST_DEG)
    torso = np.array([[-0.08, 0.0, 0.02], [-0.08, 0.0, -0.45]])
    colours = mpl.colormaps["tab20"](np.linspace(0, 1, 20))
    paths = [(name, np.asarray(tr.points)) for name, tr in trajectories.items()]

    def draw(ax, dims):
        ax.plot(
            *torso[:, dims].T,
            color="0.6",
            lw=14,
            alpha=0.35,
            solid_capstyle="round",
            label="torso (for scale)",
        )
        ax.plot(*arm[:, dims].T, color="0.25", lw=5, solid_capstyle="round", label="arm at rest")
        ax.plot(*arm[1:-1, dims].T, "o", color="0.1", ms=4)
        for k, (name, pts) in enumerate(paths):
            c = colours[k % 20]
            style = _DOF_STYLE.get(name.count("+") + 1, "-")
            ax.plot(*pts[:, dims].T, style, color=c, lw=1.8, label=name)
            far = int(np.argmax(np.linalg.norm(pts - pts[0], axis=1)))
            ax.plot(*pts[far, dims], "^", color=c, ms=6)
        ax.plot(*arm[-1, dims], "o", color="k", ms=6, label="fingertip at rest")

    draw(ax3, [0, 1, 2])
    allpts = np.vstack([arm, *(p for _, p in paths)])
    lo, hi = allpts.min(axis=0), allpts.max(axis=0)
    centre, half = (lo + hi) / 2, (hi - lo).max() / 2 * 1.05
    for d, setlim in enumerate((ax3.set_xlim, ax3.set_ylim, ax3.set_zlim)):
        setlim(centre[d] - half, centre[d] + half)
    ax3.set_box_aspect((1, 1, 1))  # equal aspect: a metre is a metre on every axis
    ax3.set_xlabel(labels[0])
    ax3.set_ylabel(labels[1])
    ax3.set_zlabel(labels[2])
    ax3.view_init(elev=20, azim=-50)
    ax3.set_title("3-D view (from front right)")

    for ax, h, v, name in views:
        draw(ax, [h, v])
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel(labels[h])
        ax.set_ylabel(labels[v])
        ax.set_title(name)
        ax.grid(alpha=0.3)

    handles, names = views[0][0].get_legend_handles_labels()
    fig.legend(
        handles,
        names,
        loc="center left",
        bbox_to_anchor=(0.81, 0.5),
        fontsize=10,
        frameon=False,
        title="line: solid 1, dashed 2,\ndash-dot 3, dotted 4 motors;\ntriangle: farthest point",
    )
    fig.suptitle(
        title
        or "Artificial World: fingertip paths of the 15 movement combinations "
        "(right arm, out and back)",
        fontsize=14,
    )
    return _save(fig, path)


def plot_angles(
    angles_deg: np.ndarray, dt: float, path: str | os.PathLike, *, title: str | None = None
) -> Path:
    """The motor angle profiles (n, 4), deg, against time, with the working ranges; a PNG."""
    a = np.asarray(angles_deg, dtype=np.float64)
    t = dt * np.arange(a.shape[0])
    fig = _figure(9, 4.8)
    ax = fig.add_subplot(1, 1, 1)
    for i, name in enumerate(MOTOR_NAMES):
        line = ax.plot(t, a[:, i], "-o", ms=3, lw=1.5, label=f"motor {i + 1}: {name}")[0]
        ax.axhline(MOTOR_RANGES[i, 1], color=line.get_color(), lw=0.8, ls=":", alpha=0.7)
    ax.set_xlabel(f"time (s)  (samples every {dt:g} s)")
    ax.set_ylabel("motor angle (deg)")
    ax.set_title(
        title or "Preset movement profiles (minimum jerk, out and back); dotted: upper limit"
    )
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right", fontsize=9)
    fig.tight_layout()
    return _save(fig, path)
