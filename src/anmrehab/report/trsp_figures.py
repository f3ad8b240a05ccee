"""Figures of the Toronto analyses: the clustering dendrogram (Fig. 12) and the patient match
heat map (Table 20, Fig. 13). The Toronto report and the rehabilitation plan both embed them.

Each function takes the analysis' result object (duck-typed: the attributes it reads are
named in its docstring's class) and writes one PNG atomically, at 150 dpi; nothing here
computes. From synthetic data the title says so (once, whether or not ``title`` does).
"""

from __future__ import annotations

import io
import textwrap
from pathlib import Path

import numpy as np
from matplotlib import colormaps
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle
from scipy.cluster.hierarchy import dendrogram

from anmrehab.atomic import atomic_write_bytes

__all__ = ["dendrogram_figure", "match_heatmap", "per_point_factor"]

DPI = 150
FLAG = "SYNTHETIC DATA — "


def _flagged(text: str, synthetic: bool, width: int = 80) -> str:
    """The title, flagged once from synthetic data, wrapped to ``width`` characters."""
    text = FLAG + text if synthetic and not text.startswith(FLAG) else text
    return textwrap.fill(text, width, break_on_hyphens=False)


def dendrogram_figure(result, path, *, title: str | None = None) -> Path:
    """The dendrogram of a :class:`~anmrehab.rehab.clustering.ClusterResult` (Fig. 12) as a PNG
    (matplotlib Agg, no global state): the cut, and the representatives in bold."""

    fig = Figure(figsize=(7.0, 4.2), dpi=DPI)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    cut = result.cut_height
    dendrogram(
        result.linkage,
        labels=list(result.subjects),
        color_threshold=cut,
        above_threshold_color="0.55",
        ax=ax,
        leaf_font_size=9,
    )
    ax.tick_params(axis="y", labelsize=8)
    ax.axhline(cut, color="0.3", lw=0.8, ls="--")
    reps = set(result.representatives.values())
    for tick in ax.get_xticklabels():
        if tick.get_text() in reps:
            tick.set_fontweight("bold")
    unit = "m" if result.metric == "euclidean" else "DTW"
    ax.set_ylabel(f"{result.metric} distance ({unit}), {result.method} linkage", fontsize=9)
    default = (
        f"{result.task}: healthy central trajectories, k = {result.k} "
        f"({result.k_chosen_by}); bold = representative"
    )
    text = _flagged(title or default, result.synthetic)
    ax.set_title(text, fontsize=9.5, color="firebrick" if result.synthetic else "black")
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return atomic_write_bytes(path, buf.getvalue())


def per_point_factor(metric: str, points: int) -> float:
    """What turns a distance of two ``points``-point trajectories into cm a point: the
    Euclidean norm of the flattened difference over √N (the RMS distance of a point), a DTW
    over N (its cost a point); metres to cm."""
    return 100.0 / (np.sqrt(points) if metric == "euclidean" else points)


def match_heatmap(result, path, *, title: str | None = None, points: int | None = None) -> Path:
    """Heat-map of a :class:`~anmrehab.rehab.matching.MatchResult` (Table 20, Fig. 13): the
    patients × healthy matrix, rows in dendrogram order with the dendrogram at the left;
    missing cells grey and marked "–", each patient's nearest cell outlined. With ``points``
    (the trajectories' length) the cells are cm a point (:func:`per_point_factor`)."""
    order = result.row_order()
    factor = 1.0 if points is None else per_point_factor(result.metric, points)
    M = result.distances.loc[order] * factor
    cols = list(M.columns)
    fig = Figure(figsize=(1.8 + 0.66 * len(cols), 1.5 + 0.42 * len(order)), dpi=DPI)
    FigureCanvasAgg(fig)
    grid = fig.add_gridspec(1, 3, width_ratios=[1.2, 0.62 * len(cols), 0.25], wspace=0.12)
    ax_d, ax, ax_c = fig.add_subplot(grid[0]), fig.add_subplot(grid[1]), fig.add_subplot(grid[2])
    if result.row_linkage is not None:
        dendrogram(
            result.row_linkage,
            orientation="left",
            ax=ax_d,
            no_labels=True,
            color_threshold=0,
            above_threshold_color="0.4",
        )
        ax_d.set_ylim(10 * len(order), 0)  # leaf i sits at 10 i + 5, row i of the map
    ax_d.axis("off")
    vals = M.to_numpy(dtype=float)
    masked = np.ma.masked_invalid(vals)
    cmap = colormaps["viridis_r"].with_extremes(bad="0.85")
    im = ax.imshow(masked, cmap=cmap, aspect="auto")
    ax.set_xticks(range(len(cols)), cols, fontsize=8)
    ax.set_yticks(range(len(order)), order, fontsize=8)
    finite = vals[np.isfinite(vals)]
    # viridis_r runs from light (low) to dark (high): white text from 55 % of the range up
    mid = float(finite.min() + 0.55 * np.ptp(finite)) if finite.size else 0.0
    for i in range(vals.shape[0]):
        for j in range(vals.shape[1]):
            v = vals[i, j]
            txt = "–" if np.isnan(v) else (f"{v:.2f}" if points is None else f"{v:.1f}")
            ax.text(
                j,
                i,
                txt,
                ha="center",
                va="center",
                fontsize=8,
                color="white" if np.isfinite(v) and v > mid else "black",  # dark cells: white
            )
    nearest = result.nearest().set_index("patient")
    for i, p in enumerate(order):
        h = nearest.loc[p, "nearest"]
        if h is not None and not (isinstance(h, float) and np.isnan(h)):
            j = cols.index(h)
            ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, lw=1.8, ec="red"))
    unit = (
        f"{result.metric} distance"
        if points is None
        else ("RMS distance a point, cm" if result.metric == "euclidean" else "DTW a point, cm")
    )
    fig.colorbar(im, cax=ax_c, label=unit)
    default = (
        f"{result.task}: patients vs healthy {result.compensation} ({result.metric}); "
        f"red = nearest, grey = missing"
    )
    text = _flagged(title or default, result.synthetic, width=max(60, 9 * len(cols)))
    fig.suptitle(text, fontsize=9.5, color="firebrick" if result.synthetic else "black")
    buf = io.BytesIO()
    fig.savefig(buf, format="png", bbox_inches="tight")
    return atomic_write_bytes(path, buf.getvalue())
