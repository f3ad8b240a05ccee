"""Statistics across seeds: the spread of a measure (median, quartiles, range), a table's
summary frame built from its per-seed frame, and the improvement rate of Eq. 4."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from anmrehab.metrics import improvement_rate

__all__ = ["STATS", "quartiles", "rate", "spread", "summarise"]

#: The statistics a summary frame holds beside each measure's median (``m_q25``, …).
STATS = ("q25", "q75", "min", "max")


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


def quartiles(frame: pd.DataFrame, keys: list[str], cols: list[str]) -> pd.DataFrame:
    """One row per ``keys`` group (in first-seen order): ``n`` (its rows) and each column's
    median, ``_q25`` and ``_q75`` (over every row of the group, e.g. every task and seed)."""
    rows = []
    for kv, g in frame.groupby(keys, sort=False):
        kv = kv if isinstance(kv, tuple) else (kv,)
        row = dict(zip(keys, kv, strict=True))
        row["n"] = len(g)
        for c in cols:
            s = spread(g[c].tolist())
            row[c], row[f"{c}_q25"], row[f"{c}_q75"] = s["median"], s["q25"], s["q75"]
        rows.append(row)
    return pd.DataFrame(rows)


def rate(v1: float, v2: float) -> float:
    """Eq. 4 improvement rate, NaN where it is undefined (v1 ≤ 0 or a value missing)."""
    if not (math.isfinite(v1) and math.isfinite(v2)) or v1 <= 0:
        return math.nan
    return improvement_rate(v1, v2)
