"""Adaptive learning in rehabilitation, Tables 12–19 (paper §4.2.1; SPEC §4 Toronto).

Per movement and arm, the healthy participants are clustered (Fig. 12,
:func:`anmrehab.rehab.clustering.cluster_movement`) and:

- each cluster's **representative** learns from scratch: the input is its LnFwr compensatory
  central trajectory, the target its central normal one (Cartesian decoder, Eq. 2), for
  ``scale.adaptive_cycles`` cycles (Tables 12, 14, 16, 18);
- every **other member** learns its own compensatory → normal task twice: from the
  representative's end state (with TL) and from scratch (without TL) (Tables 13, 15, 17, 19).

One run per (cluster, seed) holds the representative's stage and one branch per member. The
from-scratch run of a member lasts twice as long, so it also gives a run of as many cycles as
the representative and the member together (SPEC §1.4). Beside the paper's columns (the
first-cycle DTW without and with TL and the rate between them) we show the carry-over DTW, the
DTW after ``N`` cycles with and without TL, against ``2N`` from scratch, the best-constant DTW,
and in how many seeds TL wins.

A small extra table compares the learner's bounds: the representatives' runs again, with the
whole dataset's bounds instead of the movement and arm's
(:func:`anmrehab.rehab.plan.learner_bounds`).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from anmrehab.experiments.common import (
    ExperimentResult,
    band,
    paper_frame,
    rate,
    summarise,
    transfer_columns,
)
from anmrehab.experiments.runs import at_cycle, stage_history
from anmrehab.experiments.toronto import TorontoData, TorontoScale, TStage, make_spec
from anmrehab.metrics import dtw
from anmrehab.report.figures import BarFigure, BarSeries, CurveFigure, Panel
from anmrehab.report.tables import Column, Table

__all__ = ["EXPERIMENT", "PAPER_TABLES", "specs", "tables"]

EXPERIMENT = "toronto_adaptive"
#: (representatives' table, members' table) per task.
PAPER_TABLES = {
    "Fwr_Bck_L": ("12", "13"),
    "Fwr_Bck_R": ("14", "15"),
    "Sd2Sd_Bck_L": ("16", "17"),
    "Sd2Sd_Bck_R": ("18", "19"),
}
REP_MEASURES = [
    "first",
    "after",
    "rate",
    "after_over_constant",
    "after_dataset_bounds",
    "dataset_bounds_over_constant",
]
MEMBER_MEASURES = [
    "without_1",
    "carry_over",
    "with_1",
    "rate_1",
    "without_n",
    "with_n",
    "rate_n",
    "scratch_total",
    "rate_total",
    "with_n_over_constant",
]


def comp(s: str) -> str:
    return f"{s}:compensatory"


def norm(s: str) -> str:
    return f"{s}:normal"


def stream(task: str, subject: str) -> str:
    """The RNG stream of every run of ``subject`` on ``task`` (shared: paired comparisons)."""
    return f"toronto/{task}/{subject}"


def rep_key(task: str, cluster: int, rep: str) -> str:
    return f"{task}.c{cluster}-{rep}"


def specs(data: TorontoData, scale: TorontoScale, seeds: list[int]) -> list:
    n, params = scale.adaptive_cycles, scale.params()
    out = []
    for task, td in data.tasks.items():
        for c, (rep, members) in td.members().items():
            traj = {comp(rep): td.compensatory[rep], norm(rep): td.normal[rep]}
            stages = [TStage(comp(rep), norm(rep), n, label=rep)]
            for m in members:
                traj[comp(m)], traj[norm(m)] = td.compensatory[m], td.normal[m]
                stages.append(TStage(comp(m), norm(m), n, after=0, label=m))
            rep_traj = {comp(rep): td.compensatory[rep], norm(rep): td.normal[rep]}
            for s in seeds:
                out.append(
                    make_spec(
                        EXPERIMENT,
                        rep_key(task, c, rep),
                        s,
                        params,
                        td.bounds,
                        traj,
                        stages=stages,
                        stream=stream(task, rep),
                    )
                )
                out.append(
                    make_spec(
                        EXPERIMENT,
                        f"{task}.{rep}-dataset-bounds",
                        s,
                        params,
                        td.dataset_bounds,
                        rep_traj,
                        stages=[TStage(comp(rep), norm(rep), n, label=rep)],
                        stream=stream(task, rep),
                    )
                )
                for m in members:
                    out.append(
                        make_spec(
                            EXPERIMENT,
                            f"{task}.{m}-scratch",
                            s,
                            params,
                            td.bounds,
                            {comp(m): td.compensatory[m], norm(m): td.normal[m]},
                            stages=[TStage(comp(m), norm(m), 2 * n, label=m)],
                            stream=stream(task, m),
                        )
                    )
    return out


def _rec(records, key, seed):
    return records.get(f"{EXPERIMENT}/{key}.s{seed}")


def per_seed(records: dict, data: TorontoData, scale: TorontoScale, seeds: list[int]):
    n = scale.adaptive_cycles
    reps, mems = [], []
    for task, td in data.tasks.items():
        for c, (rep, members) in td.members().items():
            for s in seeds:
                rec = _rec(records, rep_key(task, c, rep), s)
                if rec is None:
                    continue
                st = rec["stages"][0]
                bc = st["best_constant"]
                alt = _rec(records, f"{task}.{rep}-dataset-bounds", s)
                alt_final = alt["stages"][0]["final"] if alt else np.nan
                reps.append(
                    {
                        "task": task,
                        "cluster": c,
                        "representative": rep,
                        "seed": s,
                        "first": st["first"],
                        "after": st["final"],
                        "rate": rate(st["first"], st["final"]),
                        "best_constant": bc,
                        "after_over_constant": st["final"] / bc,
                        "after_dataset_bounds": alt_final,
                        "dataset_bounds_over_constant": alt_final / bc,
                        "task_bounds_wins": bool(st["final"] < alt_final),
                        "n_members": len(members),
                    }
                )
                for br in rec["stages"][1:]:
                    m = br["label"]
                    scr = _rec(records, f"{task}.{m}-scratch", s)
                    sst = scr["stages"][0] if scr else None
                    w1 = at_cycle(sst, 1) if sst else np.nan
                    wn = at_cycle(sst, n) if sst else np.nan
                    wt = at_cycle(sst, 2 * n) if sst else np.nan
                    mems.append(
                        {
                            "task": task,
                            "cluster": c,
                            "representative": rep,
                            "subject": m,
                            "seed": s,
                            **transfer_columns(w1, wn, wt, br),
                            "best_constant": br["best_constant"],
                            "with_n_over_constant": br["final"] / br["best_constant"],
                            "target_distance": float(dtw(td.normal[rep], td.normal[m])),
                        }
                    )
    return pd.DataFrame(reps), pd.DataFrame(mems)


def _wins(frame: pd.DataFrame, keys: list[str], cols: list[str], summ: pd.DataFrame):
    g = frame.groupby(keys, sort=False)
    for w in cols:
        summ[w] = [f"{int(v.sum())}/{len(v)}" for _, v in g[w]]


def keys_as_text(frame: pd.DataFrame, cols: list[str]) -> pd.DataFrame:
    """Key columns as text ('' where missing), so an outer join's NaN does not turn a cluster
    number into '1.0'."""
    for c in cols:
        if c in frame.columns:
            frame[c] = [
                ""
                if v is None or (isinstance(v, float) and np.isnan(v))
                else str(int(v))
                if isinstance(v, float | np.floating | np.integer)
                else str(v)
                for v in frame[c]
            ]
    return frame


def _paper(table: str, on: str) -> pd.DataFrame:
    pf = paper_frame(table)
    return pf.rename(
        columns={
            k: f"paper_{k}"
            for k in ("cluster", "representative", "subject")
            if k in pf.columns and k != on
        }
    )


def tables(
    records: dict, data: TorontoData, scale: TorontoScale, seeds: list[int]
) -> ExperimentResult:
    n = scale.adaptive_cycles
    reps, mems = per_seed(records, data, scale, seeds)
    out_tables, rep_rows, mem_rows = [], [], []
    for task, (t_rep, t_mem) in PAPER_TABLES.items():
        if task not in data.tasks:
            continue
        td = data.tasks[task]
        r = reps[reps["task"] == task] if not reps.empty else reps
        summ = (
            summarise(r, ["cluster", "representative"], REP_MEASURES)
            if not r.empty
            else pd.DataFrame(columns=["cluster", "representative"])
        )
        if not summ.empty:
            g = r.groupby(["cluster", "representative"], sort=False)
            summ["best_constant"] = g["best_constant"].first().values
            summ["members"] = g["n_members"].first().values
            _wins(r, ["cluster", "representative"], ["task_bounds_wins"], summ)
        summ = summ.merge(_paper(t_rep, "cluster"), on="cluster", how="outer")
        summ = keys_as_text(summ, ["cluster", "representative", "paper_representative"])
        rep_rows.append(summ.assign(task=task))
        out_tables.append(
            Table(
                f"table{t_rep}",
                f"Table {t_rep}: {td.movement} with the {_arm(td.side)} arm "
                f"({task}), the representatives learning from scratch ({n} cycles)",
                ["cluster", "representative", "paper_representative"],
                ["cluster", "representative (ours)", "representative (paper)"],
                summ,
                r,
                [
                    Column("first DTW", "first", "paper_first", paper_header="First"),
                    Column(f"DTW after {n} cycles", "after", "paper_after", paper_header="After"),
                    Column("improvement rate, %", "rate", "paper_improvement_rate_pct", fmt=".1f"),
                    Column("best-constant DTW", "best_constant", spread=False),
                    Column("after / best constant", "after_over_constant"),
                    Column("other members", "members", spread=False, fmt=".0f"),
                ],
                (t_rep,),
                notes=_rep_notes(td, n),
            )
        )
        mm = mems[mems["task"] == task] if not mems.empty else mems
        msumm = (
            summarise(mm, ["cluster", "representative", "subject"], MEMBER_MEASURES)
            if not mm.empty
            else pd.DataFrame(columns=["cluster", "representative", "subject"])
        )
        if not msumm.empty:
            g = mm.groupby(["cluster", "representative", "subject"], sort=False)
            msumm["best_constant"] = g["best_constant"].first().values
            msumm["target_distance"] = g["target_distance"].first().values
            _wins(
                mm,
                ["cluster", "representative", "subject"],
                ["wins_1", "wins_n", "wins_total"],
                msumm,
            )
        msumm = msumm.merge(_paper(t_mem, "subject"), on="subject", how="outer")
        msumm = keys_as_text(
            msumm, ["cluster", "representative", "subject", "paper_cluster", "paper_representative"]
        )
        mem_rows.append(msumm.assign(task=task))
        out_tables.append(
            Table(
                f"table{t_mem}",
                f"Table {t_mem}: {task}, the other members with and without "
                f"transfer learning (TL) from their representative",
                ["cluster", "representative", "subject", "paper_cluster", "paper_representative"],
                ["cluster", "from (ours)", "member", "paper cluster", "from (paper)"],
                msumm,
                mm,
                [
                    Column(
                        "without TL, cycle 1",
                        "without_1",
                        "paper_without_tl_1",
                        paper_header="Without TL",
                    ),
                    Column("carry-over DTW", "carry_over"),
                    Column("with TL, cycle 1", "with_1", "paper_with_tl_1", paper_header="With TL"),
                    Column(
                        "rate at cycle 1, %",
                        "rate_1",
                        "paper_improvement_rate_1_pct",
                        fmt=".1f",
                        paper_header="Improvement Rate, %",
                    ),
                    Column(f"without TL, cycle {n}", "without_n"),
                    Column(f"with TL, cycle {n}", "with_n"),
                    Column(f"rate at cycle {n}, %", "rate_n", fmt=".1f"),
                    Column(f"from scratch, cycle {2 * n}", "scratch_total"),
                    Column("best-constant DTW", "best_constant", spread=False),
                    Column("DTW(rep's target, member's)", "target_distance", spread=False),
                    Column("TL wins at 1", "wins_1", spread=False, fmt=""),
                    Column(f"TL wins at {n}", "wins_n", spread=False, fmt=""),
                    Column(f"TL wins against {2 * n}", "wins_total", spread=False, fmt=""),
                ],
                (t_mem,),
                notes=_member_notes(n),
                findings=_member_findings(mm, msumm, n),
            )
        )
    out_tables.insert(0, _summary_table(reps, mems, n))
    out_tables.append(_bounds_table(reps, data, n))
    return ExperimentResult(
        name=EXPERIMENT,
        title="Adaptive learning in rehabilitation (Tables 12–19)",
        description=(
            f"Per movement and arm, the healthy participants' normal movements are clustered "
            f"(Fig. 12); each cluster's representative learns its LnFwr compensatory → normal "
            f"movement from scratch for {n} cycles, and each other member learns its own with "
            f"and without the representative's state. {len(seeds)} seeds; bounds: "
            f"`{data.bounds_scope}`."
        ),
        tables=out_tables,
        figures=[_curves(records, data, scale, seeds, mems), _bars(reps, mems)],
        discussion=DISCUSSION,
    )


DISCUSSION = [
    "Clusters and representatives are ours (silhouette over average linkage, medoids); on "
    "synthetic data they follow the generator's styles, so the paper's cluster k and ours share "
    "only a number. Members are matched to the paper's by subject, with the paper's cluster.",
    "The paper gives no cycle count for Tables 12–19; we use the scale's adaptive cycles for "
    "every run, and read 'Without TL / With TL' as the first-cycle DTWs (see paper_values.json).",
    "With TL, the member starts from the representative's elite, whose output is the "
    "representative's learned movement, and the member's input is another compensatory "
    "trajectory, so the spike trains are recomputed: the carry-over DTW shows how much of the "
    "learned movement survives the new input (the ANM's input is a time code, SPEC §1.4).",
]


def _arm(side: str) -> str:
    return "left" if side == "L" else "right"


def _rep_notes(td, n: int) -> list[str]:
    ex = f" Without an LnFwr trial, left out: {', '.join(td.excluded)}." if td.excluded else ""
    return [
        "Ours: median [q25–q75] across seeds. Rate: (first − after) / first × 100 (Eq. 4), "
        "per seed, then the median.",
        f"First: the DTW after the first cycle from scratch; after: after {n} cycles. DTWs "
        "are metres summed over x, y, z (Eq. 3); the paper's units differ, so compare rates.",
        "After / best constant below 1 means the ANM beats the best flat line (SPEC §1.4)." + ex,
    ]


def _member_notes(n: int) -> list[str]:
    return [
        "Without TL: from scratch; with TL: from the representative's state after its "
        f"{n} cycles. Carry-over DTW: the transferred elite on the member's task before any "
        "cycle.",
        f"From scratch, cycle {2 * n}: a run as long as the representative's and the member's "
        "together; 'TL wins' counts the seeds where the transferred run is lower.",
        "The paper's rows are joined by subject; its cluster and representative may differ "
        "from ours.",
    ]


def _member_findings(mm: pd.DataFrame, summ: pd.DataFrame, n: int) -> list[str]:
    if mm.empty:
        return []
    k = len(mm)
    out = [
        f"TL is lower at cycle 1 in {int(mm['wins_1'].sum())}/{k} (member, seed) pairs, at "
        f"cycle {n} in {int(mm['wins_n'].sum())}/{k}, and against {2 * n} cycles from "
        f"scratch in {int(mm['wins_total'].sum())}/{k}."
    ]
    paper = summ["paper_improvement_rate_1_pct"].dropna()
    out.append(
        f"Median rate at cycle 1: ours {mm['rate_1'].median():.1f} %, the paper's "
        f"{paper.median():.1f} %; at cycle {n}: ours {mm['rate_n'].median():.1f} %."
    )
    return out


def _paper_medians() -> pd.DataFrame:
    rows = []
    for task, (t_rep, t_mem) in PAPER_TABLES.items():
        rows.append({
            "task": task,
            "paper_rate": float(paper_frame(t_rep)["paper_improvement_rate_pct"].median()),
            "paper_rate_1": float(paper_frame(t_mem)["paper_improvement_rate_1_pct"].median()),
        })  # fmt: skip
    return pd.DataFrame(rows)


def _summary_table(reps: pd.DataFrame, mems: pd.DataFrame, n: int) -> Table:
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
            _wins(mems, ["task"], ["wins_1", "wins_n", "wins_total"], ms)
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
            Column(f"members: rate at cycle {n}, %", "rate_n", fmt=".1f"),
            Column("carry-over / best constant", "carry_over_over_constant"),
            Column(f"with TL after {n} / best constant", "with_n_over_constant"),
            Column("TL wins at 1", "wins_1", spread=False, fmt=""),
            Column(f"TL wins at {n}", "wins_n", spread=False, fmt=""),
            Column(f"TL wins against {2 * n} from scratch", "wins_total", spread=False, fmt=""),
        ],
        ("12", "13", "14", "15", "16", "17", "18", "19"),
        notes=[
            "Ours: medians [q25–q75] over representatives (or members) and seeds; the "
            "paper's: the median of its rows of that table.",
            "Rate at cycle 1 compares the first-cycle DTW with TL against from scratch, as "
            "the paper's Tables 13, 15, 17 and 19 do (Eq. 4).",
        ],
        findings=_summary_findings(mems, n),
    )


def _summary_findings(mems: pd.DataFrame, n: int) -> list[str]:
    if mems.empty:
        return []
    k = len(mems)
    return [
        f"Over all tasks, TL is lower at cycle 1 in {int(mems['wins_1'].sum())}/{k} "
        f"(member, seed) pairs, at cycle {n} in {int(mems['wins_n'].sum())}/{k}, and "
        f"against {2 * n} cycles from scratch in {int(mems['wins_total'].sum())}/{k}."
    ]


def _bounds_table(reps: pd.DataFrame, data: TorontoData, n: int) -> Table:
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
        _wins(reps, ["task"], ["task_bounds_wins"], summ)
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
            Column("DTW, movement-and-arm bounds", "after"),
            Column("… / best constant", "after_over_constant"),
            Column("DTW, whole-dataset bounds", "after_dataset_bounds"),
            Column("… / best constant", "dataset_bounds_over_constant"),
            Column("movement-and-arm bounds lower", "task_bounds_wins", spread=False, fmt=""),
        ],
        (),
        notes=[
            "Same seeds and generator streams, so each pair differs only in the bounds. The "
            "whole dataset's bounds span both arms, so one movement uses about half of each "
            "axis's output levels (SPEC §1.3: Δ_max = 24 levels per axis).",
            f"Reproductions use `{data.bounds_scope}` bounds.",
        ],
        findings=[
            f"Movement-and-arm bounds give the lower DTW in {wins}/{k} (representative, "
            f"seed) pairs."
        ]
        if k
        else [],
    )


def _curves(records, data, scale, seeds, mems) -> CurveFigure:
    n = scale.adaptive_cycles
    panels = []
    for task, td in data.tasks.items():
        rep_h, with_h, without_h, bcs = [], [], [], []
        for c, (rep, _members) in td.members().items():
            for s in seeds:
                rec = _rec(records, rep_key(task, c, rep), s)
                if rec is None:
                    continue
                rep_h.append(stage_history(rec["stages"][0]))
                bcs.append(rec["stages"][0]["best_constant"])
                for br in rec["stages"][1:]:
                    scr = _rec(records, f"{task}.{br['label']}-scratch", s)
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
        "representative and member together).",
    )


def _bars(reps: pd.DataFrame, mems: pd.DataFrame) -> BarFigure:
    groups = list(PAPER_TABLES)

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
            pf = paper_frame(PAPER_TABLES[t][table_of])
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
    )
