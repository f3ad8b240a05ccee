"""The comparison's final-DTW tables: one row per learner (the headline), the best DTW along
the budget, and the final DTW per task."""

from __future__ import annotations

import math

import pandas as pd

from anmrehab.experiments.compare.context import points
from anmrehab.experiments.compare.learner_tables import EVALS, fmt_wins, per_learner_table, ratio
from anmrehab.experiments.compare.learners import BOUNDS, LABELS, LEARNERS
from anmrehab.experiments.compare.legs import leg_at
from anmrehab.experiments.framework.plan import RunPlan
from anmrehab.experiments.framework.records import record_of
from anmrehab.experiments.statistics import quartiles
from anmrehab.experiments.world import movements as world
from anmrehab.report.document import plural
from anmrehab.report.tables import Column, Table

__all__ = ["CHECKPOINTS", "world_frame", "world_tables"]


def world_frame(p: RunPlan, records: dict) -> pd.DataFrame:
    """One row per (learner, task, seed) of the final-DTW runs: final and at the target
    budget, over the best constant, wall time and evaluations."""
    rows = []
    exp = "world" if p.context.suite == "world" else "direct"
    keys = [c for c in world.combos() if p.scale.combos is None or c in p.scale.combos]
    if p.context.suite != "world":
        keys = [x["name"] for x in p.context.pairs]
    for name in (*LEARNERS, *BOUNDS):
        for k in keys:
            for s in p.seeds:
                rec = record_of(records, exp, f"{name}/{k}", s)
                if rec is None:
                    continue
                leg = rec["stages"][0]
                bc = leg["best_constant"]
                rows.append(
                    {
                        "learner": name,
                        "task": k,
                        "seed": s,
                        "final": leg["final"],
                        "at_target_budget": leg_at(
                            leg, p.scale.target_cycles * p.context.per_cycle
                        ),
                        "best_constant": bc,
                        "final_over_constant": ratio(leg["final"], bc),
                        "n_evals": leg["n_evals"],
                        "budget": leg["budget"],
                        "wall_s": leg["wall_s"],
                        "unreachable": leg["info"].get("unreachable"),
                    }
                )
    return pd.DataFrame(rows)


def _wins_against_anm(wf: pd.DataFrame) -> pd.DataFrame:
    """Per (learner, task, seed): does the ANM end lower, and ANM / learner."""
    anm = wf[wf.learner == "anm"].set_index(["task", "seed"])["final"]
    out = wf.copy()
    idx = list(zip(out.task, out.seed, strict=True))
    out["anm_final"] = [anm.get(i, math.nan) for i in idx]
    out["anm_lower"] = out["anm_final"] < out["final"]
    # ANM / this, where "this" is a learner or a bound above zero (IK and the target reach ~0)
    out["anm_over_learner"] = [
        ratio(a, b) if b > 1e-6 * c else math.nan
        for a, b, c in zip(out["anm_final"], out["final"], out["best_constant"], strict=True)
    ]
    is_anm = out.learner == "anm"
    out.loc[is_anm, "anm_over_learner"] = math.nan
    return out


def world_tables(p: RunPlan, records: dict) -> tuple[list[Table], pd.DataFrame]:
    wf = _wins_against_anm(world_frame(p, records))
    if wf.empty:
        return [], wf
    budget = int(wf["budget"].max())
    names = [n for n in (*LEARNERS, *BOUNDS) if n in set(wf.learner)]
    # the headline: one row per learner
    summ = quartiles(
        wf, ["learner"], ["final", "final_over_constant", "wall_s", "anm_over_learner"]
    )
    g = wf.groupby("learner", sort=False)
    summ["anm_wins"] = [
        "" if n == "anm" else fmt_wins(g.get_group(n)["anm_lower"]) for n in summ["learner"]
    ]
    summ["evals"] = [int(g.get_group(n)["n_evals"].median()) for n in summ["learner"]]
    summ["anm_seed_wins"] = [_seed_wins(wf, n) for n in summ["learner"]]
    summ.insert(1, "label", [LABELS[n] for n in summ["learner"]])
    n_pts = points(p.context.suite)
    head = per_learner_table(
        f"compare_{p.context.suite}_summary",
        f"Final DTW after {budget:,} fitness evaluations, every learner "
        f"({plural(len(p.seeds), 'seed')})",
        summ,
        wf,
        [
            EVALS,
            Column("final DTW", "final", fmt=".3f", dtw=True),
            Column("final / best constant", "final_over_constant", fmt=".3f"),
            Column("ANM / this (per task and seed)", "anm_over_learner", fmt=".2f"),
            Column("ANM lower (task × seed)", "anm_wins", fmt="", spread=False),
            Column("ANM lower (seeds)", "anm_seed_wins", fmt="", spread=False),
            Column("wall time per run, s", "wall_s", fmt=".3f"),
        ],
        notes=[
            "The median and its IQR over every (task, seed); 'ANM / this' > 1 means the ANM ends "
            "higher (worse) than this learner. 'ANM lower (seeds)': seeds whose median over "
            "tasks of final / best constant is lower for the ANM.",
            "Bounds (inverse kinematics, identity, best constant, target) read the target and "
            "make one evaluation; they are floors and checks, not learners.",
            "Final DTW pools tasks of different lengths of path; its cm/pt is the median DTW "
            "over the points of a trajectory.",
        ],
        findings=_world_findings(wf, n_pts),
        points=n_pts,
        standing=_standing(wf),
    )
    # per task: the median final DTW of every learner
    per = quartiles(wf, ["task", "learner"], ["final"])
    wide = per.pivot(index="task", columns="learner", values="final")
    q25 = per.pivot(index="task", columns="learner", values="final_q25")
    q75 = per.pivot(index="task", columns="learner", values="final_q75")
    order = list(dict.fromkeys(wf.task))
    rows = []
    for t in order:
        row = {"task": t, "best_constant": float(wf[wf.task == t]["best_constant"].median())}
        for n in names:
            row[n], row[f"{n}_q25"], row[f"{n}_q75"] = wide.at[t, n], q25.at[t, n], q75.at[t, n]
        rows.append(row)
    tab = pd.DataFrame(rows)
    if p.context.suite == "world":
        tab.insert(1, "movement", [world.label(t) for t in tab["task"]])
        keys, headers = ["movement"], ["target"]
    else:
        keys, headers = ["task"], ["pair"]
    cols = [Column("best constant", "best_constant", fmt=".2f", spread=False, dtw=True)]
    cols += [
        Column(LABELS[n], n, fmt=".2f", dtw=True) for n in names if n not in ("constant", "target")
    ]
    per_task = Table(
        f"compare_{p.context.suite}_tasks",
        f"Final DTW per task after {budget:,} evaluations (median and IQR over seeds)",
        keys,
        headers,
        tab,
        wf[["learner", "task", "seed", "final", "best_constant"]],
        cols,
        notes=[
            "World: the input is the seed's random movement, the target the movement (the "
            "Table 3 design); Toronto: the compensatory movement is the input, the normal one "
            "the target."
        ],
        constant="best_constant",
        points=n_pts,
    )
    budgets = _budget_table(p, records, wf)
    return [head] + ([budgets] if budgets is not None else []) + [per_task], wf


#: Fractions of the world budget at which the budget table reads every learner's curve.
CHECKPOINTS = (1 / 200, 1 / 100, 1 / 40, 1 / 20, 1 / 10, 1 / 4, 1 / 2, 1.0)


def _budget_table(p: RunPlan, records: dict, wf: pd.DataFrame) -> Table | None:
    """Best DTW / best constant at a few evaluation counts: where along the budget each
    learner stands, and in how many (task, seed) pairs the ANM is lower than each."""
    exp = "world" if p.context.suite == "world" else "direct"
    budget = int(wf["budget"].max())
    evals = sorted({max(1, round(f * budget)) for f in CHECKPOINTS})
    rows = []
    for name in LEARNERS:
        for t, s in dict.fromkeys(zip(wf.task, wf.seed, strict=True)):
            rec = record_of(records, exp, f"{name}/{t}", s)
            if rec is None:
                continue
            leg = rec["stages"][0]
            row = {"learner": name, "task": t, "seed": s}
            for e in evals:
                row[f"e{e}"] = ratio(leg_at(leg, e), leg["best_constant"])
            rows.append(row)
    per = pd.DataFrame(rows)
    if per.empty:
        return None
    cols = [f"e{e}" for e in evals]
    summ = quartiles(per, ["learner"], cols)
    anm = per[per.learner == "anm"].set_index(["task", "seed"])
    lines = []
    for name in LEARNERS[1:]:
        x = per[per.learner == name].set_index(["task", "seed"])
        both = anm.index.intersection(x.index)
        wins = [f"{int((anm.loc[both, c] < x.loc[both, c]).sum())}" for c in cols]
        steps = ", ".join(f"{w} after {e:,}" for w, e in zip(wins, evals, strict=True))
        lines.append(
            f"Against {LABELS[name]}, the ANM is lower in this many of the {len(both)} (task, "
            f"seed) pairs: {steps} evaluations."
        )
    summ.insert(1, "label", [LABELS[n] for n in summ["learner"]])
    return per_learner_table(
        f"compare_{p.context.suite}_budgets",
        "Best DTW / best constant along the budget (median and IQR over task and seed)",
        summ,
        per,
        [Column(f"{e:,} evals", f"e{e}", fmt=".3f") for e in evals],
        notes=[
            f"Read from the same runs as the final-DTW table ({budget:,} evaluations each); "
            f"{p.context.per_cycle} evaluations are one ANM cycle."
        ],
        findings=lines,
    )


def _seed_wins(wf: pd.DataFrame, name: str) -> str:
    """Seeds where the ANM's median (over tasks) of final / best constant is the lower."""
    if name == "anm":
        return ""
    per = wf.groupby(["learner", "seed"])["final_over_constant"].median()
    seeds = sorted(set(wf[wf.learner == name].seed) & set(wf[wf.learner == "anm"].seed))
    return fmt_wins([per[("anm", s)] < per[(name, s)] for s in seeds])


def _world_findings(wf: pd.DataFrame, n_pts: int) -> list[str]:
    anm = wf[wf.learner == "anm"]
    if anm.empty:
        return []
    return [
        f"The ANM ends at a median final DTW of {anm['final'].median():.3f} "
        f"({100 * anm['final'].median() / n_pts:.1f} cm a point), "
        f"{anm['final_over_constant'].median():.3f} times the best constant's.",
        *[s[0].upper() + s[1:] for s in _standing(wf)],
    ]


def _standing(wf: pd.DataFrame) -> list[str]:
    """Where the ANM stands against each learner and bound, as sentences."""
    out = []
    for n in (*LEARNERS[1:], *BOUNDS[:2]):
        x = wf[wf.learner == n]
        if x.empty or (wf.learner == "anm").sum() == 0:
            continue
        r = x["anm_over_learner"].median()
        how = (
            f"; the ANM's final DTW is a median {r:.2f} times {LABELS[n]}'s"
            if math.isfinite(r)
            else ""
        )
        out.append(
            f"against {LABELS[n]}, the ANM ends lower in {fmt_wins(x['anm_lower'])} "
            f"(task, seed) pairs{how}."
        )
    return out
