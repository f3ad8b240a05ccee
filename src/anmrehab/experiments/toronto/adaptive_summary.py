"""The extra tables and figures of Tables 12–19: the headline numbers per movement and arm,
the comparison of the learner's bounds, the learning curves and the improvement-rate bars."""

from __future__ import annotations

import numpy as np
import pandas as pd

from anmrehab.data.trsp import N_POINTS
from anmrehab.experiments.curves import band
from anmrehab.experiments.framework.history import stage_history
from anmrehab.experiments.framework.records import record_of
from anmrehab.experiments.paper import paper_frame
from anmrehab.experiments.statistics import summarise
from anmrehab.experiments.toronto.data import TorontoData
from anmrehab.experiments.toronto.runs import ADAPTIVE, ADAPTIVE_TABLES, rep_key, win_counts
from anmrehab.experiments.transfer_effect import transfer_wins
from anmrehab.report.figures import BarFigure, BarSeries, CurveFigure, Panel
from anmrehab.report.tables import Column, Table

__all__ = ["adaptive_bars", "adaptive_curves", "bounds_table", "summary_table"]


def _paper_medians() -> pd.DataFrame:
    rows = []
    for task, (t_rep, t_mem) in ADAPTIVE_TABLES.items():
        rows.append({
            "task": task,
            "paper_rate": float(paper_frame(t_rep)["paper_improvement_rate_pct"].median()),
            "paper_rate_1": float(paper_frame(t_mem)["paper_improvement_rate_1_pct"].median()),
        })  # fmt: skip
    return pd.DataFrame(rows)


def summary_table(reps: pd.DataFrame, mems: pd.DataFrame, n: int) -> Table:
    """One row per movement and arm: the headline numbers of Tables 12–19."""
    if reps.empty:
        summ = pd.DataFrame(columns=["task"])
    else:
        summ = summarise(reps, ["task"], ["rate", "after_over_constant"])
        if not mems.empty:
            ms = summarise(mems.assign(carry_over_over_constant=mems["carry_over"]
                                       / mems["best_constant"]), ["task"],
                           ["rate_1", "rate_n", "carry_over_over_constant",
                            "with_n_over_constant"])  # fmt: skip
            ms = ms.drop(columns=["n_seeds"])
            win_counts(mems, ["task"], ["wins_1", "wins_n", "wins_total"], ms)
            summ = summ.merge(ms, on="task", how="left")
    summ = summ.merge(_paper_medians(), on="task", how="outer") if not summ.empty else summ
    per = pd.concat([reps.assign(row="representative"), mems.assign(row="member")],
                    ignore_index=True) if not reps.empty else reps  # fmt: skip
    return Table(
        "toronto_adaptive_summary",
        f"Tables 12–19 at a glance ({n} cycles a run)",
        ["task"],
        ["task"],
        summ,
        per,
        [
            Column(
                "representatives' rate, %",
                "rate",
                "paper_rate",
                fmt=".1f",
                paper_header="median rate, %",
            ),
            Column("representatives' after / best constant", "after_over_constant"),
            Column(
                "members: rate at cycle 1 (TL vs no TL), %",
                "rate_1",
                "paper_rate_1",
                fmt=".1f",
                paper_header="median TL rate, %",
            ),
            Column(f"members: rate at cycle {n}, %", "rate_n", fmt=".1f", detail=True),
            Column("carry-over / best constant", "carry_over_over_constant", detail=True),
            Column(f"with TL after {n} / best constant", "with_n_over_constant"),
            Column("TL wins at 1", "wins_1", spread=False, fmt="", detail=True),
            Column(f"TL wins at {n}", "wins_n", spread=False, fmt="", detail=True),
            Column(f"TL wins against {2 * n} from scratch", "wins_total", spread=False, fmt=""),
        ],
        ("12", "13", "14", "15", "16", "17", "18", "19"),
        notes=[
            "Ours: medians and IQRs over representatives (or members) and seeds; the "
            "paper's: the median of its rows of that table.",
            "Rate at cycle 1 compares the first-cycle DTW with TL against from scratch, as "
            "the paper's Tables 13, 15, 17 and 19 do (Eq. 4).",
        ],
        findings=_summary_findings(mems, n),
    )


def _summary_findings(mems: pd.DataFrame, n: int) -> list[str]:
    if mems.empty:
        return []
    return [
        transfer_wins(mems, n, 2 * n, "(member, seed) pairs", "Over all four movements and arms, ")
    ]


def bounds_table(reps: pd.DataFrame, data: TorontoData, n: int) -> Table:
    if reps.empty:
        summ = pd.DataFrame(columns=["task"])
    else:
        summ = summarise(
            reps,
            ["task"],
            [
                "after",
                "after_over_constant",
                "after_dataset_bounds",
                "dataset_bounds_over_constant",
            ],
        )
        win_counts(reps, ["task"], ["task_bounds_wins"], summ)
    k = len(reps)
    wins = int(reps["task_bounds_wins"].sum()) if k else 0
    return Table(
        "toronto_bounds",
        f"The learner's bounds: the representatives after {n} cycles with the "
        f"bounds of their movement and arm, and with the whole dataset's",
        ["task"],
        ["task"],
        summ,
        reps,
        [
            Column("DTW, movement-and-arm bounds", "after", dtw=True),
            Column("… / best constant", "after_over_constant"),
            Column("DTW, whole-dataset bounds", "after_dataset_bounds", dtw=True),
            Column("… / best constant", "dataset_bounds_over_constant"),
            Column("movement-and-arm bounds lower", "task_bounds_wins", spread=False, fmt=""),
        ],
        (),
        notes=[
            "Same seeds and generator streams, so each pair differs only in the bounds. The "
            "whole dataset's bounds span both arms, so one movement uses about half of each "
            "axis's output levels (docs/model.md §5: Δ_max = 24 levels per axis).",
            f"Reproductions use `{data.bounds_scope}` bounds.",
        ],
        points=N_POINTS,
        findings=[
            f"The movement-and-arm bounds give the lower DTW in {wins} of {k} "
            f"(representative, seed) pairs."
        ]
        if k
        else [],
    )


def adaptive_curves(records, data, scale, seeds) -> CurveFigure:
    n = scale.adaptive_cycles
    panels = []
    for task, td in data.tasks.items():
        rep_h, with_h, without_h, bcs = [], [], [], []
        for c, (rep, _members) in td.members().items():
            for s in seeds:
                rec = record_of(records, ADAPTIVE, rep_key(task, c, rep), s)
                if rec is None:
                    continue
                rep_h.append(stage_history(rec["stages"][0]))
                bcs.append(rec["stages"][0]["best_constant"])
                for br in rec["stages"][1:]:
                    scr = record_of(records, ADAPTIVE, f"{task}.{br['label']}-scratch", s)
                    if scr is not None:
                        with_h.append(stage_history(br))
                        without_h.append(stage_history(scr["stages"][0]))
        bands = []
        if rep_h:
            bands.append(band(rep_h, "representatives (from scratch)", color="#2ca02c"))
        if with_h:
            bands.append(band(with_h, "members with TL", color="#d62728"))
            bands.append(band(without_h, "members without TL (from scratch)", color="#1f77b4"))
        if bands:
            panels.append(
                Panel(
                    task,
                    bands,
                    hlines=[(float(np.median(bcs)), "best-constant DTW (median)")],
                    vlines=[(n, f"cycle {n}")],
                )
            )
    return CurveFigure(
        "toronto_adaptive_curves",
        "Tables 12–19: learning curves (median and IQR over participants and seeds)",
        panels,
        ncols=4,
        caption=f"Members from scratch are shown to cycle {2 * n} (as long as "
        "representative and member together). DTW per point, cm.",
        ylabel="best DTW per point, cm",
        table="toronto_adaptive_summary",
        y_factor=100 / N_POINTS,
    )


def adaptive_bars(reps: pd.DataFrame, mems: pd.DataFrame) -> BarFigure:
    groups = list(ADAPTIVE_TABLES)

    def med(frame, col, task, q):
        v = frame.loc[frame["task"] == task, col].dropna() if not frame.empty else []
        return float(np.quantile(v, q)) if len(v) else np.nan

    def series(frame, col, label, color):
        return BarSeries(
            label,
            np.array([med(frame, col, t, 0.5) for t in groups]),
            np.array([med(frame, col, t, 0.25) for t in groups]),
            np.array([med(frame, col, t, 0.75) for t in groups]),
            color=color,
        )

    def paper(table_of, col):
        vals = []
        for t in groups:
            pf = paper_frame(ADAPTIVE_TABLES[t][table_of])
            vals.append(float(pf[col].median()))
        return np.array(vals)

    p_rep, p_mem = paper(0, "paper_improvement_rate_pct"), paper(1, "paper_improvement_rate_1_pct")
    return BarFigure(
        "toronto_adaptive_rates",
        "Tables 12–19: improvement rates, ours and the paper's",
        groups,
        [
            series(reps, "rate", "representatives' rate (ours)", "#2ca02c"),
            BarSeries("representatives' rate (paper)", p_rep, p_rep, p_rep, color="#98df8a"),
            series(mems, "rate_1", "TL vs no TL at cycle 1 (ours)", "#d62728"),
            BarSeries("TL vs no TL at cycle 1 (paper)", p_mem, p_mem, p_mem, color="#ff9896"),
        ],
        ylabel="improvement rate, %",
        caption="Ours: median and IQR over participants and seeds; the paper's: median of its "
        "rows.",
        table="toronto_adaptive_summary",
    )
