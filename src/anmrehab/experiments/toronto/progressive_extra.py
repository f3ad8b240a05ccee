"""How Tables 22–25 are shown: the summary of a selection of runs, the columns and notes of a
table, the extra table of what later stages take as input, the learning curves and the
final-DTW bars."""

from __future__ import annotations

import numpy as np
import pandas as pd

from anmrehab.data.trsp import N_POINTS
from anmrehab.experiments.curves import band
from anmrehab.experiments.framework.history import stage_history
from anmrehab.experiments.framework.records import record_of
from anmrehab.experiments.scales import TorontoScale
from anmrehab.experiments.statistics import summarise
from anmrehab.experiments.toronto.runs import PROGRESSIVE, progressive_tasks, representatives
from anmrehab.report.figures import BarFigure, BarSeries, CurveFigure, Panel
from anmrehab.report.tables import Column, Table

__all__ = [
    "MEASURES",
    "PAPER_INPUT",
    "columns",
    "inputs_table",
    "notes",
    "progressive_bars",
    "progressive_curves",
    "progressive_groups",
    "rule",
    "summary",
]

#: The stage input of the paper's progressive learning (the previous stage's output).
PAPER_INPUT = "previous_output"


def _rec(records, key, seed):
    return record_of(records, PROGRESSIVE, key, seed)


def _concat(rec) -> np.ndarray:
    return np.concatenate([stage_history(st) for st in rec["stages"]])


MEASURES = [
    "first",
    "after",
    "rate",
    "after_over_constant",
    "cycles",
    "wall_time_s",
    "direct_same_cycles",
]


def summary(ps: pd.DataFrame, keys: list[str], k: int) -> pd.DataFrame:
    carry = [f"carry_over_{j}" for j in range(2, k + 2)]
    carry += [f"{c}_over_constant" for c in carry]
    measures = MEASURES + [c for c in carry if c in ps.columns]
    summ = summarise(ps, keys, measures)
    g = ps.groupby(keys, sort=False)
    summ["best_constant"] = g["best_constant"].median().values
    for w in ("wins_vs_adaptive", "wins_vs_same_cycles"):
        summ[w] = [
            f"{int(v.dropna().sum())}/{len(v.dropna())}" if v.notna().any() else "" for _, v in g[w]
        ]
    return summ


def columns(k: int, mode: str, n: int) -> list[Column]:
    cols = [
        Column("first DTW", "first", "paper_first", paper_header="First", dtw=True, detail=True),
        Column(
            "DTW after (normal movement)", "after", "paper_after", paper_header="After", dtw=True
        ),
        Column("improvement rate, %", "rate", "paper_improvement_rate_pct", fmt=".1f"),
        Column("cycles", "cycles", fmt=".0f", detail=True),
    ]
    cols += [
        Column(f"carry-over DTW at stage {j}", f"carry_over_{j}", dtw=True, detail=True)
        for j in range(2, k + 2)
    ]
    if mode == "until":
        cols.append(
            Column("direct run of the same cycles", "direct_same_cycles", dtw=True, detail=True)
        )
        cols.append(
            Column(
                "progressive lower than a direct run of as many cycles",
                "wins_vs_same_cycles",
                spread=False,
                fmt="",
                detail=True,
            )
        )
    cols.append(
        Column(
            "progressive lower than adaptive",
            "wins_vs_adaptive",
            spread=False,
            fmt="",
            detail=True,
        )
    )
    cols.append(Column("best-constant DTW", "best_constant", spread=False, dtw=True, detail=True))
    cols.append(Column("wall time, s", "wall_time_s", detail=True))
    return cols


def rule(scale: TorontoScale) -> str:
    st = scale.stop
    return (
        f"stop when the best DTW improved by ≤ {100 * st.min_improvement:g} % over "
        f"{st.patience} cycles, at most {st.max_cycles} cycles a stage"
    )


def notes(mode: str, n: int, scale: TorontoScale) -> list[str]:
    out = [
        "Ours: the median across seeds and its IQR. First: after the first cycle (progressive: of "
        "stage 1, against path1); after: the final DTW against the normal movement; rate: "
        "(first − after) / first (Eq. 4).",
        "Carry-over DTW at stage j: the previous stage's elite on stage j's task before any "
        "cycle (docs/model.md §8).",
    ]
    if mode == "fixed":
        out.append(
            f"Adaptive: the direct run at cycle {n} (= the Table 12/16 representative "
            f"run); progressive: {n} cycles split over the stages."
        )
    else:
        out.append(
            f"Until no improvement: {rule(scale)} (the adaptive run: the same rule on "
            f"its single stage, at most {scale.direct_cycles} cycles)."
        )
    out.append(
        "Wall time: progressive, the sum of its stages; adaptive, the long direct run's time "
        "scaled to the cycles it is read at. Both on a shared machine: compare cycles."
    )
    out.append(
        "The paper's rows are joined by cluster number; on synthetic data the "
        "representatives differ."
    )
    return out


def inputs_table(ps: pd.DataFrame, scale: TorontoScale) -> Table:
    k = scale.stages_k
    sel = ps[ps["method"] == "progressive"] if not ps.empty else ps
    keys = ["task", "mode", "stage_input"]
    summ = summary(sel, keys, k) if not sel.empty else pd.DataFrame(columns=keys)
    cols = [
        Column("DTW after (to the normal movement)", "after", dtw=True),
        Column("after / best constant", "after_over_constant"),
        Column("cycles", "cycles", fmt=".0f"),
    ]
    for j in range(2, k + 2):
        cols.append(
            Column(
                f"carry-over at stage {j} / best constant",
                f"carry_over_{j}_over_constant",
                detail=True,
            )
        )
    cols += [
        Column("lower than adaptive", "wins_vs_adaptive", spread=False, fmt=""),
        Column("lower than same-cycles direct", "wins_vs_same_cycles", spread=False, fmt=""),
    ]
    return Table(
        "toronto_stage_inputs",
        "What later stages take as input (ours; the paper uses the "
        "previous stage's learned output)",
        keys,
        ["task", "budget", "stage input"],
        summ,
        sel,
        cols,
        (),
        points=N_POINTS,
        notes=[
            "previous_output: the previous stage's learned trajectory (the paper's); "
            "compensatory: the first input kept; previous_target: the previous stage's target.",
            "A carry-over near or above 1 × the best constant is no better than a flat line: "
            "little of the previous stage survives the switch.",
        ],
    )


def _pad(h: np.ndarray, n: int) -> np.ndarray:
    return np.concatenate([h, np.full(n - len(h), h[-1])]) if len(h) < n else h[:n]


def progressive_groups(data, scale: TorontoScale) -> list[tuple[str, str]]:
    """``(task, representative)`` in table order: the panel and bar order of the figures."""
    return [(t, rep) for t in progressive_tasks(data, scale) for _, rep in representatives(data, t)]


def progressive_curves(records, data, scale: TorontoScale, seeds, beside=None) -> CurveFigure:
    n = scale.adaptive_cycles
    panels = []
    for task, rep in progressive_groups(data, scale):
        d_h, f_h, u_h, bcs, totals = [], [], [], [], []
        for s in seeds:
            d = _rec(records, f"{task}.{rep}-direct", s)
            f = _rec(records, f"{task}.{rep}-progressive-{PAPER_INPUT}-fixed", s)
            u = _rec(records, f"{task}.{rep}-progressive-{PAPER_INPUT}-until", s)
            if d is None or f is None or u is None:
                continue
            d_h.append(stage_history(d["stages"][0]))
            f_h.append(_concat(f))
            fixed = f
            u_h.append(_concat(u))
            totals.append(len(u_h[-1]))
            bcs.append(d["stages"][0]["best_constant"])
        if not d_h:
            continue
        span = int(max(max(totals), n) * 1.1)
        bands = [
            band([h[:span] for h in d_h], "adaptive (one stage)", color="#1f77b4"),
            band(f_h, f"progressive, {n} cycles", color="#ff7f0e"),
            band(
                [_pad(h, span) for h in u_h],
                "progressive, until no improvement",
                color="#d62728",
            ),
        ]
        cuts = np.cumsum([st["cycles"] for st in fixed["stages"][:-1]])
        panels.append(
            Panel(
                f"{task} {rep}",
                bands,
                hlines=[(float(np.median(bcs)), "best-constant DTW")],
                vlines=[(float(c), "stage boundary (fixed budget)") for c in cuts]
                + [(float(np.median(totals)), "progressive until done ends (median)")],
            )
        )
    return CurveFigure(
        "toronto_progressive_curves",
        "Tables 22–25: learning curves, adaptive against progressive (median and IQR over seeds)",
        panels,
        ncols=3,
        caption="Progressive curves are against each stage's own target (path1, path2, normal), "
        "so they jump at stage boundaries; the adaptive curve is against the normal movement "
        "throughout. DTW per point, cm.",
        ylabel="best DTW per point, cm",
        table=beside,
        y_factor=100 / N_POINTS,
        panel_size=(4.1, 2.5),
    )


def progressive_bars(ps: pd.DataFrame, scale: TorontoScale, data, beside=None) -> BarFigure:
    sel = ps[ps["stage_input"].isin(["", PAPER_INPUT])] if not ps.empty else ps
    have = set(zip(sel["task"], sel["representative"])) if not sel.empty else set()
    groups = [f"{t} {r}" for t, r in progressive_groups(data, scale) if (t, r) in have]

    def series(method, mode, col, label, color):
        vals = []
        for g in groups:
            t, r = g.split(" ")
            v = sel[
                (sel["task"] == t)
                & (sel["representative"] == r)
                & (sel["method"] == method)
                & (sel["mode"] == mode)
            ][col].dropna()
            vals.append(np.quantile(v, [0.25, 0.5, 0.75]) if len(v) else [np.nan] * 3)
        v = np.array(vals, dtype=float).reshape(-1, 3)
        return BarSeries(label, v[:, 1], v[:, 0], v[:, 2], color=color)

    n = scale.adaptive_cycles
    return BarFigure(
        "toronto_progressive_bars",
        "Tables 22–25: final DTW against the normal movement",
        groups,
        [
            series("adaptive", "fixed", "after", f"adaptive, {n} cycles", "#1f77b4"),
            series("progressive", "fixed", "after", f"progressive, {n} cycles", "#ff7f0e"),
            series("adaptive", "until", "after", "adaptive, until done", "#aec7e8"),
            series("progressive", "until", "after", "progressive, until done", "#d62728"),
            series(
                "progressive",
                "until",
                "direct_same_cycles",
                "direct, as many cycles as progressive until done",
                "#7f7f7f",
            ),
        ],
        ylabel="best DTW per point, cm",
        caption="Median with IQR whiskers over seeds, as DTW per point (cm).",
        table=beside,
        y_factor=100 / N_POINTS,
    )
