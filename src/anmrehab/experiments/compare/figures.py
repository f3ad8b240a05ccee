"""The comparison's figures: best DTW against fitness evaluations (pooled and per task), and
bars of DTW / best constant per learner."""

from __future__ import annotations

import numpy as np
import pandas as pd

from anmrehab.experiments.compare.context import points
from anmrehab.experiments.compare.learners import COLORS, LABELS, LEARNERS
from anmrehab.experiments.compare.legs import leg_history
from anmrehab.experiments.framework.plan import RunPlan
from anmrehab.experiments.framework.records import record_of
from anmrehab.experiments.statistics import spread
from anmrehab.experiments.world import movements as world
from anmrehab.report.figures import Band, BarFigure, BarSeries, CurveFigure, Panel

__all__ = ["learner_bars", "world_curves"]


def _curve_band(legs: list[dict], label: str, color: str | None, scale: float = 1.0, n=240):
    h = np.vstack([leg_history(x) / scale for x in legs])
    x = np.unique(np.linspace(1, h.shape[1], min(n, h.shape[1])).astype(int))
    q25, med, q75 = np.quantile(h[:, x - 1], [0.25, 0.5, 0.75], axis=0)
    return Band(label, x, med, q25, q75, color=color)


def world_curves(p: RunPlan, records: dict, wf: pd.DataFrame) -> list[CurveFigure]:
    exp = "world" if p.context.suite == "world" else "direct"
    tasks = list(dict.fromkeys(wf.task))
    panels, pooled = [], {n: [] for n in LEARNERS}
    for t in tasks:
        bands, bc = [], float(wf[wf.task == t]["best_constant"].median())
        for n in LEARNERS:
            legs = [
                r["stages"][0]
                for s in p.seeds
                if (r := record_of(records, exp, f"{n}/{t}", s)) is not None
            ]
            if legs:
                bands.append(_curve_band(legs, LABELS[n], COLORS[n]))
                pooled[n] += [dict(x, _bc=x["best_constant"]) for x in legs]
        ik = wf[(wf.task == t) & (wf.learner == "ik")]["final"]
        hl = [(bc, "best-constant DTW")]
        if not ik.empty and ik.median() > 1e-3 * bc:
            hl.append((float(ik.median()), "inverse kinematics"))
        title = world.label(t) if p.context.suite == "world" else t
        panels.append(Panel(title, bands, hlines=hl))
    pooled_bands = []
    for n, legs in pooled.items():
        if legs:
            h = np.vstack([leg_history(x) / x["_bc"] for x in legs])
            x = np.unique(np.linspace(1, h.shape[1], min(240, h.shape[1])).astype(int))
            q25, med, q75 = np.quantile(h[:, x - 1], [0.25, 0.5, 0.75], axis=0)
            pooled_bands.append(Band(LABELS[n], x, med, q25, q75, color=COLORS[n]))
    return [
        CurveFigure(
            f"compare_{p.context.suite}_pooled",
            "Best DTW / best-constant DTW against fitness evaluations, all tasks pooled",
            [Panel("all tasks and seeds", pooled_bands, hlines=[(1.0, "best constant")])],
            ncols=1,
            xlabel="fitness evaluations",
            ylabel="best DTW / best constant",
            panel_size=(6.4, 3.8),
            caption="Median and inter-quartile band over every (task, seed).",
            table=f"compare_{p.context.suite}_summary",
        ),
        CurveFigure(
            f"compare_{p.context.suite}_curves",
            "Best DTW against fitness evaluations, per task (median and IQR over seeds)",
            panels,
            ncols=4,
            xlabel="fitness evaluations",
            ylabel="best DTW per point, cm",
            caption="Dashed: the best-constant DTW (and the inverse-kinematics floor where it "
            "is above zero). DTW per point, cm.",
            table=f"compare_{p.context.suite}_tasks",
            y_factor=100 / points(p.context.suite),
        ),
    ]


def learner_bars(fig_id, title, frame, cols, labels, colors, table=None) -> BarFigure:
    series = []
    for c, lab, col in zip(cols, labels, colors, strict=True):
        med, lo, hi = [], [], []
        for n in LEARNERS:
            s = spread(frame[frame.learner == n][c].tolist())
            med.append(s["median"])
            lo.append(s["q25"])
            hi.append(s["q75"])
        series.append(BarSeries(lab, np.array(med), np.array(lo), np.array(hi), color=col))
    return BarFigure(
        fig_id,
        title,
        [LABELS[n] for n in LEARNERS],
        series,
        ylabel="DTW / best constant",
        markers=[(np.ones(len(LEARNERS)), "best constant")],
        caption="Median with IQR whiskers over (task, seed).",
        table=table,
    )
