"""Progressive against adaptive learning, Tables 22–25 (paper §4.2.3).

For each left-arm cluster representative (the paper's: "only ... left arm movements"), its
compensatory → normal task is learned

- **adaptive** (single stage, from scratch): one long direct run of ``scale.direct_cycles``
  cycles. It is read at ``scale.adaptive_cycles`` (the fixed budget, Tables 22–23; its first
  cycles are the Table 12/16 representative run, bit for bit: same stream, same task), where
  :class:`~anmrehab.rehab.progressive.StopRule` would have stopped it (until no improvement,
  Tables 24–25), and at the total cycles any progressive run used (a direct run of the same
  total length);
- **progressive** (the stages of :func:`~anmrehab.rehab.progressive.run_progressive`, K =
  ``scale.stages_k`` intermediate trajectories, as a chain of stages), once with the same
  fixed budget split over the stages and once each stage until no improvement, for every
  ``stage_input`` of the scale (the paper's ``previous_output`` in Tables 22–25; the others
  in an extra table).

All of a representative's runs start from the same random ANM (one generator stream).
"First" is the DTW after the first cycle (for progressive, of stage 1 against path1, as the
paper's progressive rows start from their own First); "after" is the final DTW against the
normal movement. Beside them: the carry-over DTW at every stage start, the best-constant DTW,
cycles and wall time, and in how many seeds each side wins.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from anmrehab.data.trsp import N_POINTS
from anmrehab.experiments.framework.history import at_cycle, stage_history
from anmrehab.experiments.framework.records import record_of
from anmrehab.experiments.framework.result import ExperimentResult
from anmrehab.experiments.framework.spec import PREVIOUS, RunSpec, Stage
from anmrehab.experiments.paper import paper_frame
from anmrehab.experiments.scales import TorontoScale
from anmrehab.experiments.statistics import rate
from anmrehab.experiments.toronto.data import TorontoData
from anmrehab.experiments.toronto.progressive_extra import (
    PAPER_INPUT,
    columns,
    inputs_table,
    notes,
    progressive_bars,
    progressive_curves,
    rule,
    summary,
)
from anmrehab.experiments.toronto.progressive_reading import findings, standing, table_verdict
from anmrehab.experiments.toronto.runs import (
    PROGRESSIVE,
    PROGRESSIVE_TABLES,
    cartesian_spec,
    cluster_range,
    comp,
    keys_as_text,
    norm,
    progressive_tasks,
    representatives,
    stream,
)
from anmrehab.rehab.progressive import interpolate_stages, split_budget, stage_names
from anmrehab.report.document import plural
from anmrehab.report.tables import Table

__all__ = ["EXPERIMENT", "PAPER_TABLES", "specs", "tables"]

EXPERIMENT = PROGRESSIVE
#: (fixed budget, until no improvement) per task.
PAPER_TABLES = PROGRESSIVE_TABLES


def progressive_stages(rep: str, td, k: int, stage_input: str, budget, stop) -> tuple:
    """The K + 1 stages from ``rep``'s compensatory movement towards its normal one, and the
    intermediate targets they use: stage j learns path j (linear interpolation, paper
    §4.2.3) from the compensatory movement (j = 0) or, later, from ``stage_input``; each
    starts from the previous stage's end state. ``budget`` (a total, split over the stages) or
    ``stop`` (each stage until no improvement)."""
    targets = interpolate_stages(td.compensatory[rep], td.normal[rep], k)
    names = stage_names(k)
    traj = {f"{rep}:{names[j]}": targets[j] for j in range(k)}
    target_names = [*traj, norm(rep)]
    cycles = split_budget(budget, k + 1) if stop is None else [stop.max_cycles] * (k + 1)
    stages = []
    for j in range(k + 1):
        if j == 0 or stage_input == "compensatory":
            inp = comp(rep)
        elif stage_input == "previous_output":
            inp = PREVIOUS
        else:  # previous_target
            inp = target_names[j - 1]
        after = None if j == 0 else j - 1
        stages.append(Stage(inp, target_names[j], cycles[j], after, names[j], stop=stop))
    return stages, traj


def specs(data: TorontoData, scale: TorontoScale, seeds: list[int]) -> list[RunSpec]:
    params, k = scale.params(), scale.stages_k
    out = []
    for task in progressive_tasks(data, scale):
        td = data.tasks[task]
        for _, rep in representatives(data, task):
            traj = {comp(rep): td.compensatory[rep], norm(rep): td.normal[rep]}
            direct = [Stage(comp(rep), norm(rep), scale.direct_cycles, label="direct")]
            rng_ = cluster_range(td, rep)
            chains = {
                (si, mode): progressive_stages(rep, td, k, si, budget, stop)
                for si in scale.stage_inputs
                for mode, budget, stop in (
                    ("fixed", scale.adaptive_cycles, None),
                    ("until", None, scale.stop),
                )
            }
            for s in seeds:
                out.append(
                    cartesian_spec(
                        EXPERIMENT,
                        f"{task}.{rep}-direct",
                        s,
                        params,
                        td.bounds,
                        traj,
                        direct,
                        stream=stream(task, rep),
                        output_range=rng_,
                    )
                )
                for (si, mode), (stages, paths) in chains.items():
                    out.append(
                        cartesian_spec(
                            EXPERIMENT,
                            f"{task}.{rep}-progressive-{si}-{mode}",
                            s,
                            params,
                            td.bounds,
                            {**traj, **paths},
                            stages,
                            stream=stream(task, rep),
                            output_range=rng_,
                        )
                    )
    return out


def _rec(records, key, seed):
    return record_of(records, EXPERIMENT, key, seed)


def per_seed(records: dict, data: TorontoData, scale: TorontoScale, seeds: list[int]):
    """One row per (task, representative, seed, stage input, mode, method)."""
    n, stop = scale.adaptive_cycles, scale.stop
    direct_stop = type(stop)(stop.patience, stop.min_improvement, scale.direct_cycles)
    rows = []
    for task in progressive_tasks(data, scale):
        for c, rep in representatives(data, task):
            for s in seeds:
                d = _rec(records, f"{task}.{rep}-direct", s)
                if d is None:
                    continue
                dst = d["stages"][0]
                dh = stage_history(dst)
                bc = dst["best_constant"]
                d_len, d_why = direct_stop.length(dh)
                d_wall = d["timing"]["stage_wall_s"][0] * d_len / len(dh)
                base = {
                    "task": task,
                    "cluster": c,
                    "representative": rep,
                    "seed": s,
                    "best_constant": bc,
                }
                rows.append(
                    {
                        **base,
                        "mode": "fixed",
                        "stage_input": "",
                        "method": "adaptive",
                        "first": dh[0],
                        "after": at_cycle(dst, n),
                        "cycles": n,
                        "wall_time_s": d["timing"]["stage_wall_s"][0] * n / len(dh),
                        "stopped": "budget",
                    }
                )
                rows.append(
                    {
                        **base,
                        "mode": "until",
                        "stage_input": "",
                        "method": "adaptive",
                        "first": dh[0],
                        "after": dh[d_len - 1],
                        "cycles": d_len,
                        "wall_time_s": d_wall,
                        "stopped": d_why,
                    }
                )
                for si in scale.stage_inputs:
                    for mode in ("fixed", "until"):
                        p = _rec(records, f"{task}.{rep}-progressive-{si}-{mode}", s)
                        if p is None:
                            continue
                        sts = p["stages"]
                        total = sum(st["cycles"] for st in sts)
                        row = {
                            **base,
                            "mode": mode,
                            "stage_input": si,
                            "method": "progressive",
                            "first": sts[0]["first"],
                            "after": sts[-1]["final"],
                            "cycles": total,
                            "wall_time_s": sum(p["timing"]["stage_wall_s"]),
                            "stopped": ",".join(st["stopped"] for st in sts),
                            "direct_same_cycles": at_cycle(dst, min(total, len(dh))),
                            "stage_cycles": "/".join(str(st["cycles"]) for st in sts),
                        }
                        for j, st in enumerate(sts[1:], start=2):
                            row[f"carry_over_{j}"] = st["carry_over"]
                            row[f"carry_over_{j}_over_constant"] = (
                                st["carry_over"] / st["best_constant"]
                            )
                        rows.append(row)
    ps = pd.DataFrame(rows)
    if ps.empty:
        return ps
    ps["rate"] = [rate(a, b) for a, b in zip(ps["first"], ps["after"])]
    ps["after_over_constant"] = ps["after"] / ps["best_constant"]
    # who wins, per (task, rep, seed, mode): progressive against the adaptive run of that mode
    # and against a direct run of the same total cycles
    ad = ps[ps["method"] == "adaptive"].set_index(["task", "representative", "seed", "mode"])
    wins, wins_same = [], []
    for _, r in ps.iterrows():
        if r["method"] != "progressive":
            wins.append(np.nan)
            wins_same.append(np.nan)
            continue
        a = ad.loc[(r["task"], r["representative"], r["seed"], r["mode"]), "after"]
        wins.append(bool(r["after"] < a))
        wins_same.append(bool(r["after"] < r["direct_same_cycles"]))
    ps["wins_vs_adaptive"] = wins
    ps["wins_vs_same_cycles"] = wins_same
    return ps


def _paper(table: str) -> pd.DataFrame:
    pf = paper_frame(table)
    return pf.rename(columns={"representative": "paper_representative"})


def tables(
    records: dict, data: TorontoData, scale: TorontoScale, seeds: list[int]
) -> ExperimentResult:
    n, k = scale.adaptive_cycles, scale.stages_k
    ps = per_seed(records, data, scale, seeds)
    out = []
    keys = ["cluster", "representative", "paper_representative", "method"]
    headers = ["cluster", "representative (ours)", "representative (paper)", "learning"]
    for mode_i, mode in enumerate(("fixed", "until")):  # the paper's order: 22, 23, 24, 25
        for task in progressive_tasks(data, scale):
            t_paper = PAPER_TABLES[task][mode_i]
            sel = (
                ps[
                    (ps["task"] == task)
                    & (ps["mode"] == mode)
                    & (ps["stage_input"].isin(["", PAPER_INPUT]))
                ]
                if not ps.empty
                else ps
            )
            summ = (
                summary(sel, ["cluster", "representative", "method"], k)
                if not sel.empty
                else pd.DataFrame(columns=["cluster", "representative", "method"])
            )
            if t_paper is not None:
                summ = summ.merge(_paper(t_paper), on=["cluster", "method"], how="outer")
            else:
                summ["paper_representative"] = ""
            summ = keys_as_text(summ, ["cluster", "representative", "paper_representative"])
            what = (
                f"the same {n} cycles in total"
                if mode == "fixed"
                else "each run until it stops improving"
            )
            tid = f"table{t_paper}" if t_paper else f"toronto_progressive_{task}_{mode}"
            title = (f"Table {t_paper}: " if t_paper else "") + (
                f"adaptive against progressive learning ({task}), {what}"
            )
            out.append(
                Table(
                    tid,
                    title,
                    keys,
                    headers,
                    summ,
                    sel,
                    columns(k, mode, n),
                    (t_paper,) if t_paper else (),
                    notes=notes(mode, n, scale),
                    findings=findings(sel, mode),
                    constant="best_constant",
                    points=N_POINTS,
                    verdict=table_verdict(summ, mode, len(seeds)) if t_paper else None,
                    standing=standing(sel, mode),
                )
            )
    out.append(inputs_table(ps, scale))
    return ExperimentResult(
        name=EXPERIMENT,
        title="Progressive against adaptive learning (Tables 22–25)",
        description=(
            f"The left-arm representatives' compensatory → normal task, learned in one stage "
            f"(adaptive) or through {k} interpolated intermediate trajectories ({k + 1} "
            f"stages, progressive; stage input `{PAPER_INPUT}` as in the paper), under the same "
            f"{n} cycles and each until it stops improving ({rule(scale)}). "
            f"{plural(len(seeds), 'seed').capitalize()}."
        ),
        tables=out,
        figures=[
            progressive_curves(records, data, scale, seeds, beside=_last_paper_table(out)),
            progressive_bars(ps, scale, data, beside=_last_paper_table(out)),
        ],
        discussion=DISCUSSION,
    )


def _last_paper_table(tables) -> str | None:
    ids = [t.id for t in tables if t.paper_tables]
    return ids[-1] if ids else None


DISCUSSION = [
    "The paper does not say how 'until no improvement' was decided, nor the fixed generation "
    "count; our stopping rule and budgets are named parameters of the scale.",
    "With the paper's stage input (the previous stage's learned output), a new input "
    "re-simulates every neuron: the ANM's input acts as a time code, so the carry-over DTW at "
    "each stage start is close to a random start's (compare it with the best-constant DTW). "
    "Keeping the compensatory input (`stage_input=compensatory`) keeps the time code; the "
    "stage-input table shows what that changes.",
    "An 'until done' comparison is only fair next to a direct run of the same total cycles: "
    "the column 'direct run of the same cycles' is that run, read off the long direct run.",
    "Wall times are of this machine, shared with other work; cycles are the reliable measure "
    "of effort (a cycle costs about the same in every run).",
]
