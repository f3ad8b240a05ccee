"""Transfer learning, Table 8 (§4.1.3): start a movement from a trained state, or from scratch.

The source [default; the paper does not name it, but Table 8 lists every movement except the
4-DOF one] is the 4-DOF movement learned from scratch for ``scale.transfer_source_cycles``
cycles. One run per seed: the source stage, then one branch per target movement that starts
from the source's end state and learns ``scale.transfer_cycles`` (800) cycles. The input is the
seed's random movement throughout, as in Table 3, and the source stage uses the RNG stream of
the Table 3 run of the 4-DOF movement, so it is that run's first cycles, bit for bit.

"Without TL" is the Table 3 run of the target (same input, from scratch); the paper's own
"without TL" columns equal its Table 3 values. Beside the paper's columns (DTW at cycles 1 and
800 and the rates between them) we show what a transfer is worth (docs/model.md §8):

- the carry-over DTW (the transferred elite on the target before any cycle) and the
  best-constant DTW of the target;
- a from-scratch run of as many cycles as source and target together (the Table 3 run at
  cycle source + target);
- in how many seeds transfer wins against each.
"""

from __future__ import annotations

import pandas as pd

from anmrehab.experiments.curves import band
from anmrehab.experiments.framework.history import stage_history
from anmrehab.experiments.framework.records import record_of
from anmrehab.experiments.framework.result import ExperimentResult
from anmrehab.experiments.framework.spec import RunSpec, Stage
from anmrehab.experiments.paper import paper_frame
from anmrehab.experiments.scales import WorldScale
from anmrehab.experiments.statistics import summarise
from anmrehab.experiments.transfer_effect import (
    TRANSFER_MEASURES,
    transfer_columns,
    transfer_standing,
    transfer_wins,
)
from anmrehab.experiments.verdicts import same_winner, verdict, within_spread
from anmrehab.experiments.world import movements as world
from anmrehab.experiments.world import perpetual
from anmrehab.metrics import dtw
from anmrehab.report.document import plural
from anmrehab.report.figures import BarFigure, BarSeries, CurveFigure, Panel
from anmrehab.report.tables import Column, Table

__all__ = ["EXPERIMENT", "SOURCE", "specs", "tables"]

EXPERIMENT = "transfer"
SOURCE = world.ALL4
MEASURES = TRANSFER_MEASURES

DISCUSSION = [
    "The paper's 'without TL' columns are its Table 3 runs: its 'without TL at cycle 800' "
    "equals Table 3's 'at cycle 600', row by row. We read our Table 3 runs at cycles 1 and 800.",
    "The paper does not name the source. Table 8 lists every movement but the 4-DOF one, so we "
    "transfer from it, after 800 cycles at paper scale (our choice).",
    "The input is the same before and after the switch, so the transferred elite keeps "
    "producing the source's output. Its carry-over and cycle-1 DTWs track the distance between "
    "the two targets. Targets close to the 4-DOF movement start lower; in the paper these are "
    "the targets with up-lift.",
    "At cycle 800 the fair baseline is a from-scratch run with as many cycles in total "
    "(source + target); see that column and the win counts.",
]


def targets(scale: WorldScale) -> list[str]:
    return [c for c in perpetual.targets(scale) if c != SOURCE]


def specs(scale: WorldScale, seeds: list[int]) -> list[RunSpec]:
    params = scale.params()
    stages = [Stage(world.RANDOM, SOURCE, scale.transfer_source_cycles, label=SOURCE)]
    stages += [
        Stage(world.RANDOM, c, scale.transfer_cycles, after=0, label=c) for c in targets(scale)
    ]
    return [
        RunSpec(
            EXPERIMENT,
            f"from-{SOURCE}",
            s,
            tuple(stages),
            params,
            stream=f"{perpetual.EXPERIMENT}/{SOURCE}",
        )
        for s in seeds
    ]


def per_seed(records: dict, scale: WorldScale, seeds: list[int]) -> pd.DataFrame:
    n, total = scale.transfer_cycles, scale.transfer_source_cycles + scale.transfer_cycles
    rows = []
    for s in seeds:
        rec = record_of(records, EXPERIMENT, f"from-{SOURCE}", s)
        if rec is None:
            continue
        src = rec["stages"][0]
        for st in rec["stages"][1:]:
            c = st["target"]
            w1 = perpetual.at(records, c, s, 1)
            wn = perpetual.at(records, c, s, n)
            wt = perpetual.at(records, c, s, total)
            rows.append(
                {
                    "target": c,
                    "seed": s,
                    "source_final": src["final"],
                    "best_constant": st["best_constant"],
                    **transfer_columns(w1, wn, wt, st),
                    "with_n_over_constant": st["final"] / st["best_constant"],
                }
            )
    return pd.DataFrame(rows)


def tables(records: dict, scale: WorldScale, seeds: list[int]) -> ExperimentResult:
    n, src_n = scale.transfer_cycles, scale.transfer_source_cycles
    total = src_n + n
    ps = per_seed(records, scale, seeds)
    if ps.empty:
        ps = pd.DataFrame(
            columns=["target", "seed", *MEASURES, "best_constant", "wins_1", "wins_n", "wins_total"]
        )
    summ = summarise(ps, ["target"], MEASURES)
    if not summ.empty:
        g = ps.groupby("target", sort=False)
        summ["best_constant"] = g["best_constant"].first().values
        summ["target_distance"] = [
            dtw(world.points(SOURCE), world.points(c)) for c in summ["target"]
        ]
        for w in ("wins_1", "wins_n", "wins_total"):
            summ[w] = [f"{int(v.sum())}/{len(v)}" for _, v in g[w]]
    summ = summ.merge(paper_frame("8"), on="target", how="left")
    summ.insert(1, "movement", [world.label(c) for c in summ["target"]])
    cols = [
        Column("without TL, cycle 1", "without_1", "paper_without_tl_1", dtw=True, detail=True),
        Column("carry-over DTW", "carry_over", dtw=True, detail=True),
        Column("with TL, cycle 1", "with_1", "paper_with_tl_1", dtw=True, detail=True),
        Column("rate at cycle 1, %", "rate_1", "paper_improvement_rate_1_pct", fmt=".1f"),
        Column(
            f"without TL, cycle {n}",
            "without_n",
            "paper_without_tl_800",
            paper_header="without TL, cycle 800",
            dtw=True,
            detail=True,
        ),
        Column(
            f"with TL, cycle {n}",
            "with_n",
            "paper_with_tl_800",
            paper_header="with TL, cycle 800",
            dtw=True,
            paper_detail=True,
        ),
        Column(
            f"rate at cycle {n}, %",
            "rate_n",
            "paper_improvement_rate_800_pct",
            fmt=".1f",
            paper_header="rate at cycle 800, %",
        ),
        Column("DTW(source, target)", "target_distance", spread=False, dtw=True, detail=True),
        Column("TL wins at 1", "wins_1", spread=False, fmt="", detail=True),
        Column(f"TL wins at {n}", "wins_n", spread=False, fmt=""),
        Column(f"TL wins against {total} from scratch", "wins_total", spread=False, fmt=""),
        Column(f"from scratch, cycle {total}", "scratch_total", dtw=True, detail=True),
        Column(f"rate against {total} from scratch, %", "rate_total", fmt=".1f", detail=True),
        Column("best-constant DTW", "best_constant", spread=False, dtw=True, detail=True),
    ]
    t8 = Table(
        "table8",
        f"Table 8: with against without transfer learning (source: the 4-DOF "
        f"movement after {src_n} cycles)",
        ["movement"],
        ["target"],
        summ,
        ps,
        cols,
        ("8",),
        notes=[
            "Ours: the median across seeds and its IQR; rates are per seed, (without − with) / "
            "without × 100 (Eq. 4), then the median.",
            "Without TL: the Table 3 run of the target (same input, from scratch). With TL: "
            f"from the 4-DOF source's state after {src_n} cycles.",
            "Carry-over DTW: the transferred elite on the target before any cycle; "
            "DTW(source, target): the distance between the two targets, which the carry-over "
            "tracks when the input stays the same.",
            f"From scratch, cycle {total}: a run with as many cycles as source and target "
            "together; 'TL wins' counts the seeds where the transferred run is lower.",
        ],
        findings=_findings(summ, ps, n, total),
        constant="best_constant",
        points=world.N_POINTS,
        verdict=verdict(
            f"improvement rates of TL at cycles 1 and {n}, and whether TL wins",
            within_spread(
                summ,
                "rate_1",
                "paper_improvement_rate_1_pct",
                len(seeds),
                "rate at cycle 1",
                "movements",
            ),
            within_spread(
                summ,
                "rate_n",
                "paper_improvement_rate_800_pct",
                len(seeds),
                f"rate at cycle {n}",
                "movements",
            ),
            same_winner(
                summ.get("rate_n", []),
                summ.get("paper_improvement_rate_800_pct", []),
                f"TL wins or loses at cycle {n}",
                "movements",
            ),
        )
        if not summ.empty
        else None,
        standing=_standing(ps, total),
    )
    return ExperimentResult(
        discussion=DISCUSSION,
        name=EXPERIMENT,
        title="Transfer learning (Table 8)",
        description=(
            f"The 4-DOF movement is learned for {src_n} cycles; its state then starts each of "
            f"the other {len(summ)} movements, which learn {n} cycles. The same input (the "
            f"seed's random movement) throughout; {plural(len(seeds), 'seed')}."
        ),
        tables=[t8],
        figures=[_curves(records, scale, seeds, summ), _bars(summ, n, total)],
    )


def _findings(summ: pd.DataFrame, ps: pd.DataFrame, n: int, total: int) -> list[str]:
    if summ.empty:
        return []
    out = [
        transfer_wins(ps, n, total, "(target, seed) pairs"),
        f"The median rate at cycle 1 is {summ['rate_1'].median():.1f} % for us and "
        f"{summ['paper_improvement_rate_1_pct'].median():.1f} % in the paper; at cycle {n}, "
        f"{summ['rate_n'].median():.1f} % for us and "
        f"{summ['paper_improvement_rate_800_pct'].median():.1f} % in the paper.",
    ]
    if len(summ) >= 3:
        rho = summ[["carry_over", "target_distance"]].rank().corr().iloc[0, 1]
        rho_p = summ[["with_1", "paper_with_tl_1"]].dropna().rank().corr().iloc[0, 1]
        out.append(
            f"The carry-over DTW follows the distance between the two targets (rank "
            f"correlation {rho:.2f}); our with-TL DTW at cycle 1 ranks the targets as the "
            f"paper's does with a rank correlation of {rho_p:.2f}."
        )
    return out


def _standing(ps: pd.DataFrame, total: int) -> list[str]:
    against = f"a run from scratch with as many cycles in total ({total})"
    return transfer_standing(ps, against, "(target, seed) pairs")


def _curves(records, scale: WorldScale, seeds, summ) -> CurveFigure:
    n, total = scale.transfer_cycles, scale.transfer_source_cycles + scale.transfer_cycles
    panels = []
    for c, bc in zip(summ["target"], summ["best_constant"], strict=True):
        with_h, without_h = [], []
        for s in seeds:
            rec = record_of(records, EXPERIMENT, f"from-{SOURCE}", s)
            prec = record_of(records, perpetual.EXPERIMENT, c, s)
            if rec is None or prec is None:
                continue
            st = next(x for x in rec["stages"][1:] if x["target"] == c)
            with_h.append(stage_history(st))
            without_h.append(stage_history(prec["stages"][0])[:total])
        if with_h:
            panels.append(
                Panel(
                    world.label(c),
                    [
                        band(with_h, "with TL (from the 4-DOF state)", color="#d62728"),
                        band(without_h, "without TL (from scratch)", color="#1f77b4"),
                    ],
                    hlines=[(bc, "best-constant DTW")],
                    vlines=[(n, f"cycle {n}")],
                )
            )
    return CurveFigure(
        "table8_curves",
        "Table 8: learning curves with and without transfer (median and IQR over seeds)",
        panels,
        ncols=4,
        caption=f"Red: from the source's state; blue: from scratch, shown to "
        f"cycle {total} (= source + target cycles). DTW per point, cm.",
        ylabel="best DTW per point, cm",
        table="table8",
        y_factor=100 / world.N_POINTS,
    )


def _bars(summ, n: int, total: int) -> BarFigure:
    def s(col, label, color):
        return BarSeries(
            label,
            summ[col].to_numpy(float),
            summ[f"{col}_q25"].to_numpy(float),
            summ[f"{col}_q75"].to_numpy(float),
            color=color,
        )

    return BarFigure(
        "table8_bars",
        f"Table 8: DTW at cycle {n}, with and without transfer",
        [world.label(c) for c in summ["target"]],
        [
            s("without_n", f"without TL, cycle {n}", "#1f77b4"),
            s("with_n", f"with TL, cycle {n}", "#d62728"),
            s("scratch_total", f"from scratch, cycle {total}", "#7f7f7f"),
        ],
        ylabel="best DTW per point, cm",
        markers=[(summ["best_constant"].to_numpy(float), "best-constant DTW")],
        caption="Median with IQR whiskers over seeds, as DTW per point (cm); black ticks: the "
        "best-constant DTW of the target.",
        table="table8",
        y_factor=100 / world.N_POINTS,
    )
