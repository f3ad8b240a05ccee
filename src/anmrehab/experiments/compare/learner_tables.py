"""The parts of a table with one row per learner: the table itself, its evaluations column,
win counts and ratios as cells."""

from __future__ import annotations

import math

import numpy as np

from anmrehab.report.tables import Column, Table

__all__ = ["EVALS", "fmt_wins", "per_learner_table", "ratio"]

#: The evaluations column of the per-learner tables.
EVALS = Column("evaluations", "evals", fmt=",.0f", spread=False)


def fmt_wins(v) -> str:
    """``3/5``: how many of ``v`` are true."""
    v = np.asarray(v, bool)
    return f"{int(v.sum())}/{v.size}"


def ratio(a: float, b: float) -> float:
    """``a / b``, NaN unless ``b`` > 0 and ``a`` is finite."""
    return a / b if b > 0 and math.isfinite(a) else math.nan


def per_learner_table(table_id: str, title: str, summ, per, columns, **kw) -> Table:
    """A table with one row per learner (its label the key), ``summ`` from
    :func:`anmrehab.experiments.statistics.quartiles`."""
    return Table(table_id, title, ["label"], ["learner"], summ, per, columns, **kw)
