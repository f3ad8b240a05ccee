"""The comparison's two designs of the paper, every learner: transfer (warm against cold
start, Table 8) and progressive against direct learning (Tables 22–23)."""

from __future__ import annotations

import math

import pandas as pd

from anmrehab.experiments.compare.context import K_INTERMEDIATE, SOURCE
from anmrehab.experiments.compare.learner_tables import EVALS, fmt_wins, per_learner_table, ratio
from anmrehab.experiments.compare.learners import LABELS, LEARNERS
from anmrehab.experiments.compare.legs import leg_at
from anmrehab.experiments.framework.plan import RunPlan
from anmrehab.experiments.framework.records import record_of
from anmrehab.experiments.statistics import quartiles
from anmrehab.report.document import plural
from anmrehab.report.tables import Column, Table

__all__ = ["progressive_frame", "progressive_table", "transfer_frame", "transfer_table"]


def transfer_frame(p: RunPlan, records: dict) -> pd.DataFrame:
    rows = []
    b = p.context.per_cycle
    for name in LEARNERS:
        for s in p.seeds:
            rec = record_of(records, "transfer", f"{name}/from-{SOURCE}", s)
            if rec is None:
                continue
            for leg in rec["stages"][1:]:
                c = leg["label"]
                wrec = record_of(records, "world", f"{name}/{c}", s)
                if wrec is None:
                    continue
                wl = wrec["stages"][0]
                cold = leg_at(wl, p.scale.target_cycles * b)
                total = leg_at(wl, p.scale.world_cycles * b)
                bc = leg["best_constant"]
                rows.append(
                    {
                        "learner": name,
                        "target": c,
                        "seed": s,
                        "best_constant": bc,
                        "carry_over": leg["carry_over"],
                        "warm": leg["final"],
                        "cold": cold,
                        "cold_total": total,
                        "carry_over_c": ratio(leg["carry_over"], bc),
                        "warm_c": ratio(leg["final"], bc),
                        "cold_c": ratio(cold, bc),
                        "cold_total_c": ratio(total, bc),
                        "warm_wins": leg["final"] < cold,
                        "warm_wins_total": leg["final"] < total,
                    }
                )
    return pd.DataFrame(rows)


def transfer_table(p: RunPlan, records: dict) -> tuple[Table | None, pd.DataFrame]:
    tf = transfer_frame(p, records)
    if tf.empty:
        return None, tf
    sc, b = p.scale, p.context.per_cycle
    summ = quartiles(tf, ["learner"], ["carry_over_c", "cold_c", "warm_c", "cold_total_c"])
    g = tf.groupby("learner", sort=False)
    summ["warm_wins"] = [fmt_wins(g.get_group(n)["warm_wins"]) for n in summ["learner"]]
    summ["warm_wins_total"] = [fmt_wins(g.get_group(n)["warm_wins_total"]) for n in summ["learner"]]
    summ.insert(1, "label", [LABELS[n] for n in summ["learner"]])
    n_t, n_s = sc.target_cycles * b, sc.world_cycles * b
    findings = []
    for _, r in summ.iterrows():
        findings.append(
            f"For {r['label']}, a warm start ends lower than a cold one at {n_t:,} evaluations "
            f"in {r['warm_wins']} (target, seed) pairs, and lower than a cold one at {n_s:,} in "
            f"{r['warm_wins_total']}; the median warm DTW is {r['warm_c']:.3f} times the best "
            f"constant's, the cold {r['cold_c']:.3f}."
        )
    t = per_learner_table(
        "compare_transfer",
        f"Transfer (Table 8 design): warm start from the 4-DOF movement against cold start, "
        f"every learner ({plural(len(tf.target.unique()), 'target')} × "
        f"{plural(len(p.seeds), 'seed')})",
        summ,
        tf,
        [
            Column("carry-over / best constant", "carry_over_c", fmt=".3f"),
            Column(f"cold, {n_t:,} evals / b.c.", "cold_c", fmt=".3f"),
            Column(f"warm, {n_t:,} evals / b.c.", "warm_c", fmt=".3f"),
            Column(f"cold, {n_s:,} evals / b.c.", "cold_total_c", fmt=".3f"),
            Column("warm < cold", "warm_wins", fmt="", spread=False),
            Column(f"warm < cold at {n_s:,}", "warm_wins_total", fmt="", spread=False),
        ],
        notes=[
            f"Source: the 4-DOF movement learned from scratch for {sc.source_cycles * b:,} "
            f"evaluations (the beginning of the learner's world run of it); each other "
            f"movement then learns {n_t:,} evaluations from its end state. Input: the seed's "
            f"random movement throughout (as in experiments/world/transfer.py).",
            "DTWs are divided by the target's best-constant DTW (b.c.), then the median over "
            "(target, seed) is taken. The carry-over is the carried solution on the new target "
            "before any evaluation (not charged to the budget).",
        ],
        findings=findings,
    )
    return t, tf


def progressive_frame(p: RunPlan, records: dict) -> pd.DataFrame:
    rows = []
    for name in LEARNERS:
        for pair in p.context.pairs:
            for s in p.seeds:
                d = record_of(records, "direct", f"{name}/{pair['name']}", s)
                pr = record_of(records, "progressive", f"{name}/{pair['name']}", s)
                if d is None or pr is None:
                    continue
                dl, last = d["stages"][0], pr["stages"][-1]
                bc = dl["best_constant"]
                rows.append(
                    {
                        "learner": name,
                        "pair": pair["name"],
                        "seed": s,
                        "best_constant": bc,
                        "direct": dl["final"],
                        "progressive": last["final"],
                        "direct_c": ratio(dl["final"], bc),
                        "progressive_c": ratio(last["final"], bc),
                        "last_carry_over_c": ratio(last["carry_over"] or math.nan, bc),
                        "progressive_wins": last["final"] < dl["final"],
                        "evals_direct": dl["n_evals"],
                        "evals_progressive": sum(x["n_evals"] for x in pr["stages"]),
                    }
                )
    return pd.DataFrame(rows)


def progressive_table(p: RunPlan, records: dict) -> tuple[Table | None, pd.DataFrame]:
    pf = progressive_frame(p, records)
    if pf.empty:
        return None, pf
    summ = quartiles(pf, ["learner"], ["direct_c", "progressive_c", "last_carry_over_c"])
    g = pf.groupby("learner", sort=False)
    summ["wins"] = [fmt_wins(g.get_group(n)["progressive_wins"]) for n in summ["learner"]]
    summ["evals"] = [int(g.get_group(n)["evals_direct"].median()) for n in summ["learner"]]
    summ.insert(1, "label", [LABELS[n] for n in summ["learner"]])
    findings = [
        f"For {r['label']}, progressive learning ends lower than direct in {r['wins']} "
        f"(pair, seed) runs; the median DTW is {r['progressive_c']:.3f} times the best "
        f"constant's against {r['direct_c']:.3f} for direct."
        for _, r in summ.iterrows()
    ]
    pairs = ", ".join(x["name"] for x in p.context.pairs)
    columns = [EVALS] + [
        Column(header, col, fmt=".3f")
        for header, col in (
            ("direct / best constant", "direct_c"),
            ("progressive / best constant", "progressive_c"),
            ("last stage's carry-over / b.c.", "last_carry_over_c"),
        )
    ]
    columns.append(Column("progressive < direct", "wins", fmt="", spread=False))
    t = per_learner_table(
        f"compare_{p.context.suite}_progressive",
        f"Progressive against direct learning (Tables 22–23 design), every learner, at equal "
        f"total evaluations ({plural(len(p.context.pairs), 'pair')} × "
        f"{plural(len(p.seeds), 'seed')})",
        summ,
        pf,
        columns,
        notes=[
            f"Pairs (input > target): {pairs}. Progressive: {K_INTERMEDIATE} intermediate "
            f"trajectories by linear interpolation (anmrehab.rehab.progressive), "
            f"{K_INTERMEDIATE + 1} stages of equal budget, each starting from the previous "
            f"stage's end state with the previous stage's output as its input (the paper's "
            f"§4.2.3). Direct: one stage from the input to the target with the whole budget.",
            "Both are scored against the final target, divided by its best-constant DTW.",
        ],
        findings=findings,
    )
    return t, pf
