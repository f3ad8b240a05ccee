"""Adaptive learning in rehabilitation, Tables 12–19 (paper §4.2.1).

Per movement and arm, the healthy participants are clustered (Fig. 12,
:func:`anmrehab.rehab.clustering.cluster_movement`) and:

- each cluster's **representative** learns from scratch: the input is its LnFwr compensatory
  central trajectory, the target its central normal one (Cartesian decoder, Eq. 2), for
  ``scale.adaptive_cycles`` cycles (Tables 12, 14, 16, 18);
- every **other member** learns its own compensatory → normal task twice: from the
  representative's end state (with TL) and from scratch (without TL) (Tables 13, 15, 17, 19).

One run per (cluster, seed) holds the representative's stage and one branch per member. The
from-scratch run of a member lasts twice as long, so it also gives a run of as many cycles as
the representative and the member together. Beside the paper's columns (the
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
    TRANSFER_MEASURES,
    ExperimentResult,
    paper_frame,
    rate,
    record_of,
    summarise,
    transfer_columns,
)
from anmrehab.experiments.framework.history import at_cycle
from anmrehab.experiments.framework.spec import RunSpec, Stage
from anmrehab.experiments.toronto.adaptive_summary import (
    adaptive_bars,
    adaptive_curves,
    bounds_table,
    summary_table,
)
from anmrehab.experiments.toronto.data import TorontoData
from anmrehab.experiments.toronto.runs import (
    ADAPTIVE,
    ADAPTIVE_TABLES,
    cartesian_spec,
    comp,
    keys_as_text,
    norm,
    rep_key,
    stream,
    win_counts,
)
from anmrehab.experiments.toronto.scales import TorontoScale
from anmrehab.metrics import dtw
from anmrehab.report.tables import Column, Table

__all__ = ["EXPERIMENT", "PAPER_TABLES", "specs", "tables"]

EXPERIMENT = ADAPTIVE
#: (representatives' table, members' table) per task.
PAPER_TABLES = ADAPTIVE_TABLES
REP_MEASURES = [
    "first",
    "after",
    "rate",
    "after_over_constant",
    "after_dataset_bounds",
    "dataset_bounds_over_constant",
]
MEMBER_MEASURES = TRANSFER_MEASURES


def specs(data: TorontoData, scale: TorontoScale, seeds: list[int]) -> list[RunSpec]:
    n, params = scale.adaptive_cycles, scale.params()
    out = []
    for task, td in data.tasks.items():
        for c, (rep, members) in td.members().items():
            traj = {comp(rep): td.compensatory[rep], norm(rep): td.normal[rep]}
            stages = [Stage(comp(rep), norm(rep), n, label=rep)]
            for m in members:
                traj[comp(m)], traj[norm(m)] = td.compensatory[m], td.normal[m]
                stages.append(Stage(comp(m), norm(m), n, after=0, label=m))
            rep_traj = {comp(rep): td.compensatory[rep], norm(rep): td.normal[rep]}
            rep_only = [Stage(comp(rep), norm(rep), n, label=rep)]
            for s in seeds:
                out.append(
                    cartesian_spec(
                        EXPERIMENT,
                        rep_key(task, c, rep),
                        s,
                        params,
                        td.bounds,
                        traj,
                        stages,
                        stream=stream(task, rep),
                    )
                )
                out.append(
                    cartesian_spec(
                        EXPERIMENT,
                        f"{task}.{rep}-dataset-bounds",
                        s,
                        params,
                        td.dataset_bounds,
                        rep_traj,
                        rep_only,
                        stream=stream(task, rep),
                    )
                )
                for m in members:
                    out.append(
                        cartesian_spec(
                            EXPERIMENT,
                            f"{task}.{m}-scratch",
                            s,
                            params,
                            td.bounds,
                            {comp(m): td.compensatory[m], norm(m): td.normal[m]},
                            [Stage(comp(m), norm(m), 2 * n, label=m)],
                            stream=stream(task, m),
                        )
                    )
    return out


def _rec(records, key, seed):
    return record_of(records, EXPERIMENT, key, seed)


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
            win_counts(r, ["cluster", "representative"], ["task_bounds_wins"], summ)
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
            win_counts(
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
    out_tables.insert(0, summary_table(reps, mems, n))
    out_tables.append(bounds_table(reps, data, n))
    what = (
        f"Per movement and arm, the healthy participants' normal movements are clustered "
        f"(Fig. 12); each cluster's representative learns its LnFwr compensatory → normal "
        f"movement from scratch for {n} cycles, and each other member learns its own with "
        f"and without the representative's state. {len(seeds)} seeds; bounds: "
        f"`{data.bounds_scope}`."
    )
    figures = [adaptive_curves(records, data, scale, seeds), adaptive_bars(reps, mems)]
    title = "Adaptive learning in rehabilitation (Tables 12–19)"
    return ExperimentResult(EXPERIMENT, title, what, out_tables, figures, DISCUSSION)


DISCUSSION = [
    "Clusters and representatives are ours (silhouette over average linkage, medoids); on "
    "synthetic data they follow the generator's styles, so the paper's cluster k and ours share "
    "only a number. Members are matched to the paper's by subject, with the paper's cluster.",
    "The paper gives no cycle count for Tables 12–19; we use the scale's adaptive cycles for "
    "every run, and read 'Without TL / With TL' as the first-cycle DTWs (see paper_values.json).",
    "With TL, the member starts from the representative's elite, whose output is the "
    "representative's learned movement, and the member's input is another compensatory "
    "trajectory, so the spike trains are recomputed: the carry-over DTW shows how much of the "
    "learned movement survives the new input (the ANM's input is a time code, docs/model.md §4).",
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
        "After / best constant below 1 means the ANM beats the best flat line "
        "(docs/model.md §9)." + ex,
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
