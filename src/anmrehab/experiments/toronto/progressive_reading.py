"""What Tables 22–25 say: their findings, verdicts (against the paper's) and where
progressive learning stands against a direct run of as many cycles."""

from __future__ import annotations

import numpy as np
import pandas as pd

from anmrehab.data.trsp import N_POINTS
from anmrehab.experiments.verdicts import same_winner, verdict, within_spread

__all__ = ["findings", "standing", "table_verdict"]


def _margins(summ: pd.DataFrame, after: str) -> tuple[list, list]:
    """Per cluster: progressive − adaptive of ``after`` (> 0: adaptive ends lower)."""
    if summ.empty or after not in summ:
        return [], []
    v = pd.to_numeric(summ[after], errors="coerce")
    g = pd.DataFrame({"cluster": summ["cluster"], "method": summ["method"], "v": v})
    wide = g.pivot_table(index="cluster", columns="method", values="v", aggfunc="first")
    if not {"adaptive", "progressive"} <= set(wide.columns):
        return [], []
    return list(wide.index), list(wide["progressive"] - wide["adaptive"])


def table_verdict(summ: pd.DataFrame, mode: str, n_seeds: int):
    clusters, ours = _margins(summ, "after")
    pc, paper = _margins(summ, "paper_after")
    paper_by = dict(zip(pc, paper, strict=True))
    budget = "the same cycles" if mode == "fixed" else "each until no improvement"
    return verdict(
        f"improvement rates, and whether adaptive or progressive ends lower ({budget})",
        within_spread(summ, "rate", "paper_improvement_rate_pct", n_seeds, "improvement rate"),
        same_winner(
            ours,
            [paper_by.get(c, np.nan) for c in clusters],
            "adaptive or progressive ends lower",
            "clusters",
        ),
    )


def standing(sel: pd.DataFrame, mode: str) -> list[str]:
    if sel.empty or mode != "until":
        return []
    p = sel[sel["method"] == "progressive"]
    if p.empty:
        return []
    return [
        f"against a direct run of as many cycles, progressive learning (until no improvement) "
        f"ends lower in {int(p['wins_vs_same_cycles'].sum())} of {len(p)} (representative, "
        f"seed) pairs."
    ]


def findings(sel: pd.DataFrame, mode: str) -> list[str]:
    if sel.empty:
        return []
    p = sel[sel["method"] == "progressive"]
    a = sel[sel["method"] == "adaptive"]
    if p.empty:
        return []
    out = [
        f"Progressive ends lower than adaptive in {int(p['wins_vs_adaptive'].sum())} of "
        f"{len(p)} (representative, seed) pairs; the median DTW after is "
        f"{a['after_over_constant'].median():.2f} times the best constant's for adaptive and "
        f"{p['after_over_constant'].median():.2f} times for progressive "
        f"({a['after'].median() * 100 / N_POINTS:.1f} and "
        f"{p['after'].median() * 100 / N_POINTS:.1f} cm a point)."
    ]
    if mode == "until":
        ratio = (p["cycles"].to_numpy() / a["cycles"].to_numpy()) if len(a) == len(p) else []
        out.append(
            f"Until no improvement, adaptive uses a median {a['cycles'].median():.0f} cycles "
            f"and progressive {p['cycles'].median():.0f}"
            + (f" ({np.median(ratio):.2f} times as many, pair by pair)" if len(ratio) else "")
            + f"; against a direct run of as many cycles, progressive ends lower in "
            f"{int(p['wins_vs_same_cycles'].sum())} of {len(p)}."
        )
    return out
