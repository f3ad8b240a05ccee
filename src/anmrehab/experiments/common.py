"""What the experiment modules share: the paper's values, spread across seeds, curve bands,
and the :class:`ExperimentResult` every experiment returns."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources

import numpy as np
import pandas as pd

from anmrehab.experiments.framework.history import stage_history
from anmrehab.metrics import improvement_rate
from anmrehab.report.figures import Band, Panel

__all__ = [
    "TRANSFER_MEASURES",
    "ExperimentResult",
    "band",
    "first_stage_panel",
    "paper_frame",
    "paper_values",
    "rate",
    "record_of",
    "spread",
    "summarise",
    "transfer_standing",
    "transfer_wins",
]

STATS = ("q25", "q75", "min", "max")


@dataclass
class ExperimentResult:
    """Tables and figures of one experiment, plus what it measures."""

    name: str  # "perpetual", "adaptive", ...
    title: str
    description: str  # what is measured and how we ran it (Markdown)
    tables: list = field(default_factory=list)  # report.tables.Table
    figures: list = field(default_factory=list)  # report.figures.*Figure
    discussion: list[str] = field(default_factory=list)  # what differs and why (Markdown)


@lru_cache(maxsize=1)
def paper_values() -> dict:
    """The paper's published numbers (``paper_values.json``, typed in from the paper)."""
    text = (
        resources.files("anmrehab.experiments")
        .joinpath("paper_values.json")
        .read_text(encoding="utf-8")
    )
    return json.loads(text)


def paper_frame(table: str) -> pd.DataFrame:
    """One paper table's records as a frame; value columns are prefixed ``paper_``."""
    t = paper_values()["tables"][str(table)]
    df = pd.DataFrame(t["records"])
    return df.rename(columns={v: f"paper_{v}" for v in t["values"]})


def spread(values) -> dict:
    """Median, quartiles and range of the finite values (NaN if there are none)."""
    v = np.asarray([x for x in values if x is not None and math.isfinite(x)], float)
    if v.size == 0:
        return {"median": math.nan, **{s: math.nan for s in STATS}, "n": 0}
    q25, med, q75 = np.quantile(v, [0.25, 0.5, 0.75])
    return {
        "median": float(med),
        "q25": float(q25),
        "q75": float(q75),
        "min": float(v.min()),
        "max": float(v.max()),
        "n": int(v.size),
    }


def summarise(per_seed: pd.DataFrame, keys: list[str], measures: list[str]) -> pd.DataFrame:
    """One row per distinct ``keys`` (in first-seen order): each measure's median as ``m``
    and ``m_q25``, ``m_q75``, ``m_min``, ``m_max``; plus ``n_seeds``."""
    rows = []
    for key_vals, grp in per_seed.groupby(keys, sort=False):
        key_vals = key_vals if isinstance(key_vals, tuple) else (key_vals,)
        row = dict(zip(keys, key_vals, strict=True))
        row["n_seeds"] = int(grp["seed"].nunique())
        for m in measures:
            s = spread(grp[m].tolist())
            row[m] = s["median"]
            for k in STATS:
                row[f"{m}_{k}"] = s[k]
        rows.append(row)
    return pd.DataFrame(rows)


def rate(v1: float, v2: float) -> float:
    """Eq. 4 improvement rate, NaN where it is undefined (v1 ≤ 0 or a value missing)."""
    if not (math.isfinite(v1) and math.isfinite(v2)) or v1 <= 0:
        return math.nan
    return improvement_rate(v1, v2)


#: The measures of :func:`transfer_columns` (and the transferred run's final / best constant).
TRANSFER_MEASURES = [
    "without_1",
    "carry_over",
    "with_1",
    "rate_1",
    "without_n",
    "with_n",
    "rate_n",
    "scratch_total",
    "rate_total",
    "with_n_over_constant",
]


def transfer_columns(without_1: float, without_n: float, scratch_total: float, stage: dict) -> dict:
    """With against without transfer (Table 8 and its Toronto counterparts), one row's cells.

    ``stage`` is the transferred stage's summary (``carry_over``, ``first``, ``final``);
    ``without_*`` are the from-scratch run at cycle 1 and at the same cycle, ``scratch_total``
    the from-scratch run as long as source and target together.
    """
    first, final = stage["first"], stage["final"]
    return {
        "without_1": without_1,
        "carry_over": stage["carry_over"],
        "with_1": first,
        "rate_1": rate(without_1, first),
        "without_n": without_n,
        "with_n": final,
        "rate_n": rate(without_n, final),
        "scratch_total": scratch_total,
        "rate_total": rate(scratch_total, final),
        "wins_1": bool(first < without_1),
        "wins_n": bool(final < without_n),
        "wins_total": bool(final < scratch_total),
    }


def transfer_wins(frame: pd.DataFrame, n: int, total: int, pairs: str, lead: str = "") -> str:
    """The sentence of how often transfer gives the lower DTW, from the ``wins_1``, ``wins_n``
    and ``wins_total`` columns of :func:`transfer_columns` rows (``pairs``: what a row is)."""
    k = len(frame)
    head = f"{lead}transfer" if lead else "Transfer"
    return (
        f"{head} gives the lower DTW at cycle 1 in {int(frame['wins_1'].sum())} of {k} "
        f"{pairs}, at cycle {n} in {int(frame['wins_n'].sum())}, and against a run from "
        f"scratch of {total} cycles in {int(frame['wins_total'].sum())}."
    )


def transfer_standing(frame: pd.DataFrame, against: str, pairs: str) -> list[str]:
    """The baseline line of a transfer table: how often transfer ends lower than a run from
    scratch as long as source and target together (``against`` says which, ``pairs`` what a
    row is); nothing for an empty table."""
    if frame.empty:
        return []
    won = int(frame["wins_total"].sum())
    return [f"against {against}, transfer ends lower in {won} of {len(frame)} {pairs}."]


def band(
    histories: list[np.ndarray],
    label: str,
    *,
    start: int = 1,
    color: str | None = None,
    style: str = "-",
) -> Band:
    """A median/IQR :class:`Band` of equal-length histories (cycle ``start`` first)."""
    h = np.vstack(histories)
    q25, med, q75 = np.quantile(h, [0.25, 0.5, 0.75], axis=0)
    x = np.arange(start, start + h.shape[1])
    return Band(label, x, med, q25, q75, color=color, style=style)


def first_stage_panel(
    records: dict, experiment: str, key: str, seeds, title: str, label: str
) -> Panel | None:
    """The learning curve of the first stage of ``experiment/key`` (median and IQR over
    ``seeds``), with its target's best-constant DTW; None if no seed has finished."""
    hs, bc = [], None
    for s in seeds:
        rec = record_of(records, experiment, key, s)
        if rec is not None:
            hs.append(history(rec["stages"][0]))
            bc = rec["stages"][0]["best_constant"]
    if not hs:
        return None
    return Panel(title, [band(hs, label)], hlines=[(bc, "best-constant DTW")])


def record_of(records: dict, experiment: str, key: str, seed: int) -> dict | None:
    return records.get(f"{experiment}/{key}.s{seed}")


def stage_by_label(record: dict, label: str) -> dict:
    for st in record["stages"]:
        if st["label"] == label:
            return st
    raise KeyError(label)


def history(stage: dict) -> np.ndarray:
    return stage_history(stage)
