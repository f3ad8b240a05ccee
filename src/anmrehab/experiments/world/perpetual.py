"""Perpetual learning, Table 3 (§4.1.1): each of the 15 movements learned from scratch.

One run per (movement, seed): the input is the seed's random movement [paper, Table 2:
"randomly changing movement trajectories"], the target the movement's preset trajectory. The
run lasts ``scale.perpetual_cycles`` (2,000) cycles and is read at ``scale.report_cycle``
(600): DTW, improvement rate (Eq. 4, from the first cycle's DTW) and R² of the learned
trajectory, and the DTW at the end. Beside them: the best-constant DTW of each target (docs/model.md
§9), the floor a flat line reaches, so that an improvement rate can be read for what it is.

These runs also serve Table 8 as its "without TL" side.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from anmrehab.experiments.curves import band
from anmrehab.experiments.framework.history import at_cycle, stage_history
from anmrehab.experiments.framework.records import record_of
from anmrehab.experiments.framework.result import ExperimentResult
from anmrehab.experiments.framework.spec import RunSpec, Stage
from anmrehab.experiments.paper import paper_frame
from anmrehab.experiments.scales import WorldScale
from anmrehab.experiments.statistics import rate, summarise
from anmrehab.experiments.verdicts import ranks_agree, verdict, within_spread
from anmrehab.experiments.world import movements as world
from anmrehab.report.document import plural
from anmrehab.report.figures import BarFigure, BarSeries, CurveFigure, Panel
from anmrehab.report.tables import Column, Table

__all__ = ["EXPERIMENT", "specs", "tables"]

EXPERIMENT = "perpetual"
MEASURES = [
    "dtw_first",
    "dtw_report",
    "rate_report",
    "r2_report",
    "r2_axes_report",
    "dtw_final",
    "rate_final",
    "r2_final",
    "report_over_constant",
]

DISCUSSION = [
    "The paper reports one run per movement; we report the median and IQR over seeds. Read "
    "the paper's value against our IQR: one run can land anywhere in it.",
    "Raw DTWs are not comparable: our arm (MuJoCo, adult proportions, docs/model.md §11) and units "
    "(metres) are not the paper's V-REP arm, whose units the paper does not state. Improvement "
    "rates, R² and the ratio to the best constant are comparable.",
    "Our input is one random movement per seed [paper: 'randomly changing movement "
    "trajectories']; the paper does not say how its random inputs were drawn.",
    "Movements whose fingertip path is short (shrug, swing, shrug + swing) have a small "
    "best-constant DTW. The other motors must stay still, which a group of firing neurons "
    "does only by chance; a silent group outputs its rest angle (silent='rest', chosen by "
    "measurement, docs/deviations.md), yet the learned path can stay near the flat line even "
    "when the improvement rate looks like the paper's.",
    "R²: the paper's very negative values (−3 to −17) are for the movements where one axis of "
    "the fingertip barely moves (shrug, swing, side-lift, shrug + swing, shrug + side-lift). An "
    "R² averaged over the x, y and z axes (scikit-learn's default for (N, 3) arrays) is "
    "dominated by such an axis: see 'R² per axis' for shrug + swing and swing, whose still axis "
    "moves a little here. An axis that is exactly still scores 0 by scikit-learn's convention. "
    "The R² over the flattened values (docs/model.md §9) has no such effect.",
]


def r2_per_axis(target, pred) -> float:
    """The mean over x, y, z of each axis's R², what ``sklearn.metrics.r2_score`` returns for
    (N, 3) arrays by default (``multioutput="uniform_average"``).

    An axis that does not move (its variance below 1e-12 of the largest axis's: round-off)
    scores 1 if matched exactly and 0 otherwise, as scikit-learn scores a constant axis. Shown
    beside the R² over the flattened values (docs/model.md §9) because an axis that barely moves
    makes this one very negative, as in the paper's Table 3.
    """
    t, p = np.asarray(target, float), np.asarray(pred, float)
    ss_res = ((t - p) ** 2).sum(axis=0)
    ss_tot = ((t - t.mean(axis=0)) ** 2).sum(axis=0)
    moves = ss_tot > 1e-12 * ss_tot.max()
    r2 = np.where(ss_res == 0, 1.0, 0.0)
    r2[moves] = 1.0 - ss_res[moves] / ss_tot[moves]
    return float(r2.mean())


def targets(scale: WorldScale) -> list[str]:
    allowed = scale.allowed()
    return [c for c in world.combos() if allowed is None or c in allowed]


def specs(scale: WorldScale, seeds: list[int]) -> list[RunSpec]:
    params = scale.params()
    snaps = tuple(sorted({scale.report_cycle, scale.perpetual_cycles}))
    return [
        RunSpec(
            EXPERIMENT,
            c,
            s,
            (Stage(world.RANDOM, c, scale.perpetual_cycles, snapshots=snaps, label=c),),
            params,
        )
        for c in targets(scale)
        for s in seeds
    ]


def per_seed(records: dict, scale: WorldScale, seeds: list[int]) -> pd.DataFrame:
    rows = []
    rc, fc = str(scale.report_cycle), str(scale.perpetual_cycles)
    for c in targets(scale):
        for s in seeds:
            rec = record_of(records, EXPERIMENT, c, s)
            if rec is None:
                continue
            st = rec["stages"][0]
            first, rep = st["first"], st["snapshots"][rc]["dtw"]
            final = st["final"]
            rows.append(
                {
                    "target": c,
                    "seed": s,
                    "dof": world.dof(c),
                    "best_constant": st["best_constant"],
                    "dtw_first": first,
                    "dtw_report": rep,
                    "rate_report": rate(first, rep),
                    "r2_report": st["snapshots"][rc]["r2"],
                    "r2_axes_report": r2_per_axis(world.points(c), st["snapshots"][rc]["output"]),
                    "dtw_final": final,
                    "rate_final": rate(first, final),
                    "r2_final": st["snapshots"][fc]["r2"],
                    "report_over_constant": rep / st["best_constant"],
                }
            )
    return pd.DataFrame(rows)


def tables(records: dict, scale: WorldScale, seeds: list[int]) -> ExperimentResult:
    ps = per_seed(records, scale, seeds)
    summ = summarise(ps, ["target"], MEASURES)
    const = ps.groupby("target", sort=False)["best_constant"].first()
    summ.insert(1, "dof", [world.dof(c) for c in summ["target"]])
    summ.insert(2, "best_constant", [const[c] for c in summ["target"]])
    summ = summ.merge(paper_frame("3"), on="target", how="left")
    summ.insert(1, "movement", [world.label(c) for c in summ["target"]])
    r, f = scale.report_cycle, scale.perpetual_cycles
    cols = [
        Column(
            f"DTW at cycle {r}",
            "dtw_report",
            "paper_dtw_600",
            paper_header="DTW at cycle 600",
            dtw=True,
            paper_detail=True,  # other units: the verdict compares rates and R²
        ),
        Column(
            f"improvement rate at {r}, %",
            "rate_report",
            "paper_improvement_rate_pct",
            fmt=".1f",
            paper_header="improvement rate at 600, %",
        ),
        Column(f"R² at {r}", "r2_report", "paper_r2", paper_header="R² at 600"),
        Column(f"R² per axis at {r}", "r2_axes_report"),
        Column("best-constant DTW", "best_constant", spread=False, dtw=True),
        Column("DTW at cycle 1", "dtw_first", dtw=True, detail=True),
        Column(f"DTW at cycle {f}", "dtw_final", dtw=True, detail=True),
        Column(f"improvement rate at {f}, %", "rate_final", fmt=".1f", detail=True),
        Column(f"R² at {f}", "r2_final", detail=True),
    ]
    t3 = Table(
        id="table3",
        title=f"Table 3: perpetual learning, DTW at cycle {r}, improvement rate "
        f"and R² (runs continue to cycle {f})",
        keys=["movement"],
        key_headers=["movement"],
        summary=summ,
        per_seed=ps,
        columns=cols,
        paper_tables=("3",),
        notes=[
            "Ours: the median across seeds and its IQR; the paper: its single run.",
            "Improvement rate (Eq. 4) from the DTW after the first cycle (v1) to the DTW at "
            f"cycle {r} (v2).",
            "Best-constant DTW: Σ |target − per-axis median|, the DTW of the best flat line. "
            "A learned trajectory worth the name is well below it (× b.c. in each DTW cell).",
            "DTW units differ: ours sum the fingertip's x, y and z distances along the path "
            "(Eq. 3), in metres (cm/pt: per point); the paper's V-REP units are not stated. "
            "Compare rates, R² and the ratio to the best constant, not raw DTWs.",
            "R²: over the flattened (x, y, z) values (docs/model.md §9). 'R² per axis': the mean "
            "of the three axes' R², what scikit-learn's r2_score gives for (N, 3) arrays; an axis "
            "that barely moves makes it very negative.",
        ],
        findings=_findings(summ, r),
        constant="best_constant",
        points=world.N_POINTS,
        verdict=verdict(
            f"improvement rate (Eq. 4) and R² at cycle {r}",
            within_spread(
                summ,
                "rate_report",
                "paper_improvement_rate_pct",
                len(seeds),
                "improvement rate",
                "movements",
            ),
            ranks_agree(summ, "r2_axes_report", "paper_r2", "R² (per axis)"),
        ),
        standing=_standing(summ, r),
    )
    return ExperimentResult(
        discussion=DISCUSSION,
        name=EXPERIMENT,
        title="Perpetual learning (Table 3)",
        description=(
            f"Each of the {len(summ)} movements is learned from scratch, with the seed's "
            f"random movement as input, for {f} cycles, and read at cycle {r} "
            f"({plural(len(seeds), 'seed')})."
        ),
        tables=[t3],
        figures=[_curves(records, scale, seeds, summ), _rate_bars(summ, r)],
    )


def _findings(summ: pd.DataFrame, r: int) -> list[str]:
    out = []
    if summ.empty:
        return out
    ours, paper = summ["rate_report"], summ["paper_improvement_rate_pct"]
    ratio = summ["report_over_constant"]
    out.append(
        f"Over the {len(summ)} movements, the median improvement rate at cycle {r} is "
        f"{np.nanmedian(ours):.1f} % for us and {np.nanmedian(paper):.1f} % in the paper."
    )
    out.append(
        f"At cycle {r} our DTW is a median {np.nanmedian(ratio):.2f} times the best "
        f"constant's ({ratio.min():.2f} to {ratio.max():.2f} across movements), or "
        f"{np.nanmedian(summ['dtw_report']) * 100 / world.N_POINTS:.1f} cm a point."
    )
    out.append(
        f"Our R² over the flattened values has a median of {np.nanmedian(summ['r2_report']):.2f} "
        f"(lowest {summ['r2_report'].min():.2f}); per axis, as scikit-learn averages it, "
        f"{np.nanmedian(summ['r2_axes_report']):.2f} (lowest "
        f"{summ['r2_axes_report'].min():.2f}); the paper's median is "
        f"{np.nanmedian(summ['paper_r2']):.2f} (lowest {summ['paper_r2'].min():.2f})."
    )
    return out


def _standing(summ: pd.DataFrame, r: int) -> list[str]:
    if summ.empty:
        return []
    ratio = summ["report_over_constant"]
    below = int((ratio < 1).sum())
    return [
        f"at cycle {r} the ANM's path is closer to its target than the best flat line "
        f"in {below} of {len(summ)} movements (median DTW {np.nanmedian(ratio):.2f}× the "
        f"best constant's)."
    ]


def _curves(records: dict, scale: WorldScale, seeds: list[int], summ: pd.DataFrame) -> CurveFigure:
    panels = []
    for c, bc in zip(summ["target"], summ["best_constant"], strict=True):
        hs = [
            stage_history(rec["stages"][0])
            for s in seeds
            if (rec := record_of(records, EXPERIMENT, c, s)) is not None
        ]
        panels.append(
            Panel(
                world.label(c),
                [band(hs, "ANM best DTW (median, IQR)")],
                hlines=[(bc, "best-constant DTW")],
                vlines=[(scale.report_cycle, f"cycle {scale.report_cycle}")],
            )
        )
    return CurveFigure(
        id="table3_curves",
        title=f"Table 3, perpetual learning: best DTW per cycle "
        f"(median and IQR over {plural(len(seeds), 'seed')})",
        panels=panels,
        ncols=4,
        sharey=False,
        caption="Learning curves of the perpetual runs, as DTW per point (the DTW over the "
        f"{world.N_POINTS} points, in cm); dashed: the best-constant DTW of the target; dotted: "
        "the report cycle.",
        ylabel="best DTW per point, cm",
        table="table3",
        y_factor=100 / world.N_POINTS,
    )


def _rate_bars(summ: pd.DataFrame, r: int) -> BarFigure:
    return BarFigure(
        id="table3_rates",
        title=f"Table 3: improvement rate at cycle {r}, ours against the paper's",
        groups=[world.label(c) for c in summ["target"]],
        series=[
            BarSeries(
                "ours (median, IQR)",
                summ["rate_report"].to_numpy(),
                summ["rate_report_q25"].to_numpy(),
                summ["rate_report_q75"].to_numpy(),
            ),
            BarSeries(
                "paper (single run)",
                summ["paper_improvement_rate_pct"].to_numpy(),
                summ["paper_improvement_rate_pct"].to_numpy(),
                summ["paper_improvement_rate_pct"].to_numpy(),
            ),
        ],
        ylabel="improvement rate, %",
        caption="Improvement rate (Eq. 4) from the first cycle to the report cycle; ours: "
        "median with IQR whiskers over seeds.",
        table="table3",
    )


def at(records: dict, target: str, seed: int, cycle: int) -> float:
    """Best DTW of the perpetual run of ``target`` after ``cycle`` cycles (NaN if missing)."""
    rec = record_of(records, EXPERIMENT, target, seed)
    return float("nan") if rec is None else at_cycle(rec["stages"][0], cycle)
