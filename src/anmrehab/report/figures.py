"""Figures of result tables: data classes that describe a figure, and :func:`draw`.

- :class:`CurveFigure`: a grid of learning-curve panels, each a median line with an IQR band
  across seeds, plus reference lines (the best-constant DTW, a stage boundary).
- :class:`BarFigure`: grouped bars (median with IQR whiskers), e.g. with against without
  transfer learning.
- :class:`HeatmapFigure`: one or more grids of numbers side by side (ours beside the paper's).
- :class:`ScatterFigure`: labelled points, e.g. first-cycle DTW against target distance.

Every figure is written as one PNG, atomically, by :func:`draw`. Nothing here knows how the
numbers were computed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from anmrehab.report.plots import _plt, save_figure

__all__ = [
    "Band",
    "BarFigure",
    "BarSeries",
    "CurveFigure",
    "Grid",
    "HeatmapFigure",
    "Panel",
    "ScatterFigure",
    "ScatterSeries",
    "draw",
]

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
    panel_size: tuple[float, float] = (3.4, 2.3)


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


@dataclass
class Grid:
    title: str
    rows: list[str]
    cols: list[str]
    values: np.ndarray  # (len(rows), len(cols)); NaN = blank
    fmt: str = ".1f"


@dataclass
class HeatmapFigure:
    id: str
    title: str
    grids: list[Grid]
    colorbar: str = ""
    caption: str = ""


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


def _short(text: str, n: int = 40) -> str:
    return text if len(text) <= n else text[: n - 1] + "…"


def _curves(spec: CurveFigure, plt):
    n = len(spec.panels)
    ncols = max(1, min(spec.ncols, n))
    nrows = math.ceil(n / ncols)
    w, h = spec.panel_size
    fig, axes = plt.subplots(
        nrows, ncols, figsize=(w * ncols, h * nrows + 0.7), squeeze=False, sharey=spec.sharey
    )
    legend = {}
    for k, ax in enumerate(axes.flat):
        if k >= n:
            ax.set_visible(False)
            continue
        p = spec.panels[k]
        if p.muted:
            ax.set_facecolor("#f0f0f0")
        for i, b in enumerate(p.bands):
            color = b.color or _COLORS[i % len(_COLORS)]
            (line,) = ax.plot(b.x, b.median, b.style, color=color, lw=1.4)
            ax.fill_between(b.x, b.q25, b.q75, color=color, alpha=0.22, lw=0)
            legend.setdefault(b.label, line)
        for y, lab in p.hlines:
            line = ax.axhline(y, color="0.35", ls="--", lw=0.9)
            legend.setdefault(lab, line)
        for x, lab in p.vlines:
            line = ax.axvline(x, color="0.55", ls=":", lw=0.9)
            legend.setdefault(lab, line)
        ax.set_title(_short(p.title, 46), fontsize=8.5)
        ax.tick_params(labelsize=7)
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.25)
        if k % ncols == 0:
            ax.set_ylabel(spec.ylabel, fontsize=8)
        if k >= n - ncols:
            ax.set_xlabel(spec.xlabel, fontsize=8)
    fig.suptitle(spec.title, fontsize=11)
    if legend:
        fig.legend(
            list(legend.values()),
            list(legend.keys()),
            loc="lower center",
            ncol=min(4, len(legend)),
            fontsize=8,
            frameon=False,
            bbox_to_anchor=(0.5, -0.01),
        )
    fig.tight_layout(rect=(0, 0.05, 1, 0.97))
    return fig


def _bars(spec: BarFigure, plt):
    g = len(spec.groups)
    s = len(spec.series)
    fig, ax = plt.subplots(figsize=(max(6.0, 0.75 * g * max(1, s) / 2 + 2), 4.2))
    x = np.arange(g)
    width = 0.8 / max(s, 1)
    for i, ser in enumerate(spec.series):
        color = ser.color or _COLORS[i % len(_COLORS)]
        pos = x - 0.4 + width * (i + 0.5)
        med = np.asarray(ser.median, float)
        err = np.vstack([med - np.asarray(ser.q25, float), np.asarray(ser.q75, float) - med])
        ax.bar(pos, med, width * 0.92, color=color, label=ser.label, alpha=0.85)
        ax.errorbar(pos, med, yerr=np.clip(err, 0, None), fmt="none", ecolor="k", lw=0.8, capsize=2)
    for j, (ys, lab) in enumerate(spec.markers):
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
    ax.set_xticks(x)
    ax.set_xticklabels(spec.groups, rotation=35, ha="right", fontsize=8)
    ax.set_ylabel(spec.ylabel)
    ax.set_ylim(bottom=0)
    ax.grid(axis="y", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.0, 1.0), frameon=False)
    ax.set_title(spec.title, fontsize=11)
    fig.tight_layout()
    return fig


def _heatmaps(spec: HeatmapFigure, plt):
    k = len(spec.grids)
    ncell = max(len(gr.cols) for gr in spec.grids)
    nrow = max(len(gr.rows) for gr in spec.grids)
    w, h = 0.95 * ncell + 2.8, 0.55 * nrow + 2.2
    if k * ncell > 12:  # wide grids: one above the other
        fig, axes = plt.subplots(k, 1, figsize=(w, k * h), squeeze=False)
    else:
        fig, axes = plt.subplots(1, k, figsize=(k * w, h), squeeze=False)
    for ax, gr in zip(axes.flat, spec.grids):
        v = np.asarray(gr.values, float)
        finite = v[np.isfinite(v)]
        vmax = float(finite.max()) if finite.size else 1.0
        im = ax.imshow(np.ma.masked_invalid(v), cmap="viridis_r", vmin=0, vmax=vmax, aspect="auto")
        for (i, j), val in np.ndenumerate(v):
            if np.isfinite(val):
                ax.text(
                    j,
                    i,
                    f"{val:{gr.fmt}}",
                    ha="center",
                    va="center",
                    fontsize=7.5,
                    color="white" if val > 0.55 * vmax else "black",
                )
        ax.set_xticks(range(len(gr.cols)))
        ax.set_xticklabels(gr.cols, rotation=40, ha="right", fontsize=7.5)
        ax.set_yticks(range(len(gr.rows)))
        ax.set_yticklabels(gr.rows, fontsize=7.5)
        ax.set_xlabel("to", fontsize=8)
        ax.set_ylabel("from", fontsize=8)
        ax.set_title(gr.title, fontsize=9)
        cb = fig.colorbar(im, ax=ax, fraction=0.05, pad=0.02)
        cb.ax.tick_params(labelsize=7)
        if spec.colorbar:
            cb.set_label(spec.colorbar, fontsize=7.5)
    fig.suptitle(spec.title, fontsize=11)
    fig.tight_layout()
    return fig


def _scatter(spec: ScatterFigure, plt):
    fig, ax = plt.subplots(figsize=(5.6, 4.4))
    allv = []
    for i, ser in enumerate(spec.series):
        color = ser.color or _COLORS[i % len(_COLORS)]
        ax.scatter(ser.x, ser.y, s=22, color=color, label=ser.label, alpha=0.85)
        allv += [np.asarray(ser.x, float), np.asarray(ser.y, float)]
    if spec.diagonal and allv:
        both = np.concatenate(allv)
        top = float(np.nanmax(both)) if both.size else 1.0
        ax.plot([0, top], [0, top], color="0.5", ls="--", lw=0.9, label="y = x")
    ax.set_xlabel(spec.xlabel)
    ax.set_ylabel(spec.ylabel)
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(spec.title, fontsize=11)
    fig.tight_layout()
    return fig


def draw(spec, path: str | Path) -> Path:
    """Draw a figure spec to a PNG at ``path`` (atomically); return the path."""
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
    return save_figure(make(spec, plt), path, dpi=90)
