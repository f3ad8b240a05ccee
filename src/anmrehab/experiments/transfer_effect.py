"""With against without transfer learning, the measures and sentences Table 8 and its Toronto
counterparts (Tables 12–19) share: one row's cells, how often transfer wins, and the line that
sets it against a run from scratch."""

from __future__ import annotations

import pandas as pd

from anmrehab.experiments.statistics import rate

__all__ = ["TRANSFER_MEASURES", "transfer_columns", "transfer_standing", "transfer_wins"]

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
