"""Cross-task learning, Tables 9–11 (§4.1.4): switch a trained system to another movement of
the same DOF and read the first cycle.

One run per (source movement A, seed): A is learned from scratch for
``scale.cross_source_cycles`` cycles [default: the paper does not say how long] with A's own
trajectory as input [paper, Table 2: "movement with a certain degree of freedom"]; then one
branch per other movement B of the same DOF starts from that state, with the input unchanged,
and learns ``scale.cross_cycles`` (1) cycle. The paper reports the DTW after that first cycle.

Beside it we show the carry-over DTW (before any cycle), the new target's best-constant DTW
(docs/model.md §9) and DTW(A, B), the distance between the two targets: with the input
unchanged, the transferred elite keeps producing about A's learned output, so the first-cycle
DTW mostly measures how far B is from A.
"""

from __future__ import annotations

import pandas as pd

from anmrehab.experiments.curves import first_stage_panel
from anmrehab.experiments.framework.records import record_of
from anmrehab.experiments.framework.result import ExperimentResult
from anmrehab.experiments.framework.spec import RunSpec, Stage
from anmrehab.experiments.paper import paper_frame
from anmrehab.experiments.scales import WorldScale
from anmrehab.experiments.statistics import summarise
from anmrehab.experiments.verdicts import ranks_agree, verdict
from anmrehab.experiments.world import movements as world
from anmrehab.experiments.world.adaptive_figures import rank_heatmap
from anmrehab.metrics import dtw
from anmrehab.report.document import plural
from anmrehab.report.figures import CurveFigure, ScatterFigure
from anmrehab.report.figures import ScatterSeries as Series
from anmrehab.report.tables import Column, Table

__all__ = ["EXPERIMENT", "specs", "tables"]

EXPERIMENT = "cross_task"
TABLES = {1: "9", 2: "10", 3: "11"}
MEASURES = ["source_final", "carry_over", "first", "first_over_constant"]

DISCUSSION = [
    "The paper reports only the first cycle after the switch. It states neither the source's "
    "training length nor the input: we train the source (800 cycles at paper scale) with its "
    "own movement as input, and keep that input after the switch.",
    "The first-cycle DTW is mostly the distance from the source's learned output to the new "
    "target (see the scatter against DTW(source, target)). It measures how alike two movements "
    "are, as the paper intends, more than any learning.",
]


def _groups(scale: WorldScale) -> dict[int, list[str]]:
    allowed = scale.allowed()
    return {k: world.by_dof(k, allowed) for k in TABLES}


def specs(scale: WorldScale, seeds: list[int]) -> list[RunSpec]:
    params = scale.params()
    out = []
    for group in _groups(scale).values():
        for a in group:
            others = [b for b in group if b != a]
            if not others:
                continue
            stages = [Stage(a, a, scale.cross_source_cycles, label=a)]
            stages += [Stage(a, b, scale.cross_cycles, after=0, label=b) for b in others]
            out += [RunSpec(EXPERIMENT, a, s, tuple(stages), params) for s in seeds]
    return out


def per_seed(records: dict, scale: WorldScale, seeds: list[int]) -> pd.DataFrame:
    rows = []
    for k, group in _groups(scale).items():
        for a in group:
            for s in seeds:
                rec = record_of(records, EXPERIMENT, a, s)
                if rec is None:
                    continue
                src = rec["stages"][0]
                for st in rec["stages"][1:]:
                    rows.append(
                        {
                            "dof": k,
                            "from": a,
                            "to": st["target"],
                            "seed": s,
                            "source_final": src["final"],
                            "carry_over": st["carry_over"],
                            "first": st["first"],
                            "best_constant": st["best_constant"],
                            "first_over_constant": st["first"] / st["best_constant"],
                        }
                    )
    return pd.DataFrame(rows)


def tables(records: dict, scale: WorldScale, seeds: list[int]) -> ExperimentResult:
    ps_all = per_seed(records, scale, seeds)
    groups = _groups(scale)
    out, heat, scatter = [], [], []
    for k, no in TABLES.items():
        ps = ps_all[ps_all["dof"] == k] if not ps_all.empty else ps_all
        if ps.empty:
            continue
        summ = summarise(ps, ["from", "to"], MEASURES)
        const = ps.groupby("to", sort=False)["best_constant"].first()
        summ["best_constant"] = [const[t] for t in summ["to"]]
        summ["target_distance"] = [
            dtw(world.points(f), world.points(t))
            for f, t in zip(summ["from"], summ["to"], strict=True)
        ]
        summ = summ.merge(paper_frame(no), on=["from", "to"], how="left")
        summ.insert(0, "from_label", [world.label(f) for f in summ["from"]])
        summ.insert(1, "to_label", [world.label(t) for t in summ["to"]])
        cols = [
            Column("source DTW before the switch", "source_final", dtw=True),
            Column("carry-over DTW", "carry_over", dtw=True),
            Column(
                f"DTW at cycle {scale.cross_cycles} after the switch",
                "first",
                "paper_first_cycle_dtw",
                dtw=True,
            ),
            Column("best-constant DTW of the new target", "best_constant", spread=False, dtw=True),
            Column("DTW(source target, new target)", "target_distance", spread=False, dtw=True),
        ]
        t = Table(
            f"table{no}",
            f"Table {no}: cross-task learning between {k}-DOF movements "
            f"(source learned {scale.cross_source_cycles} cycles)",
            ["from_label", "to_label"],
            ["from", "to"],
            summ,
            ps,
            cols,
            (no,),
            constant="best_constant",
            points=world.N_POINTS,
            verdict=verdict(
                "ranks of the first-cycle DTW",
                ranks_agree(summ, "first", "paper_first_cycle_dtw", "first-cycle DTWs"),
            ),
            notes=[
                "Ours: the median across seeds and its IQR; the paper: its single run. DTW "
                "units differ (ours: metres along the path, cm/pt per point; × b.c.: the "
                "ratio to the new target's best constant); compare ranks.",
                "The input stays the source movement's trajectory, so the transferred "
                "elite's output is unchanged by the switch: the carry-over DTW is the "
                "distance from the source's learned output to the new target.",
            ],
        )
        t.findings = _findings(t)
        out.append(t)
        names = groups[k]
        heat.append(
            rank_heatmap(
                f"table{no}_grid",
                f"Table {no}: DTW after the first cycle on the new {k}-DOF target, ranked",
                summ, names, names, ours="first", paper="paper_first_cycle_dtw",
                what="first-cycle DTW",
                caption="Rows: the movement learned first; columns: the movement switched to.",
            )
        )  # fmt: skip
        per_point = 100 / world.N_POINTS
        scatter.append(
            Series(
                f"{k} DOF",
                per_point * summ["target_distance"].to_numpy(float),
                per_point * summ["first"].to_numpy(float),
            )
        )
    figures = heat
    if scatter:
        figures.append(
            ScatterFigure(
                "table9_11_distance",
                "Tables 9–11: first-cycle DTW against the distance between the targets",
                scatter,
                "DTW(source target, new target) per point, cm",
                "DTW after the first cycle (median) per point, cm",
                diagonal=True,
                caption="Points near y = x: the first cycle keeps the source's output.",
                table="table11",
            )
        )
        figures.append(_source_curves(records, scale, seeds, groups))
    return ExperimentResult(
        discussion=DISCUSSION,
        name=EXPERIMENT,
        title="Cross-task learning (Tables 9–11)",
        description=(
            f"Each 1-, 2- and 3-DOF movement is learned for {scale.cross_source_cycles} "
            f"cycles (its own trajectory as input), then switched to every other movement "
            f"of the same DOF; we read the DTW after {scale.cross_cycles} cycle. "
            f"{plural(len(seeds), 'seed')}."
        ),
        tables=out,
        figures=figures,
    )


def _findings(t: Table) -> list[str]:
    s = t.summary.dropna(subset=["first"])
    if s.empty:
        return []
    r = s["first_over_constant"]
    out = [
        f"After the first cycle on the new target our DTW is a median {r.median():.2f} times "
        f"its best constant's ({r.min():.2f} to {r.max():.2f} across the {len(s)} switches)."
    ]
    if len(s) >= 3:
        rho = s[["first", "target_distance"]].rank().corr().iloc[0, 1]
        both = s.dropna(subset=["paper_first_cycle_dtw"])
        line = (
            f"The first-cycle DTW follows the distance between the two targets (rank "
            f"correlation {rho:.2f})"
        )
        if len(both) >= 3:
            rp = both[["first", "paper_first_cycle_dtw"]].rank().corr().iloc[0, 1]
            line += f", and ranks the switches as the paper's does with {rp:.2f}"
        out.append(line + ".")
    return out


def _source_curves(records, scale, seeds, groups) -> CurveFigure:
    panels = [
        first_stage_panel(records, EXPERIMENT, a, seeds, world.label(a), "best DTW (source)")
        for names in groups.values()
        for a in names
    ]
    panels = [p for p in panels if p is not None]
    return CurveFigure(
        "table9_11_sources",
        "Tables 9–11: learning the source movements "
        f"({scale.cross_source_cycles} cycles, input = the movement itself)",
        panels,
        ncols=4,
        caption="Median and IQR over seeds, as DTW per point (cm); dashed: the best-constant DTW.",
        ylabel="best DTW per point, cm",
        y_factor=100 / world.N_POINTS,
    )
