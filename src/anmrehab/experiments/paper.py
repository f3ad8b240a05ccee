"""The paper's published numbers: ``paper_values.json`` (typed in from the paper), which every
table reads."""

from __future__ import annotations

import json
from functools import lru_cache
from importlib import resources

import pandas as pd

__all__ = ["paper_frame", "paper_values"]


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
