"""Result tables and their rendering to CSV and Markdown.

A :class:`Table` is data: a ``summary`` frame (one row per row or cell of the paper's table,
with our median and spread across seeds and the paper's value), a ``per_seed`` frame (every
seed's value), and :class:`Column` s that say which summary columns to show and how. The
naming convention for a measure ``m`` in ``summary``: ``m`` is the median across seeds,
``m_q25``/``m_q75`` the quartiles, ``m_min``/``m_max`` the range, and ``paper_m`` (or any
column named by :attr:`Column.paper`) the paper's value.

How a table is shown:

- **headline and detail.** A column marked ``detail`` is left out of the headline table (the
  one a report page shows in full at 1280 px); the page shows it in a detail table below, and
  every column is in the CSV. The columns a table's findings quote stay in the headline.
- **units a reader can use.** A column marked ``dtw`` holds a raw DTW (Eq. 3) of a path against
  the row's target, in metres summed along the path, which grows with the points of a
  trajectory. Its cell leads with a number a person reads: the DTW's ratio to the row's
  best-constant DTW (the summary column :attr:`Table.constant`; "× b.c.", below 1 beats a flat
  line) or, for the best-constant column itself or a table without one, the DTW per point in
  cm (the DTW divided by :attr:`Table.points`, × 100: a DTW of 30 over 50 points is 60 cm a
  point, summed over x, y and z). The spread is in the same unit, the raw DTW (m) is beside
  it, and the header says both units: ``DTW at cycle 600 (× b.c.; raw m)``.
- a missing value is shown as ``—``; cells listed in :attr:`Table.marks` are shown in bold.

This module knows nothing of how a table was computed.
"""

from __future__ import annotations

import io
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from anmrehab.atomic import atomic_write_text
from anmrehab.report.templating import markdown_table
from anmrehab.report.verdict import Verdict

__all__ = [
    "MISSING",
    "Cell",
    "Column",
    "Header",
    "Table",
    "display_cells",
    "display_frame",
    "dtw_header",
    "format_cell",
    "has_detail",
    "markdown_part",
    "minus_signs",
    "to_csv",
    "to_markdown",
    "write_table",
]

#: How a missing value is shown.
MISSING = "—"
#: The units a DTW cell leads with: its ratio to the best constant, or cm a point.
RATIO, PER_POINT = "× b.c.", "cm/pt"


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
    detail: bool = False  # shown in the detail table, not the headline
    dtw: bool = False  # a raw DTW against the row's target: ratio and cm per point beside it
    paper_detail: bool | None = None  # where the paper's column goes (default: as ``detail``)

    @property
    def paper_in_detail(self) -> bool:
        return self.detail if self.paper_detail is None else self.paper_detail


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
    findings: list[str] = field(default_factory=list)  # computed comparisons, as sentences
    constant: str | None = None  # summary column: the row's best-constant DTW (``dtw`` columns)
    points: int | None = None  # points of a trajectory (the DTW per point)
    verdict: Verdict | None = None  # does it reproduce the paper's table?
    standing: list[str] = field(default_factory=list)  # the ANM against the baselines
    marks: frozenset = frozenset()  # (row position, summary column) cells shown in bold


@dataclass(frozen=True)
class Header:
    text: str
    paper: bool = False
    key: bool = False


@dataclass(frozen=True)
class Cell:
    """One shown cell: the value, its spread, and (for a DTW) its ratio and cm per point."""

    text: str
    spread: str = ""
    extra: tuple[str, ...] = ()
    paper: bool = False
    key: bool = False
    bold: bool = False

    def flat(self) -> str:
        """The cell as one line: ``value [spread] · extra``."""
        out = self.text
        if self.spread:
            out += f" [{self.spread}]"
        if self.extra:
            out += " · " + " · ".join(self.extra)
        return out


_HYPHEN_MINUS = re.compile(r"(?<![\w\-])-(?=\d)")


def minus_signs(text: str) -> str:
    """``-0.37`` → ``−0.37`` in a sentence (a hyphen before a digit, after no word: not in
    ``4-DOF`` or ``H01-H10``), as the tables print negative numbers."""
    return _HYPHEN_MINUS.sub("−", str(text))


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


def _number(v) -> float:
    try:
        x = float(v)
    except (TypeError, ValueError):
        return math.nan
    return x


def _dtw_scale(table: Table, col: Column):
    """How a DTW column's cells are led: ``("× b.c.", f)`` with ``f(row, value)`` the ratio to
    the row's best constant, ``("cm/pt", f)`` the DTW per point in cm, or None (raw)."""
    if not col.dtw:
        return None
    if table.constant and col.ours != table.constant:

        def ratio(row, v):
            bc = _number(row[table.constant]) if table.constant in row.index else math.nan
            return v / bc if math.isfinite(bc) and bc > 0 else math.nan

        return RATIO, ratio
    if table.points:
        return PER_POINT, lambda row, v: 100 * v / table.points
    return None


def dtw_header(table: Table, col: Column) -> str:
    """The header of our side of ``col``: a DTW column names its units."""
    if not col.dtw:
        return col.header
    scale = _dtw_scale(table, col)
    lead = f"{scale[0]}; raw m" if scale else "m"
    return f"{col.header} ({lead})"


def _ours(table: Table, pos: int, row: pd.Series, col: Column) -> Cell:
    bold = (pos, col.ours) in table.marks
    if col.ours is None or col.ours not in row.index:
        return Cell(MISSING, bold=bold)
    med = format_cell(row[col.ours], col.fmt, col.suffix)
    if not med:
        return Cell(MISSING)
    lo, hi = f"{col.ours}_q25", f"{col.ours}_q75"
    has_spread = col.spread and lo in row.index and hi in row.index
    scale = _dtw_scale(table, col)
    if scale is not None and math.isfinite(_number(row[col.ours])):
        unit, f = scale
        fmt = ".2f" if unit == RATIO else ".1f"
        mark = "×" if unit == RATIO else ""
        v = f(row, _number(row[col.ours]))
        text = format_cell(v, fmt) + mark if math.isfinite(v) else MISSING
        spread = ""
        if has_spread and math.isfinite(v):
            a, b = (format_cell(f(row, _number(row[c])), fmt) for c in (lo, hi))
            if a and b and not a == b == format_cell(v, fmt):
                spread = f"{a}–{b}"
        return Cell(text, spread, (f"{med} m",), bold=bold)
    spread = ""
    if has_spread:
        a, b = format_cell(row[lo], col.fmt), format_cell(row[hi], col.fmt)
        if a and b and not a == b == format_cell(row[col.ours], col.fmt):
            spread = f"{a}–{b}"
    return Cell(med, spread, bold=bold)


def _parts(table: Table, part: str) -> list[tuple[Column, str]]:
    """``(column, "ours" | "paper")`` shown in ``part``: "all", "headline" or "detail"."""
    out = []
    for col in table.columns:
        for side, present, detail in (
            ("ours", col.ours is not None, col.detail),
            ("paper", col.paper is not None, col.paper_in_detail),
        ):
            if present and (part == "all" or (part == "detail") == detail):
                out.append((col, side))
    return out


def has_detail(table: Table) -> bool:
    """Whether some column of ``table`` is shown in its detail table only."""
    return bool(_parts(table, "detail"))


def display_cells(table: Table, part: str = "all") -> tuple[list[Header], list[list[Cell]]]:
    """The headers and cells of ``part`` ("all", "headline" or "detail"): keys first, then
    ours / the paper's per column."""
    shown = _parts(table, part)
    headers = [Header(h, key=True) for h in table.key_headers]
    for col, side in shown:
        if side == "ours":
            headers.append(Header(dtw_header(table, col)))
        else:
            headers.append(Header(f"{col.paper_header or col.header} (paper)", paper=True))
    rows = []
    for pos, (_, r) in enumerate(table.summary.iterrows()):
        cells = []
        for k in table.keys:
            v = r[k]
            text = v if isinstance(v, str) else format_cell(v, "")
            cells.append(Cell(text or MISSING, key=True))
        for col, side in shown:
            if side == "ours":
                cells.append(_ours(table, pos, r, col))
            else:
                text = format_cell(r.get(col.paper), col.fmt, col.suffix)
                bold = (pos, col.paper) in table.marks
                cells.append(Cell(text or MISSING, paper=True, bold=bold and bool(text)))
        rows.append(cells)
    return headers, rows


def display_frame(table: Table, part: str = "all") -> pd.DataFrame:
    """The table as strings (value and spread, no extras): keys, then ours / paper per column."""
    headers, rows = display_cells(table, part)
    data = [[(c.text + (f" [{c.spread}]" if c.spread else "")) for c in r] for r in rows]
    return pd.DataFrame(data, columns=[h.text for h in headers])


def markdown_part(table: Table, part: str = "headline") -> str:
    """``part`` of ``table`` as a Markdown table (keys left-aligned, values right-aligned)."""
    headers, rows = display_cells(table, part)
    cells = [[(f"**{c.flat()}**" if c.bold else c.flat()) for c in r] for r in rows]
    align = ["left" if h.key else "right" for h in headers]
    return markdown_table([h.text for h in headers], cells, align)


def to_markdown(table: Table, *, heading: bool = True) -> str:
    """The table in Markdown: its title, the headline table, the other columns in a detail
    table (keys repeated), then its notes. The headline holds what the findings quote, so
    that it reads in a code host's column; every column is in the CSV."""
    out = []
    if heading:
        out += [f"### {table.title}", ""]
    out += [markdown_part(table), ""]
    if has_detail(table):
        out += ["More columns:", "", markdown_part(table, "detail"), ""]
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
