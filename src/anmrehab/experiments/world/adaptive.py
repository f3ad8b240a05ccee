"""Adaptive learning, Tables 4–7 (§4.1.2): from higher- to lower-DOF movements, 4 → 3 → 2 → 1.

A stage's input is the higher-DOF movement and its target a lower-DOF one; each stage starts
from the state the previous stage reached (docs/model.md §12), learning ``scale.adaptive_cycles``
cycles.
One run per (triple T, seed) holds the tree of stages below T:

- ``4>T``: from scratch, input the 4-DOF movement, target T (Table 4; Table 5's triples);
- ``4>T>Y``: from the end of ``4>T``, input T, target Y, for every pair and single Y (Table 6;
  the paper's grid has every cell, so Y need not be a subset of T);
- ``4>T>P>S``: from the end of ``4>T>P`` for each pair P ⊂ T, input P, target every single S
  (Table 7).

(Stage labels are these paths, with the movements' names and ``4`` the 4-DOF movement.)

Table 5 ("from four to three, then to two, and finally to one") follows the chains of
subsets: a pair's value is the stage ``4>T>P`` over the two triples T ⊃ P, a single's the stage
``4>T>P>S`` over the six chains S ⊂ P ⊂ T. Table 7's row P is ``4>T>P>S`` over both T ⊃ P. Where
a cell pools several chains, each seed contributes the mean over its chains.

Every cell shows the carry-over DTW (the inherited elite on the new task, before any cycle),
the first-cycle DTW, the DTW after the stage and the target's best-constant DTW.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from anmrehab.experiments.framework.records import record_of
from anmrehab.experiments.framework.result import ExperimentResult
from anmrehab.experiments.framework.spec import RunSpec, Stage
from anmrehab.experiments.paper import paper_frame
from anmrehab.experiments.scales import WorldScale
from anmrehab.experiments.statistics import rate, summarise
from anmrehab.experiments.verdicts import ranks_agree, verdict, within_spread
from anmrehab.experiments.world import movements as world
from anmrehab.experiments.world.adaptive_figures import (
    ADAPTIVE,
    chain_curves,
    first_stage_curves,
    grid_figure,
)
from anmrehab.report.document import plural
from anmrehab.report.tables import Column, Table

__all__ = ["EXPERIMENT", "specs", "tables"]

EXPERIMENT = ADAPTIVE
MEASURES = ["carry_over", "first", "after", "rate", "after_over_constant"]

DISCUSSION = [
    "The paper's Table 2 calls adaptive learning 'learn from scratch'; its text chains the "
    "stages, each from the state the last one reached (docs/model.md §12). We chain them. "
    "Table 4 (the first "
    "stage) starts from scratch either way.",
    "The paper gives no stage length; at paper scale we use 600 cycles, the cycle Table 3 reports.",
    "The input changes at every stage (4 DOF → triple → pair). The ANM's input acts as a time "
    "code (docs/model.md §4), so the inherited elite's spike trains are recomputed and its "
    "output is new: the carry-over DTW is as high as a random start's or higher, and a chain "
    "gives a later stage little head start.",
    "The paper fills every cell of Tables 6 and 7, so targets that are not subsets of the "
    "source are learned the same way; the column 'subset' marks them.",
]


def _sets(scale: WorldScale):
    allowed = scale.allowed()
    return (world.by_dof(3, allowed), world.by_dof(2, allowed), world.by_dof(1, allowed))


def stages_for(triple: str, scale: WorldScale) -> tuple[Stage, ...]:
    """The tree of stages below ``triple`` (see the module docstring)."""
    _, pairs, singles = _sets(scale)
    c = scale.adaptive_cycles
    stages = [Stage(world.ALL4, triple, c, label=f"{world.ALL4}>{triple}")]
    index = {}
    for y in pairs + singles:
        index[y] = len(stages)
        stages.append(Stage(triple, y, c, after=0, label=f"{world.ALL4}>{triple}>{y}"))
    for p in pairs:
        if world.is_subset(p, triple):
            for s in singles:
                stages.append(
                    Stage(p, s, c, after=index[p], label=f"{world.ALL4}>{triple}>{p}>{s}")
                )
    return tuple(stages)


def specs(scale: WorldScale, seeds: list[int]) -> list[RunSpec]:
    triples, _, _ = _sets(scale)
    params = scale.params()
    return [RunSpec(EXPERIMENT, t, s, stages_for(t, scale), params) for t in triples for s in seeds]


def _stage_rows(records: dict, scale: WorldScale, seeds: list[int]) -> pd.DataFrame:
    """Every stage of every run, one row each: triple, path, from, to, seed and measures."""
    triples, _, _ = _sets(scale)
    rows = []
    for t in triples:
        for s in seeds:
            rec = record_of(records, EXPERIMENT, t, s)
            if rec is None:
                continue
            for st in rec["stages"]:
                path = st["label"].split(">")
                carry = st["carry_over"]
                rows.append(
                    {
                        "triple": t,
                        "path": st["label"],
                        "depth": len(path) - 1,
                        "from": st["input"],
                        "to": st["target"],
                        "seed": s,
                        "carry_over": np.nan if carry is None else carry,
                        "first": st["first"],
                        "after": st["final"],
                        "rate": rate(st["first"], st["final"]),
                        "best_constant": st["best_constant"],
                        "after_over_constant": st["final"] / st["best_constant"],
                    }
                )
    return pd.DataFrame(rows)


def _pool(rows: pd.DataFrame, frm: str, mask: pd.Series) -> pd.DataFrame:
    """Per seed, the mean over the chains selected by ``mask``, labelled ``from = frm``."""
    sel = rows[mask]
    if sel.empty:
        return sel
    agg = sel.groupby(["to", "seed"], sort=False).agg(
        {**{m: "mean" for m in MEASURES}, "best_constant": "first", "path": "count"}
    )
    agg = agg.rename(columns={"path": "chains"}).reset_index()
    agg.insert(0, "from", frm)
    return agg


def _finish(
    ps: pd.DataFrame, paper_no: str, order_to: list[str], order_from: list[str], subset_cells: bool
) -> pd.DataFrame:
    if ps.empty:
        return pd.DataFrame(columns=["from", "to", *MEASURES])
    ps = ps.copy()
    ps["_f"] = ps["from"].map({v: i for i, v in enumerate(order_from)})
    ps["_t"] = ps["to"].map({v: i for i, v in enumerate(order_to)})
    ps = ps.sort_values(["_f", "_t", "seed"]).drop(columns=["_f", "_t"])
    summ = summarise(ps, ["from", "to"], MEASURES)
    const = ps.groupby("to", sort=False)["best_constant"].first()
    summ["best_constant"] = [const[t] for t in summ["to"]]
    if "chains" in ps:
        summ["chains_per_seed"] = ps.groupby(["from", "to"], sort=False)["chains"].max().values
    if subset_cells:
        summ["subset"] = [
            world.is_subset(t, f) for f, t in zip(summ["from"], summ["to"], strict=True)
        ]
    summ = summ.merge(paper_frame(paper_no), on=["from", "to"], how="left")
    summ.insert(0, "from_label", [world.label(f) for f in summ["from"]])
    summ.insert(1, "to_label", [world.label(t) for t in summ["to"]])
    return summ.reset_index(drop=True)


def _cols(with_first_paper: bool = False) -> list[Column]:
    cols = [] if with_first_paper else [Column("carry-over DTW", "carry_over", dtw=True)]
    cols += [
        # Table 4's verdict compares rates: the paper's raw DTWs (other units) go to its detail
        Column(
            "DTW at cycle 1",
            "first",
            "paper_first" if with_first_paper else None,
            dtw=True,
            paper_detail=with_first_paper,
        ),
        Column("DTW after the stage", "after", "paper_after", dtw=True),
    ]
    if with_first_paper:
        cols.append(Column("improvement rate, %", "rate", "paper_improvement_rate_pct", fmt=".1f"))
    cols += [Column("best-constant DTW", "best_constant", spread=False, dtw=True)]
    return cols


def _table(
    no: str, title: str, summ, per, *, note: str, seeds: int, first=False, subset=False
) -> Table:
    """Table ``no`` of the adaptive experiment, its rows from → to."""
    cols = _cols(first)
    if subset:
        cols.append(Column("subset of the source", "subset", spread=False, fmt=""))
    notes = [*(COMMON_NOTES[:1] if first else COMMON_NOTES), note]
    keys, heads = ["from_label", "to_label"], ["from", "to"]
    checks = (
        within_spread(summ, "rate", "paper_improvement_rate_pct", seeds, "improvement rate")
        if first
        else ranks_agree(summ, "after", "paper_after", "DTWs after the stage")
    )
    return Table(
        f"table{no}",
        title,
        keys,
        heads,
        summ,
        per,
        cols,
        (no,),
        notes=notes,
        constant="best_constant",
        points=world.N_POINTS,
        verdict=verdict(
            "improvement rate of the first stage" if first else "ranks of the DTW after the stage",
            checks,
        ),
    )


COMMON_NOTES = [
    "Ours: the median across seeds and its IQR; the paper: its single run. DTW units differ (ours: "
    "metres summed along the path; cm/pt: per point); compare rates, ratios to the best "
    "constant (× b.c.) and ranks.",
    "Carry-over DTW: the inherited elite on the new task before any cycle (the input changes "
    "at every stage, so the spike trains are recomputed).",
]


def tables(records: dict, scale: WorldScale, seeds: list[int]) -> ExperimentResult:
    triples, pairs, singles = _sets(scale)
    rows = _stage_rows(records, scale, seeds)
    c = scale.adaptive_cycles
    lower = triples + pairs + singles
    if rows.empty:
        rows = pd.DataFrame(
            columns=["triple", "path", "depth", "from", "to", "seed", *MEASURES, "best_constant"]
        )
    d1 = rows[rows["depth"] == 1].drop(columns=["triple", "path", "depth"])
    t4 = _finish(d1, "4", lower, [world.ALL4], False)
    # Table 5: chains of subsets from the 4-DOF movement
    t5_parts = [d1.assign(chains=1)]
    d2 = rows[rows["depth"] == 2]
    d3 = rows[rows["depth"] == 3]
    # the chain 4 → T → P → S: pairs at the second stage, singles only at the third
    sub2 = d2[
        [
            world.is_subset(t, f) and world.dof(t) == 2
            for f, t in zip(d2["from"], d2["to"], strict=True)
        ]
    ]
    t5_parts.append(_pool(sub2, world.ALL4, pd.Series(True, index=sub2.index)))
    sub3 = d3[[world.is_subset(t, f) for f, t in zip(d3["from"], d3["to"], strict=True)]]
    t5_parts.append(_pool(sub3, world.ALL4, pd.Series(True, index=sub3.index)))
    t5 = _finish(
        pd.concat([p for p in t5_parts if not p.empty] or [d1]), "5", lower, [world.ALL4], False
    )
    t6 = _finish(d2.drop(columns=["triple", "path", "depth"]), "6", pairs + singles, triples, True)
    t7_parts = [_pool(d3, p, d3["from"] == p) for p in pairs]
    t7_parts = [p for p in t7_parts if not p.empty]
    t7 = _finish(pd.concat(t7_parts) if t7_parts else d3, "7", singles, pairs, True)

    out = [
        _table("4", f"Table 4: adaptive learning from four to three DOF ({c} cycles per stage, "
               "from scratch)", t4, d1, first=True, seeds=len(seeds),
               note="The first stage starts from scratch, so there is no carry-over."),
        _table("5", "Table 5: from four to three DOF, then to two, finally to one (chains of "
               "subsets)", t5, pd.concat(t5_parts) if t5_parts else d1, seeds=len(seeds),
               note="Triples: the first stage; pairs: the second stage over the two triples "
               "that contain the pair; singles: the third stage over the six chains "
               "S ⊂ P ⊂ T. Each seed contributes the mean over its chains."),
        _table("6", "Table 6: from three DOF to two and to one (each cell one stage from the "
               "triple's state)", t6, d2, subset=True, seeds=len(seeds),
               note="The paper fills every cell, so targets that are not subsets of the source "
               "are learned too (column 'subset')."),
        _table("7", "Table 7: from two DOF to one (the third stage of the chains 4 → T → P → S)",
               t7, d3, subset=True, seeds=len(seeds),
               note="Row P pools the chains through the two triples that contain P (mean per "
               "seed)."),
    ]  # fmt: skip
    for t in out:
        t.findings = _findings(t)
        t.standing = _standing(t)
    figures = [
        first_stage_curves(records, seeds, triples, c),
        chain_curves(records, seeds, triples, pairs, singles, c),
        grid_figure(
            "table6_grid",
            "Table 6: DTW after the stage, from three DOF, ranked",
            t6,
            triples,
            pairs + singles,
        ),
        grid_figure(
            "table7_grid", "Table 7: DTW after the stage, from two DOF, ranked", t7, pairs, singles
        ),
    ]
    return ExperimentResult(
        discussion=DISCUSSION,
        name=EXPERIMENT,
        title="Adaptive learning (Tables 4–7)",
        description=(
            f"Chains 4 → 3 → 2 → 1 DOF: each stage's input is the higher-DOF movement, its "
            f"target a lower-DOF one, and it starts from the state the previous stage reached; "
            f"{c} cycles per stage, {plural(len(seeds), 'seed')}."
        ),
        tables=out,
        figures=figures,
    )


def _findings(t: Table) -> list[str]:
    s = t.summary
    if s.empty or s["paper_after"].isna().all():
        return []
    ok = s.dropna(subset=["after", "paper_after"])
    n = len(ok)
    out = [
        f"After the stage our DTW is a median {ok['after_over_constant'].median():.2f} times "
        f"the best constant's over the {n} cells, or "
        f"{ok['after'].median() * 100 / world.N_POINTS:.1f} cm a point."
    ]
    if n >= 3:
        rho = ok[["after", "paper_after"]].rank().corr().iloc[0, 1]
        out.append(
            f"Ranked over the {n} cells, our DTWs after the stage and the paper's agree with "
            f"a rank correlation of {rho:.2f}."
        )
    if "carry_over" in s and s["carry_over"].notna().any():
        co = (s["carry_over"] / s["best_constant"]).median()
        worse = "worse" if co > 1 else "better"
        out.append(
            f"On entering the stage, the inherited elite's DTW (the carry-over) is a median "
            f"{co:.2f} times the best constant's: it starts {worse} than a flat line."
        )
    return out


def _standing(t: Table) -> list[str]:
    s = t.summary.dropna(subset=["after_over_constant"]) if not t.summary.empty else t.summary
    if s.empty:
        return []
    below = int((s["after_over_constant"] < 1).sum())
    return [
        f"after the stage the ANM is closer to its target than the best flat line in {below} "
        f"of {len(s)} cells."
    ]
