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
(:func:`anmrehab.plan.source.trsp.learner_bounds`).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from anmrehab.experiments.framework.history import at_cycle
from anmrehab.experiments.framework.records import record_of
from anmrehab.experiments.framework.result import ExperimentResult
from anmrehab.experiments.framework.spec import RunSpec, Stage
from anmrehab.experiments.scales import TorontoScale
from anmrehab.experiments.statistics import rate
from anmrehab.experiments.toronto.adaptive_summary import (
    adaptive_bars,
    adaptive_curves,
    bounds_table,
    summary_table,
)
from anmrehab.experiments.toronto.adaptive_tables import member_table, rep_table
from anmrehab.experiments.toronto.data import TorontoData
from anmrehab.experiments.toronto.matching import dendrograms
from anmrehab.experiments.toronto.runs import (
    ADAPTIVE,
    ADAPTIVE_TABLES,
    cartesian_spec,
    cluster_range,
    comp,
    norm,
    rep_key,
    stream,
)
from anmrehab.experiments.transfer_effect import transfer_columns
from anmrehab.metrics import dtw
from anmrehab.report.document import plural

__all__ = ["EXPERIMENT", "PAPER_TABLES", "specs", "tables"]

EXPERIMENT = ADAPTIVE
#: (representatives' table, members' table) per task.
PAPER_TABLES = ADAPTIVE_TABLES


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
            rng_ = cluster_range(td, rep)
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
                        output_range=rng_,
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
                        output_range=rng_,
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
                            output_range=rng_,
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


def tables(
    records: dict, data: TorontoData, scale: TorontoScale, seeds: list[int]
) -> ExperimentResult:
    n = scale.adaptive_cycles
    reps, mems = per_seed(records, data, scale, seeds)
    out_tables = []
    for task, (t_rep, t_mem) in PAPER_TABLES.items():
        if task not in data.tasks:
            continue
        td = data.tasks[task]
        out_tables.append(rep_table(task, td, reps, t_rep, n, seeds))
        out_tables.append(member_table(task, td, mems, t_mem, n, seeds))
    out_tables.insert(0, summary_table(reps, mems, n))
    out_tables.append(bounds_table(reps, data, n))
    what = (
        f"Per movement and arm, the healthy participants' normal movements are clustered "
        f"(Fig. 12); each cluster's representative learns its LnFwr compensatory → normal "
        f"movement from scratch for {n} cycles, and each other member learns its own with "
        f"and without the representative's state. {plural(len(seeds), 'seed')}; bounds: "
        f"`{data.bounds_scope}`."
    )
    figures = [
        adaptive_curves(records, data, scale, seeds),
        adaptive_bars(reps, mems),
        *dendrograms(data),
    ]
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
