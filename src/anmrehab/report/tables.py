"""Result tables and their rendering to CSV and Markdown.

A :class:`Table` is data: a ``summary`` frame (one row per row or cell of the paper's table,
with our median and spread across seeds and the paper's value), a ``per_seed`` frame (every
seed's value), and :class:`Column` s that say which summary columns to show and how. The
naming convention for a measure ``m`` in ``summary``: ``m`` is the median across seeds,
``m_q25``/``m_q75`` the quartiles, ``m_min``/``m_max`` the range, and ``paper_m`` (or any
column named by :attr:`Column.paper`) the paper's value.

This module knows nothing of how a table was computed.
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from anmrehab.atomic import atomic_write_text

__all__ = ["Column", "Table", "format_cell", "to_csv", "to_markdown", "write_table"]


@dataclass(frozen=True)
class Column:
    """One shown quantity: our median [q25–q75] and, if ``paper`` names a column, the paper's."""

    header: str
    ours: str | None  # summary column with our median (its _q25/_q75 give the spread)
    paper: str | None = None  # summary column with the paper's value
    fmt: str = ".2f"
    spread: bool = True  # show [q25–q75] after the median
    suffix: str = ""  # e.g. " %"
    paper_header: str | None = None  # header of the paper's column (default: ``header``)


@dataclass
class Table:
    """A result table: data plus how to show it."""

    id: str  # file stem, e.g. "table3"
    title: str
    keys: list[str]  # identifying columns of ``summary`` (shown first)
    key_headers: list[str]
    summary: pd.DataFrame
    per_seed: pd.DataFrame
    columns: list[Column]
    paper_tables: tuple[str, ...] = ()
    notes: list[str] = field(default_factory=list)  # how to read it, what differs and why
    findings: list[str] = field(default_factory=list)  # computed one-line comparisons


def format_cell(value, fmt: str = ".2f", suffix: str = "") -> str:
    """A number for a table cell: blank for missing, ±inf spelled out."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    if isinstance(value, str):
        return value
    if isinstance(value, bool | np.bool_):
        return "yes" if value else "no"
    v = float(value)
    if math.isinf(v):
        return "inf" if v > 0 else "−inf"
    return f"{v:{fmt}}{suffix}".replace("-", "−")


def _ours(row: pd.Series, col: Column) -> str:
    if col.ours is None or col.ours not in row.index:
        return ""
    med = format_cell(row[col.ours], col.fmt, col.suffix)
    lo, hi = f"{col.ours}_q25", f"{col.ours}_q75"
    if not col.spread or not med or lo not in row.index or hi not in row.index:
        return med
    a, b = format_cell(row[lo], col.fmt), format_cell(row[hi], col.fmt)
    if not a or not b or a == b == format_cell(row[col.ours], col.fmt):
        return med
    return f"{med} [{a}–{b}]"


def display_frame(table: Table) -> pd.DataFrame:
    """The table as strings, ready for Markdown or HTML: keys, then ours / paper per column."""
    headers = list(table.key_headers)
    for col in table.columns:
        if col.ours is not None:
            headers.append(col.header)
        if col.paper is not None:
            headers.append(f"{col.paper_header or col.header} (paper)")
    rows = []
    for _, r in table.summary.iterrows():
        cells = [format_cell(r[k], "") if not isinstance(r[k], str) else r[k] for k in table.keys]
        for col in table.columns:
            if col.ours is not None:
                cells.append(_ours(r, col))
            if col.paper is not None:
                cells.append(format_cell(r.get(col.paper), col.fmt, col.suffix))
        rows.append(cells)
    return pd.DataFrame(rows, columns=headers)


def _md_escape(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def to_markdown(table: Table, *, heading: bool = True) -> str:
    """The table as a GitHub Markdown table, with its title, notes and findings."""
    df = display_frame(table)
    out = []
    if heading:
        out += [f"### {table.title}", ""]
    out.append("| " + " | ".join(_md_escape(h) for h in df.columns) + " |")
    out.append(
        "|"
        + "|".join("---" if i < len(table.keys) else "---:" for i in range(len(df.columns)))
        + "|"
    )
    for _, r in df.iterrows():
        out.append("| " + " | ".join(_md_escape(v) for v in r) + " |")
    out.append("")
    for note in table.notes:
        out += [f"- {note}"]
    if table.notes:
        out.append("")
    return "\n".join(out)


def to_csv(frame: pd.DataFrame) -> str:
    """A frame as CSV text with full float precision (``repr``), so reruns compare exactly."""
    buf = io.StringIO()
    frame.to_csv(buf, index=False, float_format="%.17g", lineterminator="\n")
    return buf.getvalue()


def write_table(table: Table, folder: str | Path, *, banner: str | None = None) -> list[Path]:
    """Write ``<id>.csv`` (summary), ``<id>_seeds.csv`` (per seed) and ``<id>.md``.

    A ``banner`` (e.g. that the data is synthetic) opens every file: a ``# banner`` line in the
    CSVs (``pandas.read_csv(..., comment="#")`` skips it), a bold line in the Markdown.
    """
    folder = Path(folder)
    head_csv = f"# {banner}\n" if banner else ""
    head_md = f"**{banner}**\n\n" if banner else ""
    return [
        atomic_write_text(folder / f"{table.id}.csv", head_csv + to_csv(table.summary)),
        atomic_write_text(folder / f"{table.id}_seeds.csv", head_csv + to_csv(table.per_seed)),
        atomic_write_text(folder / f"{table.id}.md", head_md + to_markdown(table)),
    ]
