"""The figures of Tables 4–7: the first stage's learning curves, the chains end to end, and
the grids of Tables 6 and 7 beside the paper's."""

from __future__ import annotations

import numpy as np
import pandas as pd

from anmrehab.experiments.curves import band, first_stage_panel
from anmrehab.experiments.framework.history import stage_history
from anmrehab.experiments.framework.records import record_of
from anmrehab.experiments.world import movements as world
from anmrehab.report.figures import CurveFigure, Grid, HeatmapFigure, Panel
from anmrehab.report.tables import format_cell

__all__ = [
    "ADAPTIVE",
    "chain_curves",
    "first_stage_curves",
    "grid_figure",
    "grid_values",
    "rank_grids",
    "rank_heatmap",
]

#: The experiment's name (its records' folder).
ADAPTIVE = "adaptive"


def first_stage_curves(records, seeds, triples, c) -> CurveFigure:
    panels = [
        first_stage_panel(records, ADAPTIVE, t, seeds, f"4 DOF → {world.label(t)}", "best DTW")
        for t in triples
    ]
    panels = [p for p in panels if p is not None]
    return CurveFigure(
        "table4_curves",
        f"Table 4: first adaptive stage, 4 → 3 DOF ({c} cycles, median and IQR)",
        panels,
        ncols=4,
        caption="Learning curves of the first stage (from scratch), as DTW per point (cm); "
        "dashed: the target's best-constant DTW.",
        ylabel="best DTW per point, cm",
        table="table4",
        y_factor=100 / world.N_POINTS,
    )


def chain_curves(records, seeds, triples, pairs, singles, c) -> CurveFigure:
    """Table 5: the whole chain to each target, stages end to end (the jumps are switches)."""
    panels = []
    for target in triples + pairs + singles:
        chains = []
        bc = None
        for t in triples:
            for s in seeds:
                rec = record_of(records, ADAPTIVE, t, s)
                if rec is None:
                    continue
                by = {st["label"]: st for st in rec["stages"]}
                if target == t:
                    paths = [[f"{world.ALL4}>{t}"]]
                elif world.dof(target) == 2 and world.is_subset(target, t):
                    paths = [[f"{world.ALL4}>{t}", f"{world.ALL4}>{t}>{target}"]]
                elif world.dof(target) == 1:
                    a4 = world.ALL4
                    paths = [
                        [f"{a4}>{t}", f"{a4}>{t}>{p}", f"{a4}>{t}>{p}>{target}"]
                        for p in pairs
                        if world.is_subset(p, t) and world.is_subset(target, p)
                    ]
                else:
                    paths = []
                for path in paths:
                    if all(lab in by for lab in path):
                        chains.append(np.concatenate([stage_history(by[lab]) for lab in path]))
                        bc = by[path[-1]]["best_constant"]
        if chains:
            depth = len(chains[0]) // c
            panels.append(
                Panel(
                    f"→ {world.label(target)}",
                    [band(chains, "best DTW")],
                    hlines=[(bc, "best-constant DTW of the target")],
                    vlines=[(k * c, "stage switch") for k in range(1, depth)],
                )
            )
    return CurveFigure(
        "table5_chains",
        f"Table 5: chains from the 4-DOF movement, stages end "
        f"to end ({c} cycles each; median and IQR over seeds and chains)",
        panels,
        ncols=4,
        caption="Each panel is the chain that ends in its "
        "movement; the jump after each switch is the carry-over. DTW per point, cm.",
        ylabel="best DTW per point, cm",
        table="table5",
        y_factor=100 / world.N_POINTS,
    )


def grid_values(summ: pd.DataFrame, rows: list[str], cols: list[str], col: str) -> np.ndarray:
    """The cells ``col`` of ``summ`` (from → to) as a rows × cols grid (NaN: no cell)."""
    g = np.full((len(rows), len(cols)), np.nan)
    if col in summ:
        for f, t, v in zip(summ["from"], summ["to"], summ[col], strict=True):
            if f in rows and t in cols:
                g[rows.index(f), cols.index(t)] = v
    return g


def rank_grids(summ, rows, cols, ours: str, paper: str) -> tuple[np.ndarray, np.ndarray]:
    """Ours and the paper's grids ranked over the cells both have: 1 is the lowest value,
    ties share their mean rank, a cell either lacks is blank in both."""
    a, b = grid_values(summ, rows, cols, ours), grid_values(summ, rows, cols, paper)
    both = np.isfinite(a) & np.isfinite(b)
    out = []
    for g in (a, b):
        r = np.full(g.shape, np.nan)
        r[both] = pd.Series(g[both]).rank().to_numpy()
        out.append(r)
    return out[0], out[1]


def rank_heatmap(
    fid: str, title: str, summ: pd.DataFrame, rows: list[str], cols: list[str], *,
    ours: str, paper: str, what: str, caption: str,
) -> HeatmapFigure:  # fmt: skip
    """Ours (``ours``, the median over seeds) beside the paper's (``paper``), as ranks over
    the cells both have, on one colour scale (raw DTWs are in different units); rows from,
    columns to; ``what`` names the ranked DTW."""
    a, b = rank_grids(summ, rows, cols, ours, paper)
    r = [world.label(x) for x in rows]
    k = [world.label(x) for x in cols]
    n = int(np.isfinite(a).sum())
    rho = pd.Series(a[np.isfinite(a)]).corr(pd.Series(b[np.isfinite(b)]))
    return HeatmapFigure(
        fid,
        f"{title} (rank correlation {format_cell(rho)})" if n >= 3 else title,
        [
            Grid("ours (median over seeds)", r, k, a, fmt=".3g"),
            Grid("the paper's", r, k, b, fmt=".3g"),
        ],
        colorbar=f"rank of the {what} (1 = lowest of {n})",
        caption=caption + " Each cell is the rank of its DTW among the table's cells, ours and "
        "the paper's on one scale: raw DTWs are in different units, ranks are comparable.",
        table=fid.split("_", 1)[0],
        shared=True,
        vmin=1,
        vmax=max(n, 2),
    )


def grid_figure(
    fid: str, title: str, summ: pd.DataFrame, rows: list[str], cols: list[str]
) -> HeatmapFigure:
    """Tables 6 and 7: the DTW after the stage, ranked, ours beside the paper's."""
    return rank_heatmap(
        fid, title, summ, rows, cols, ours="after", paper="paper_after",
        what="DTW after the stage",
        caption="Rows: the stage's input (the movement learned before); columns: its target.",
    )  # fmt: skip
