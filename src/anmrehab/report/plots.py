"""Figures. Every function writes one PNG atomically and returns its path."""

from __future__ import annotations

import io
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
import numpy as np

from anmrehab.atomic import atomic_write_bytes

__all__ = ["figure_png", "plot_learning", "save_figure"]


def _plt():
    """pyplot on the Agg backend (files only: no display is needed or opened)."""
    matplotlib.use("Agg", force=True)
    return plt


def figure_png(fig, dpi: int = 150) -> bytes:
    """The PNG of a pyplot figure (cropped to what it draws), which is then closed."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    _plt().close(fig)
    return buf.getvalue()


def save_figure(fig, path, dpi: int = 150) -> Path:
    """Write :func:`figure_png` of ``fig`` to ``path`` atomically; return the path."""
    return atomic_write_bytes(path, figure_png(fig, dpi))


def plot_learning(
    path, history, target, learned, *, best_constant: float | None = None, title: str = ""
) -> Path:
    """Learning curve (best DTW per cycle) beside the target and learned paths in 3-D."""
    plt = _plt()
    fig = plt.figure(figsize=(11, 4.4))
    ax = fig.add_subplot(1, 2, 1)
    cycles = np.arange(1, len(history) + 1)
    ax.plot(cycles, history, color="C0", lw=1.6, label="best DTW (ANM)")
    if best_constant is not None:
        ax.axhline(
            best_constant, color="0.4", ls="--", lw=1, label=f"best constant ({best_constant:.3g})"
        )
    ax.set_xlabel("cycle")
    ax.set_ylabel("DTW (sum over x, y, z)")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title("learning curve", fontsize=10)
    ax3 = fig.add_subplot(1, 2, 2, projection="3d")
    t = np.asarray(target)
    lr = np.asarray(learned)
    ax3.plot(t[:, 0], t[:, 1], t[:, 2], color="k", lw=2, label="target")
    ax3.plot(lr[:, 0], lr[:, 1], lr[:, 2], color="C1", lw=1.6, label="learned")
    ax3.scatter(*t[0], color="k", s=18)
    ax3.scatter(*lr[0], color="C1", s=18)
    ax3.set_xlabel("x (m)")
    ax3.set_ylabel("y (m)")
    ax3.set_zlabel("z (m)")
    both = np.vstack([t, lr])
    mid = (both.max(0) + both.min(0)) / 2
    half = max(float((both.max(0) - both.min(0)).max()) / 2, 1e-3)
    ax3.set_xlim(mid[0] - half, mid[0] + half)
    ax3.set_ylim(mid[1] - half, mid[1] + half)
    ax3.set_zlim(mid[2] - half, mid[2] + half)
    ax3.legend(loc="upper left", fontsize=8)
    ax3.set_title("target and learned trajectory", fontsize=10)
    if title:
        fig.suptitle(title, fontsize=11)
    return save_figure(fig, path)
