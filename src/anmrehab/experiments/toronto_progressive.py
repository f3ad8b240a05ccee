"""Progressive against adaptive learning, Tables 22–25 (paper §4.2.3; SPEC §4 Toronto).

For each left-arm cluster representative (the paper's: "only ... left arm movements"), its
compensatory → normal task is learned

- **adaptive** (single stage, from scratch): one long direct run of ``scale.direct_cycles``
  cycles. It is read at ``scale.adaptive_cycles`` (the fixed budget, Tables 22–23; its first
  cycles are the Table 12/16 representative run, bit for bit: same stream, same task), where
  :class:`~anmrehab.rehab.progressive.StopRule` would have stopped it (until no improvement,
  Tables 24–25), and at the total cycles any progressive run used (a direct run of the same
  total length);
- **progressive** (:func:`~anmrehab.rehab.progressive.run_progressive`, K = ``scale.stages_k``
  intermediate trajectories), once with the same fixed budget split over the stages and once
  each stage until no improvement, for every ``stage_input`` of the scale (the paper's
  ``previous_output`` in Tables 22–25; the others in an extra table).

All of a representative's runs start from the same random ANM (one generator stream).
"First" is the DTW after the first cycle (for progressive, of stage 1 against path1, as the
paper's progressive rows start from their own First); "after" is the final DTW against the
normal movement. Beside them: the carry-over DTW at every stage start, the best-constant DTW,
cycles and wall time, and in how many seeds each side wins.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from anmrehab.experiments.common import ExperimentResult, band, paper_frame, rate, summarise
from anmrehab.experiments.runs import at_cycle, stage_history
from anmrehab.experiments.toronto import (
    ProgressiveSpec,
    TorontoData,
    TorontoScale,
    TStage,
    make_spec,
)
from anmrehab.experiments.toronto_adaptive import comp, keys_as_text, norm, stream
from anmrehab.report.figures import BarFigure, BarSeries, CurveFigure, Panel
from anmrehab.report.tables import Column, Table

__all__ = ["EXPERIMENT", "PAPER_TABLES", "specs", "tables"]

EXPERIMENT = "toronto_progressive"
#: (fixed budget, until no improvement) per task.
PAPER_TABLES = {
    "Fwr_Bck_L": ("22", "24"),
    "Sd2Sd_Bck_L": ("23", "25"),
    "Fwr_Bck_R": (None, None),
    "Sd2Sd_Bck_R": (None, None),
}
PAPER_INPUT = "previous_output"


def _tasks(data: TorontoData, scale: TorontoScale) -> list[str]:
    return [t for t, td in data.tasks.items() if td.side in scale.progressive_sides]


def _reps(data: TorontoData, task: str) -> list[tuple[int, str]]:
    return [(c, rep) for c, (rep, _) in data.tasks[task].members().items()]


def specs(data: TorontoData, scale: TorontoScale, seeds: list[int]) -> list:
    params, k = scale.params(), scale.stages_k
    out = []
    for task in _tasks(data, scale):
        td = data.tasks[task]
        for _, rep in _reps(data, task):
            traj = {comp(rep): td.compensatory[rep], norm(rep): td.normal[rep]}
            for s in seeds:
                out.append(
                    make_spec(
                        EXPERIMENT,
                        f"{task}.{rep}-direct",
                        s,
                        params,
                        td.bounds,
                        traj,
                        stages=[TStage(comp(rep), norm(rep), scale.direct_cycles, label="direct")],
                        stream=stream(task, rep),
                    )
                )
                for si in scale.stage_inputs:
                    for mode, budget, stop in (
                        ("fixed", scale.adaptive_cycles, None),
                        ("until", None, scale.stop),
                    ):
                        out.append(
                            make_spec(
                                EXPERIMENT,
                                f"{task}.{rep}-progressive-{si}-{mode}",
                                s,
                                params,
                                td.bounds,
                                traj,
                                stream=stream(task, rep),
                                progressive=ProgressiveSpec(
                                    comp(rep), norm(rep), k, si, budget, stop
                                ),
                            )
                        )
    return out


def _rec(records, key, seed):
    return records.get(f"{EXPERIMENT}/{key}.s{seed}")


def _concat(rec) -> np.ndarray:
    return np.concatenate([stage_history(st) for st in rec["stages"]])


def per_seed(records: dict, data: TorontoData, scale: TorontoScale, seeds: list[int]):
    """One row per (task, representative, seed, stage input, mode, method)."""
    n, stop = scale.adaptive_cycles, scale.stop
    direct_stop = type(stop)(stop.patience, stop.min_improvement, scale.direct_cycles)
    rows = []
    for task in _tasks(data, scale):
        for c, rep in _reps(data, task):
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


MEASURES = [
    "first",
    "after",
    "rate",
    "after_over_constant",
    "cycles",
    "wall_time_s",
    "direct_same_cycles",
]


def _summary(ps: pd.DataFrame, keys: list[str], k: int) -> pd.DataFrame:
    carry = [f"carry_over_{j}" for j in range(2, k + 2)]
    carry += [f"{c}_over_constant" for c in carry]
    measures = MEASURES + [c for c in carry if c in ps.columns]
    summ = summarise(ps, keys, measures)
    g = ps.groupby(keys, sort=False)
    summ["best_constant"] = g["best_constant"].median().values
    for w in ("wins_vs_adaptive", "wins_vs_same_cycles"):
        summ[w] = [
            f"{int(v.dropna().sum())}/{len(v.dropna())}" if v.notna().any() else "" for _, v in g[w]
        ]
    return summ


def _paper(table: str) -> pd.DataFrame:
    pf = paper_frame(table)
    return pf.rename(columns={"representative": "paper_representative"})


def _columns(k: int, mode: str, n: int) -> list[Column]:
    cols = [
        Column("first DTW", "first", "paper_first", paper_header="First"),
        Column("DTW after (to the normal movement)", "after", "paper_after", paper_header="After"),
        Column("improvement rate, %", "rate", "paper_improvement_rate_pct", fmt=".1f"),
        Column("after / best constant", "after_over_constant"),
        Column("cycles", "cycles", fmt=".0f"),
        Column("wall time, s", "wall_time_s"),
    ]
    cols += [Column(f"carry-over DTW at stage {j}", f"carry_over_{j}") for j in range(2, k + 2)]
    if mode == "until":
        cols.append(Column("direct run of the same cycles", "direct_same_cycles"))
        cols.append(
            Column(
                "progressive lower than same-cycles direct",
                "wins_vs_same_cycles",
                spread=False,
                fmt="",
            )
        )
    cols.append(
        Column(
            "progressive lower than adaptive"
            if mode == "fixed"
            else "progressive lower than adaptive (until done)",
            "wins_vs_adaptive",
            spread=False,
            fmt="",
        )
    )
    cols.append(Column("best-constant DTW", "best_constant", spread=False))
    return cols


def tables(
    records: dict, data: TorontoData, scale: TorontoScale, seeds: list[int]
) -> ExperimentResult:
    n, k = scale.adaptive_cycles, scale.stages_k
    ps = per_seed(records, data, scale, seeds)
    out = []
    keys = ["cluster", "representative", "paper_representative", "method"]
    headers = ["cluster", "representative (ours)", "representative (paper)", "learning"]
    for task in _tasks(data, scale):
        for mode, t_paper in zip(("fixed", "until"), PAPER_TABLES[task], strict=True):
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
                _summary(sel, ["cluster", "representative", "method"], k)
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
                    _columns(k, mode, n),
                    (t_paper,) if t_paper else (),
                    notes=_notes(mode, n, scale),
                    findings=_findings(sel, mode),
                )
            )
    out.append(_inputs_table(ps, scale))
    return ExperimentResult(
        name=EXPERIMENT,
        title="Progressive against adaptive learning (Tables 22–25)",
        description=(
            f"The left-arm representatives' compensatory → normal task, learned in one stage "
            f"(adaptive) or through {k} interpolated intermediate trajectories ({k + 1} "
            f"stages, progressive; stage input `{PAPER_INPUT}` as in the paper), under the same "
            f"{n} cycles and each until it stops improving ({_rule(scale)}). {len(seeds)} "
            f"seeds."
        ),
        tables=out,
        figures=[_curves(records, data, scale, seeds), _bars(ps, scale)],
        discussion=DISCUSSION,
    )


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


def _rule(scale: TorontoScale) -> str:
    st = scale.stop
    return (
        f"stop when the best DTW improved by ≤ {100 * st.min_improvement:g} % over "
        f"{st.patience} cycles, at most {st.max_cycles} cycles a stage"
    )


def _notes(mode: str, n: int, scale: TorontoScale) -> list[str]:
    out = [
        "Ours: median [q25–q75] across seeds. First: after the first cycle (progressive: of "
        "stage 1, against path1); after: the final DTW against the normal movement; rate: "
        "(first − after) / first (Eq. 4).",
        "Carry-over DTW at stage j: the previous stage's elite on stage j's task before any "
        "cycle (SPEC §1.4).",
    ]
    if mode == "fixed":
        out.append(
            f"Adaptive: the direct run at cycle {n} (= the Table 12/16 representative "
            f"run); progressive: {n} cycles split over the stages."
        )
    else:
        out.append(
            f"Until no improvement: {_rule(scale)} (the adaptive run: the same rule on "
            f"its single stage, at most {scale.direct_cycles} cycles)."
        )
    out.append(
        "Wall time: progressive, the sum of its stages; adaptive, the long direct run's time "
        "scaled to the cycles it is read at. Both on a shared machine: compare cycles."
    )
    out.append(
        "The paper's rows are joined by cluster number; on synthetic data the "
        "representatives differ."
    )
    return out


def _findings(sel: pd.DataFrame, mode: str) -> list[str]:
    if sel.empty:
        return []
    p = sel[sel["method"] == "progressive"]
    a = sel[sel["method"] == "adaptive"]
    if p.empty:
        return []
    out = [
        f"Progressive is lower than adaptive in {int(p['wins_vs_adaptive'].sum())}/{len(p)} "
        f"(representative, seed) pairs; median after: adaptive {a['after'].median():.3f}, "
        f"progressive {p['after'].median():.3f}."
    ]
    if mode == "until":
        ratio = (p["cycles"].to_numpy() / a["cycles"].to_numpy()) if len(a) == len(p) else []
        out.append(
            f"Cycles used: adaptive median {a['cycles'].median():.0f}, progressive "
            f"{p['cycles'].median():.0f}"
            + (f" ({np.median(ratio):.2f}× per pair)" if len(ratio) else "")
            + f"; against a direct run of the same cycles, progressive is lower in "
            f"{int(p['wins_vs_same_cycles'].sum())}/{len(p)}."
        )
    return out


def _inputs_table(ps: pd.DataFrame, scale: TorontoScale) -> Table:
    k = scale.stages_k
    sel = ps[ps["method"] == "progressive"] if not ps.empty else ps
    keys = ["task", "mode", "stage_input"]
    summ = _summary(sel, keys, k) if not sel.empty else pd.DataFrame(columns=keys)
    cols = [
        Column("DTW after (to the normal movement)", "after"),
        Column("after / best constant", "after_over_constant"),
        Column("cycles", "cycles", fmt=".0f"),
    ]
    for j in range(2, k + 2):
        cols.append(
            Column(f"carry-over at stage {j} / best constant", f"carry_over_{j}_over_constant")
        )
    cols += [
        Column("lower than adaptive", "wins_vs_adaptive", spread=False, fmt=""),
        Column("lower than same-cycles direct", "wins_vs_same_cycles", spread=False, fmt=""),
    ]
    return Table(
        "toronto_stage_inputs",
        "What later stages take as input (ours; the paper uses the "
        "previous stage's learned output)",
        keys,
        ["task", "budget", "stage input"],
        summ,
        sel,
        cols,
        (),
        notes=[
            "previous_output: the previous stage's learned trajectory (the paper's); "
            "compensatory: the first input kept; previous_target: the previous stage's target.",
            "A carry-over near or above 1 × the best constant is no better than a flat line: "
            "little of the previous stage survives the switch.",
        ],
    )


def _pad(h: np.ndarray, n: int) -> np.ndarray:
    return np.concatenate([h, np.full(n - len(h), h[-1])]) if len(h) < n else h[:n]


def _curves(records, data, scale: TorontoScale, seeds) -> CurveFigure:
    n = scale.adaptive_cycles
    panels = []
    for task in _tasks(data, scale):
        for _, rep in _reps(data, task):
            d_h, f_h, u_h, bcs, totals = [], [], [], [], []
            for s in seeds:
                d = _rec(records, f"{task}.{rep}-direct", s)
                f = _rec(records, f"{task}.{rep}-progressive-{PAPER_INPUT}-fixed", s)
                u = _rec(records, f"{task}.{rep}-progressive-{PAPER_INPUT}-until", s)
                if d is None or f is None or u is None:
                    continue
                d_h.append(stage_history(d["stages"][0]))
                f_h.append(_concat(f))
                fixed = f
                u_h.append(_concat(u))
                totals.append(len(u_h[-1]))
                bcs.append(d["stages"][0]["best_constant"])
            if not d_h:
                continue
            span = int(max(max(totals), n) * 1.1)
            bands = [
                band([h[:span] for h in d_h], "adaptive (one stage)", color="#1f77b4"),
                band(f_h, f"progressive, {n} cycles", color="#ff7f0e"),
                band(
                    [_pad(h, span) for h in u_h],
                    "progressive, until no improvement",
                    color="#d62728",
                ),
            ]
            cuts = np.cumsum([st["cycles"] for st in fixed["stages"][:-1]])
            panels.append(
                Panel(
                    f"{task} {rep}",
                    bands,
                    hlines=[(float(np.median(bcs)), "best-constant DTW")],
                    vlines=[(float(c), "stage boundary (fixed budget)") for c in cuts]
                    + [(float(np.median(totals)), "progressive until done ends (median)")],
                )
            )
    return CurveFigure(
        "toronto_progressive_curves",
        "Tables 22–25: learning curves, adaptive against progressive (median and IQR over seeds)",
        panels,
        ncols=3,
        caption="Progressive curves are against each stage's own target (path1, path2, normal), "
        "so they jump at stage boundaries; the adaptive curve is against the normal movement "
        "throughout.",
    )


def _bars(ps: pd.DataFrame, scale: TorontoScale) -> BarFigure:
    sel = ps[ps["stage_input"].isin(["", PAPER_INPUT])] if not ps.empty else ps
    groups = (
        sorted({f"{t} {r}" for t, r in zip(sel["task"], sel["representative"])})
        if not sel.empty
        else []
    )

    def series(method, mode, col, label, color):
        vals = []
        for g in groups:
            t, r = g.split(" ")
            v = sel[
                (sel["task"] == t)
                & (sel["representative"] == r)
                & (sel["method"] == method)
                & (sel["mode"] == mode)
            ][col].dropna()
            vals.append(np.quantile(v, [0.25, 0.5, 0.75]) if len(v) else [np.nan] * 3)
        v = np.array(vals, dtype=float).reshape(-1, 3)
        return BarSeries(label, v[:, 1], v[:, 0], v[:, 2], color=color)

    n = scale.adaptive_cycles
    return BarFigure(
        "toronto_progressive_bars",
        "Tables 22–25: final DTW against the normal movement",
        groups,
        [
            series("adaptive", "fixed", "after", f"adaptive, {n} cycles", "#1f77b4"),
            series("progressive", "fixed", "after", f"progressive, {n} cycles", "#ff7f0e"),
            series("adaptive", "until", "after", "adaptive, until done", "#aec7e8"),
            series("progressive", "until", "after", "progressive, until done", "#d62728"),
            series(
                "progressive",
                "until",
                "direct_same_cycles",
                "direct, as many cycles as progressive until done",
                "#7f7f7f",
            ),
        ],
        ylabel="best DTW (m)",
        caption="Median with IQR whiskers over seeds.",
    )
