"""The tables of Tables 12–19: per movement and arm, the representatives' (12, 14, 16, 18)
and the other members' with and without transfer (13, 15, 17, 19), with their notes,
findings, verdicts and where transfer stands against a long run from scratch."""

from __future__ import annotations

import pandas as pd

from anmrehab.data.trsp import N_POINTS
from anmrehab.experiments.paper import paper_frame
from anmrehab.experiments.statistics import summarise
from anmrehab.experiments.toronto.runs import keys_as_text, win_counts
from anmrehab.experiments.transfer_effect import TRANSFER_MEASURES, transfer_standing, transfer_wins
from anmrehab.experiments.verdicts import same_winner, verdict, within_spread
from anmrehab.report.tables import Column, Table

__all__ = ["MEMBER_MEASURES", "REP_MEASURES", "member_table", "rep_table"]

REP_MEASURES = [
    "first",
    "after",
    "rate",
    "after_over_constant",
    "after_dataset_bounds",
    "dataset_bounds_over_constant",
]
MEMBER_MEASURES = TRANSFER_MEASURES


def _paper(table: str, on: str) -> pd.DataFrame:
    pf = paper_frame(table)
    return pf.rename(
        columns={
            k: f"paper_{k}"
            for k in ("cluster", "representative", "subject")
            if k in pf.columns and k != on
        }
    )


def rep_table(task: str, td, reps: pd.DataFrame, t_rep: str, n: int, seeds) -> Table:
    """Table ``t_rep``: the representatives of ``task`` learning from scratch."""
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
    return Table(
        f"table{t_rep}",
        f"Table {t_rep}: {td.movement} with the {_arm(td.side)} arm "
        f"({task}), the representatives learning from scratch ({n} cycles)",
        ["cluster", "representative", "paper_representative"],
        ["cluster", "representative (ours)", "representative (paper)"],
        summ,
        r,
        [
            # the verdict compares rates: the paper's raw DTWs (other units) go to the detail
            Column(
                "first DTW",
                "first",
                "paper_first",
                paper_header="First",
                dtw=True,
                paper_detail=True,
            ),
            Column(
                f"DTW after {n} cycles",
                "after",
                "paper_after",
                paper_header="After",
                dtw=True,
                paper_detail=True,
            ),
            Column("improvement rate, %", "rate", "paper_improvement_rate_pct", fmt=".1f"),
            Column("best-constant DTW", "best_constant", spread=False, dtw=True),
            Column("other members", "members", spread=False, fmt=".0f", detail=True),
        ],
        (t_rep,),
        notes=_rep_notes(td, n),
        findings=_rep_findings(r, summ, n),
        constant="best_constant",
        points=N_POINTS,
        verdict=verdict(
            "improvement rate of the representatives",
            within_spread(
                summ,
                "rate",
                "paper_improvement_rate_pct",
                len(seeds),
                "improvement rate",
                "clusters",
            ),
        ),
    )


def member_table(task: str, td, mems: pd.DataFrame, t_mem: str, n: int, seeds) -> Table:
    """Table ``t_mem``: the other members of ``task``, with and without TL."""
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
    return Table(
        f"table{t_mem}",
        f"Table {t_mem}: {task}, the other members with and without "
        f"transfer learning (TL) from their representative",
        ["cluster", "representative", "subject"],
        ["cluster", "from (ours)", "member"],
        msumm,
        mm,
        [
            Column(
                "without TL, cycle 1",
                "without_1",
                "paper_without_tl_1",
                paper_header="Without TL",
                dtw=True,
                detail=True,
            ),
            Column(
                "with TL, cycle 1",
                "with_1",
                "paper_with_tl_1",
                paper_header="With TL",
                dtw=True,
                paper_detail=True,
            ),
            Column(
                "rate at cycle 1, %",
                "rate_1",
                "paper_improvement_rate_1_pct",
                fmt=".1f",
                paper_header="Improvement Rate, %",
            ),
            Column(f"rate at cycle {n}, %", "rate_n", fmt=".1f", detail=True),
            Column("TL wins at 1", "wins_1", spread=False, fmt=""),
            Column(f"TL wins at {n}", "wins_n", spread=False, fmt="", detail=True),
            Column(f"TL wins against {2 * n}", "wins_total", spread=False, fmt=""),
            Column("cluster", None, "paper_cluster", fmt="", detail=True),
            Column("from", None, "paper_representative", fmt="", detail=True),
            Column("carry-over DTW", "carry_over", dtw=True, detail=True),
            Column(f"without TL, cycle {n}", "without_n", dtw=True, detail=True),
            Column(f"with TL, cycle {n}", "with_n", dtw=True, detail=True),
            Column(f"from scratch, cycle {2 * n}", "scratch_total", dtw=True, detail=True),
            Column("best-constant DTW", "best_constant", spread=False, dtw=True, detail=True),
            Column(
                "DTW(rep's target, member's)",
                "target_distance",
                spread=False,
                dtw=True,
                detail=True,
            ),
        ],
        (t_mem,),
        notes=_member_notes(n),
        findings=_member_findings(mm, msumm, n),
        constant="best_constant",
        points=N_POINTS,
        verdict=verdict(
            "the members' rate at cycle 1 (with against without TL) and whether TL wins",
            within_spread(
                msumm,
                "rate_1",
                "paper_improvement_rate_1_pct",
                len(seeds),
                "rate at cycle 1",
                "members",
            ),
            same_winner(
                msumm.get("rate_1", []),
                msumm.get("paper_improvement_rate_1_pct", []),
                "TL wins or loses at cycle 1",
                "members",
            ),
        ),
        standing=_member_standing(mm, n),
    )


def _arm(side: str) -> str:
    return "left" if side == "L" else "right"


def _rep_notes(td, n: int) -> list[str]:
    ex = f" Without an LnFwr trial, left out: {', '.join(td.excluded)}." if td.excluded else ""
    return [
        "Ours: the median across seeds and its IQR. Rate: (first − after) / first × 100 "
        "(Eq. 4), per seed, then the median.",
        f"First: the DTW after the first cycle from scratch; after: after {n} cycles. DTWs "
        "are metres summed along the path over x, y, z (Eq. 3; cm/pt: per point); the paper's "
        "units differ, so compare rates.",
        "× b.c. below 1 means the ANM beats the best flat line (docs/model.md §9)." + ex,
    ]


def _rep_findings(r: pd.DataFrame, summ: pd.DataFrame, n: int) -> list[str]:
    if r.empty:
        return []
    paper = pd.to_numeric(summ.get("paper_improvement_rate_pct"), errors="coerce").dropna()
    ratio = r["after_over_constant"]
    return [
        f"The representatives improve by a median {r['rate'].median():.1f} % over {n} cycles "
        f"(the paper's: {paper.median():.1f} %), and end at a median {ratio.median():.2f} "
        f"times the best constant's DTW ({r['after'].median() * 100 / N_POINTS:.1f} cm a "
        f"point)."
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
    paper = pd.to_numeric(summ["paper_improvement_rate_1_pct"], errors="coerce").dropna()
    rates = (
        f"The median rate at cycle 1 is {mm['rate_1'].median():.1f} % for us and "
        f"{paper.median():.1f} % in the paper; at cycle {n} ours is {mm['rate_n'].median():.1f} %."
    )
    return [transfer_wins(mm, n, 2 * n, "(member, seed) pairs"), rates]


def _member_standing(mm: pd.DataFrame, n: int) -> list[str]:
    against = f"{2 * n} cycles from scratch (as long as representative and member together)"
    return transfer_standing(mm, against, "(member, seed) pairs")
