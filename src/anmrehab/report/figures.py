"""Figures of result tables: data classes that describe a figure, and :func:`draw`.

- :class:`CurveFigure`: a grid of learning-curve panels, each a median line with an IQR band
  across seeds, plus reference lines (the best-constant DTW, a stage boundary).
- :class:`BarFigure`: grouped bars (median with IQR whiskers), e.g. with against without
  transfer learning.
- :class:`HeatmapFigure`: one or more grids of numbers side by side (ours beside the paper's).
- :class:`ScatterFigure`: labelled points, e.g. first-cycle DTW against target distance.
- :class:`ImageFigure`: a figure another function draws (e.g. the dendrogram of Fig. 12).

Every figure is written as one PNG at :data:`DPI` dots per inch, atomically, by :func:`draw`.
A figure is at most :data:`MAX_WIDTH_IN` inches wide and its smallest text is 8 pt, so that a
page showing it at its own size (96 CSS px an inch) fits it into 1280 px with legible labels.
``table`` names the table a figure belongs beside. ``y_factor`` scales every value drawn
(e.g. 100 / N turns a DTW into cm a point). Nothing here knows how the numbers were computed.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from anmrehab.report.plots import _plt, save_figure

__all__ = [
    "DPI",
    "MAX_WIDTH_IN",
    "Band",
    "BarFigure",
    "BarSeries",
    "CurveFigure",
    "Grid",
    "HeatmapFigure",
    "ImageFigure",
    "Panel",
    "ScatterFigure",
    "ScatterSeries",
    "draw",
]

#: Resolution of every figure, and the widest a figure may be (inches).
DPI = 150
MAX_WIDTH_IN = 12.6
#: Font sizes (points): tick labels and legends, axis labels, panel titles, figure titles.
SMALL, LABEL, PANEL, TITLE = 8.0, 9.0, 9.5, 11.0

_COLORS = [
    "#1f77b4",
    "#d62728",
    "#2ca02c",
    "#9467bd",
    "#ff7f0e",
    "#8c564b",
    "#17becf",
    "#7f7f7f",
    "#bcbd22",
    "#e377c2",
]


@dataclass
class Band:
    """A median curve with its inter-quartile band across seeds."""

    label: str
    x: np.ndarray
    median: np.ndarray
    q25: np.ndarray
    q75: np.ndarray
    color: str | None = None
    style: str = "-"


@dataclass
class Panel:
    title: str
    bands: list[Band]
    hlines: list[tuple[float, str]] = field(default_factory=list)  # (y, label)
    vlines: list[tuple[float, str]] = field(default_factory=list)  # (x, label)
    muted: bool = False  # grey background (e.g. a cell outside the adaptive chains)


@dataclass
class CurveFigure:
    id: str
    title: str
    panels: list[Panel]
    ncols: int = 4
    xlabel: str = "cycle"
    ylabel: str = "best DTW"
    sharey: bool = False
    caption: str = ""
    panel_size: tuple[float, float] = (3.05, 2.25)
    table: str | None = None
    y_factor: float = 1.0


@dataclass
class BarSeries:
    label: str
    median: np.ndarray
    q25: np.ndarray
    q75: np.ndarray
    color: str | None = None


@dataclass
class BarFigure:
    id: str
    title: str
    groups: list[str]
    series: list[BarSeries]
    ylabel: str = "DTW"
    markers: list[tuple[np.ndarray, str]] = field(default_factory=list)  # per-group (y, label)
    caption: str = ""
    table: str | None = None
    y_factor: float = 1.0


@dataclass
class Grid:
    title: str
    rows: list[str]
    cols: list[str]
    values: np.ndarray  # (len(rows), len(cols)); NaN = blank
    fmt: str = ".1f"
    xlabel: str = "to"
    ylabel: str = "from"


@dataclass
class HeatmapFigure:
    id: str
    title: str
    grids: list[Grid]
    colorbar: str = ""
    caption: str = ""
    table: str | None = None
    #: One colour scale for every grid (``vmin``/``vmax``, or the grids' joint range).
    shared: bool = False
    vmin: float | None = None
    vmax: float | None = None


@dataclass
class ScatterSeries:
    label: str
    x: np.ndarray
    y: np.ndarray
    color: str | None = None


@dataclass
class ScatterFigure:
    id: str
    title: str
    series: list[ScatterSeries]
    xlabel: str
    ylabel: str
    diagonal: bool = False
    caption: str = ""
    table: str | None = None


@dataclass
class ImageFigure:
    """A figure drawn by ``render(path, title)``, which writes the PNG and returns its path."""

    id: str
    title: str
    render: Callable[[Path, str], Path]
    caption: str = ""
    table: str | None = None


def _short(text: str, n: int = 40) -> str:
    return text if len(text) <= n else text[: n - 1] + "…"


def _legend_below(fig, handles: dict, ncol: int = 4) -> None:
    """The figure's legend in a row under the panels (constrained layout makes room)."""
    if handles:
        fig.legend(
            list(handles.values()),
            list(handles.keys()),
            loc="outside lower center",
            ncol=min(ncol, len(handles)),
            fontsize=SMALL,
            frameon=False,
        )


def _curves(spec: CurveFigure, plt):
    n = len(spec.panels)
    ncols = max(1, min(spec.ncols, n))
    nrows = math.ceil(n / ncols)
    w, h = spec.panel_size
    w = min(w, MAX_WIDTH_IN / ncols)
    fig, axes = plt.subplots(
        nrows,
        ncols,
        figsize=(w * ncols, h * nrows + 0.9),
        squeeze=False,
        sharey=spec.sharey,
        layout="constrained",
    )
    legend = {}
    f = spec.y_factor
    for k, ax in enumerate(axes.flat):
        if k >= n:
            ax.set_visible(False)
            continue
        p = spec.panels[k]
        if p.muted:
            ax.set_facecolor("#f0f0f0")
        for i, b in enumerate(p.bands):
            color = b.color or _COLORS[i % len(_COLORS)]
            (line,) = ax.plot(b.x, f * np.asarray(b.median), b.style, color=color, lw=1.4)
            ax.fill_between(
                b.x, f * np.asarray(b.q25), f * np.asarray(b.q75), color=color, alpha=0.22, lw=0
            )
            legend.setdefault(b.label, line)
        for y, lab in p.hlines:
            line = ax.axhline(f * y, color="0.35", ls="--", lw=0.9)
            legend.setdefault(lab, line)
        for x, lab in p.vlines:
            line = ax.axvline(x, color="0.55", ls=":", lw=0.9)
            legend.setdefault(lab, line)
        ax.set_title(_short(p.title, 44), fontsize=PANEL)
        ax.tick_params(labelsize=SMALL)
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.25)
        if k % ncols == 0:
            ax.set_ylabel(spec.ylabel, fontsize=LABEL)
        if k >= n - ncols:
            ax.set_xlabel(spec.xlabel, fontsize=LABEL)
    fig.suptitle(spec.title, fontsize=TITLE)
    _legend_below(fig, legend)
    return fig


def _bars(spec: BarFigure, plt):
    g = len(spec.groups)
    s = len(spec.series)
    width_in = min(MAX_WIDTH_IN, max(6.0, 0.32 * g * max(1, s) + 2.0))
    fig, ax = plt.subplots(figsize=(width_in, 4.6), layout="constrained")
    x = np.arange(g)
    width = 0.8 / max(s, 1)
    f = spec.y_factor
    top = 0.0
    for i, ser in enumerate(spec.series):
        color = ser.color or _COLORS[i % len(_COLORS)]
        pos = x - 0.4 + width * (i + 0.5)
        med = f * np.asarray(ser.median, float)
        lo, hi = f * np.asarray(ser.q25, float), f * np.asarray(ser.q75, float)
        err = np.clip(np.vstack([med - lo, hi - med]), 0, None)
        ax.bar(pos, med, width * 0.92, color=color, label=ser.label, alpha=0.85)
        # whiskers only where there is a spread (a single run, e.g. the paper's, has none)
        spread = np.isfinite(err).all(axis=0) & (err.sum(axis=0) > 0)
        if spread.any():
            ax.errorbar(
                pos[spread], med[spread], yerr=err[:, spread], fmt="none", ecolor="k", lw=0.8,
                capsize=2,
            )  # fmt: skip
        top = max(top, np.nanmax(np.concatenate([med, hi, [0.0]])))
    for j, (ys, lab) in enumerate(spec.markers):
        ys = f * np.asarray(ys, float)
        ax.scatter(
            x,
            ys,
            marker="_",
            s=300,
            color="k",
            zorder=5,
            label=lab,
            linewidths=1.6 if j == 0 else 1.0,
        )
        top = max(top, np.nanmax(np.concatenate([ys, [0.0]])))
    ax.set_xticks(x)
    ax.set_xticklabels(
        spec.groups, rotation=35 if g > 4 else 0, ha="right" if g > 4 else "center", fontsize=SMALL
    )
    ax.tick_params(axis="y", labelsize=SMALL)
    ax.set_ylabel(spec.ylabel, fontsize=LABEL)
    ax.set_ylim(0, top * 1.08 if top > 0 else 1.0)  # every whisker and marker inside
    ax.grid(axis="y", alpha=0.3)
    ax.set_title(spec.title, fontsize=TITLE)
    handles, labels = ax.get_legend_handles_labels()
    _legend_below(fig, dict(zip(labels, handles, strict=True)), ncol=3)
    return fig


def _heat_range(spec: HeatmapFigure) -> tuple[float, float] | None:
    if not spec.shared:
        return None
    vals = np.concatenate([np.asarray(gr.values, float).ravel() for gr in spec.grids])
    finite = vals[np.isfinite(vals)]
    lo = spec.vmin if spec.vmin is not None else (float(finite.min()) if finite.size else 0.0)
    hi = spec.vmax if spec.vmax is not None else (float(finite.max()) if finite.size else 1.0)
    return lo, hi


def _heatmaps(spec: HeatmapFigure, plt):
    k = len(spec.grids)
    ncell = max(len(gr.cols) for gr in spec.grids)
    nrow = max(len(gr.rows) for gr in spec.grids)
    w, h = 0.8 * ncell + 2.6, 0.5 * nrow + 2.3
    stacked = k * w > MAX_WIDTH_IN
    if stacked:  # wide grids: one above the other
        w = min(w, MAX_WIDTH_IN)
        fig, axes = plt.subplots(k, 1, figsize=(w, k * h), squeeze=False, layout="constrained")
    else:
        fig, axes = plt.subplots(1, k, figsize=(k * w, h), squeeze=False, layout="constrained")
    shared = _heat_range(spec)
    for ax, gr in zip(axes.flat, spec.grids):
        v = np.asarray(gr.values, float)
        finite = v[np.isfinite(v)]
        lo, hi = shared or (0.0, float(finite.max()) if finite.size else 1.0)
        im = ax.imshow(np.ma.masked_invalid(v), cmap="viridis_r", vmin=lo, vmax=hi, aspect="auto")
        for (i, j), val in np.ndenumerate(v):
            if np.isfinite(val):
                dark = (val - lo) > 0.55 * (hi - lo)
                ax.text(
                    j,
                    i,
                    f"{val:{gr.fmt}}",
                    ha="center",
                    va="center",
                    fontsize=SMALL,
                    color="white" if dark else "black",
                )
        ax.set_xticks(range(len(gr.cols)))
        ax.set_xticklabels(gr.cols, rotation=35, ha="right", fontsize=SMALL)
        ax.set_yticks(range(len(gr.rows)))
        ax.set_yticklabels(gr.rows, fontsize=SMALL)
        ax.set_xlabel(gr.xlabel, fontsize=LABEL)
        ax.set_ylabel(gr.ylabel, fontsize=LABEL)
        ax.set_title(gr.title, fontsize=PANEL)
        cb = fig.colorbar(im, ax=ax, fraction=0.05, pad=0.02)
        cb.ax.tick_params(labelsize=SMALL)
        if spec.colorbar:
            cb.set_label(spec.colorbar, fontsize=SMALL)
    fig.suptitle(spec.title, fontsize=TITLE)
    return fig


def _scatter(spec: ScatterFigure, plt):
    fig, ax = plt.subplots(figsize=(6.2, 4.8), layout="constrained")
    allv = []
    for i, ser in enumerate(spec.series):
        color = ser.color or _COLORS[i % len(_COLORS)]
        ax.scatter(ser.x, ser.y, s=22, color=color, label=ser.label, alpha=0.85)
        allv += [np.asarray(ser.x, float), np.asarray(ser.y, float)]
    if spec.diagonal and allv:
        both = np.concatenate(allv)
        top = float(np.nanmax(both)) if both.size else 1.0
        ax.plot([0, top], [0, top], color="0.5", ls="--", lw=0.9, label="y = x")
    ax.set_xlabel(spec.xlabel, fontsize=LABEL)
    ax.set_ylabel(spec.ylabel, fontsize=LABEL)
    ax.tick_params(labelsize=SMALL)
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=SMALL)
    ax.set_title(spec.title, fontsize=TITLE)
    return fig


def draw(spec, path: str | Path) -> Path:
    """Draw a figure spec to a PNG at ``path`` (atomically, :data:`DPI`); return the path."""
    if isinstance(spec, ImageFigure):
        return spec.render(Path(path), spec.title)
    plt = _plt()
    kinds = {
        CurveFigure: _curves,
        BarFigure: _bars,
        HeatmapFigure: _heatmaps,
        ScatterFigure: _scatter,
    }
    try:
        make = kinds[type(spec)]
    except KeyError:
        raise TypeError(f"no renderer for {type(spec).__name__}") from None
    return save_figure(make(spec, plt), path, dpi=DPI)
