"""Compare two results trees table by table: which files are byte-identical, and where the
others differ.

Usage: python scripts/diff_results.py OLD NEW [--quiet]

Every file under OLD is looked up under NEW (``runs/`` folders are skipped: they are the raw
records, not results; so are hidden folders such as a numba cache). A file is either ``same``
(byte-identical), ``missing`` in NEW, or ``differs``; for a differing table the script names
what differs:

- CSV: the columns whose cells differ (with the number of rows), read with the csv module so
  that a changed number shows under its column name;
- Markdown: per table, the columns whose cells differ (by header), then any other differing
  lines;
- HTML: per table, the columns whose cells differ (by header), then any other differing text;
- other text: the differing lines (the first few of them);
- JSON: the keys (dotted paths, list items by index) whose values differ;
- anything else (PNG): only that the bytes differ.

A differing file whose every difference is a time (a wall-time column, a date, a duration, the
machine and executor a run folder records) is marked ``times``: two runs of the same code
differ there. Files only in NEW are listed at the end. Exit status 0 if every file of OLD is
byte-identical in NEW or differs only in times, 1 otherwise.
"""

from __future__ import annotations

import argparse
import csv
import difflib
import io
import json
import re
import sys
from html.parser import HTMLParser
from pathlib import Path

SHOW_LINES = 6
#: What differs between two runs of the same code: wall times, dates, durations, the machine.
TIME = re.compile(
    r"wall|elapsed|duration|time_s|run time|started|finished|invocations|machine|Machine:"
    r"|executor|Runs: \d+ \(|\bdate\b|\d{4}-\d\d-\d\dT\d\d:\d\d",
    re.IGNORECASE,
)


def _files(root: Path) -> list[Path]:
    """Every file under ``root`` but the raw records (``runs/``) and hidden folders."""
    out = []
    for p in root.rglob("*"):
        parts = p.relative_to(root).parts
        if p.is_file() and "runs" not in parts and not any(x.startswith(".") for x in parts[:-1]):
            out.append(p.relative_to(root))
    return sorted(out)


def _csv_rows(text: str) -> list[list[str]]:
    lines = [ln for ln in text.splitlines() if not ln.startswith("#")]
    return list(csv.reader(io.StringIO("\n".join(lines))))


def csv_diff(old: str, new: str) -> list[str]:
    """The columns whose cells differ, as ``name (k rows)``; a changed header or row count is
    said first."""
    a, b = _csv_rows(old), _csv_rows(new)
    out = []
    head_a, head_b = (a[0] if a else []), (b[0] if b else [])
    if head_a != head_b:
        out.append(f"header differs: {sorted(set(head_a) ^ set(head_b))}")
    if len(a) != len(b):
        out.append(f"{len(a) - 1} rows there, {len(b) - 1} here")
    cols = [c for c in head_a if c in head_b]
    ia, ib = {c: head_a.index(c) for c in cols}, {c: head_b.index(c) for c in cols}
    for c in cols:
        n = sum(
            1
            for ra, rb in zip(a[1:], b[1:], strict=False)
            if (ra[ia[c]] if ia[c] < len(ra) else None) != (rb[ib[c]] if ib[c] < len(rb) else None)
        )
        if n:
            out.append(f"{c} ({n} rows)")
    lead = [ln for ln in old.splitlines() if ln.startswith("#")]
    if lead != [ln for ln in new.splitlines() if ln.startswith("#")]:
        out.append("comment lines differ")
    return out


def _flatten(value, prefix: str = "") -> dict:
    if isinstance(value, dict | list):
        out = {}
        items = value.items() if isinstance(value, dict) else enumerate(value)
        for k, v in items:
            out.update(_flatten(v, f"{prefix}{k}."))
        return out
    return {prefix.rstrip("."): value}


def json_diff(old: str, new: str) -> list[str]:
    a, b = _flatten(json.loads(old)), _flatten(json.loads(new))
    return [k for k in sorted(set(a) | set(b)) if a.get(k) != b.get(k)]


def _md_tables(text: str) -> tuple[list[list[list[str]]], list[str]]:
    """The Markdown tables of ``text`` (rows of cells, the separator row dropped) and the
    lines outside them."""
    tables, other, cur = [], [], None
    for line in text.splitlines():
        if line.startswith("|"):
            cells = [c.strip() for c in line.strip().strip("|").split(" | ")]
            if cur is None:
                cur = []
                tables.append(cur)
            if not all(set(c) <= set("-:") for c in cells):
                cur.append(cells)
        else:
            cur = None
            other.append(line)
    return tables, other


def md_diff(old: str, new: str) -> list[str]:
    """Per table the columns whose cells differ, ``table k: header (n rows)``, then the other
    differing lines."""
    ta, oa = _md_tables(old)
    tb, ob = _md_tables(new)
    return _table_diff(ta, tb) + text_diff("\n".join(oa), "\n".join(ob))


class _HTMLTables(HTMLParser):
    """The tables of an HTML page (rows of cell texts) and its text outside them."""

    def __init__(self):
        super().__init__()
        self.tables: list[list[list[str]]] = []
        self.other: list[str] = []
        self._open: list[list[list[str]]] = []
        self._row: list[str] | None = None
        self._cell: list[str] | None = None

    def handle_starttag(self, tag, attrs):
        if tag == "table":
            self._open.append([])
            self.tables.append(self._open[-1])
        elif tag == "tr" and self._open:
            self._row = []
        elif tag in ("td", "th") and self._row is not None:
            self._cell = []

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None and self._row is not None:
            self._row.append(" ".join("".join(self._cell).split()))
            self._cell = None
        elif tag == "tr" and self._row is not None and self._open:
            self._open[-1].append(self._row)
            self._row = None
        elif tag == "table" and self._open:
            self._open.pop()

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)
        elif not self._open and data.strip():
            self.other.append(data.strip())


def _html_tables(text: str) -> tuple[list[list[list[str]]], list[str]]:
    parser = _HTMLTables()
    parser.feed(text)
    parser.close()
    return parser.tables, parser.other


def _table_diff(ta: list, tb: list) -> list[str]:
    """Per table the columns whose cells differ, ``table k: header (n rows)``."""
    out = []
    if len(ta) != len(tb):
        out.append(f"{len(ta)} tables there, {len(tb)} here")
    for k, (a, b) in enumerate(zip(ta, tb, strict=False), start=1):
        if a == b:
            continue
        if not a or not b or len(a) != len(b) or a[0] != b[0]:
            out.append(f"table {k}: its shape or header differs")
            continue
        for j, head in enumerate(a[0]):
            n = sum(
                1 for ra, rb in zip(a[1:], b[1:], strict=True) if ra[j : j + 1] != rb[j : j + 1]
            )
            if n:
                out.append(f"table {k}: {head} ({n} rows)")
    return out


def html_diff(old: str, new: str) -> list[str]:
    """Per table the columns whose cells differ, then the other differing text."""
    ta, oa = _html_tables(old)
    tb, ob = _html_tables(new)
    return _table_diff(ta, tb) + text_diff("\n".join(oa), "\n".join(ob))


def text_diff(old: str, new: str) -> list[str]:
    lines = [
        ln
        for ln in difflib.unified_diff(old.splitlines(), new.splitlines(), lineterm="", n=0)
        if ln[:1] in "+-" and not ln.startswith(("+++", "---"))
    ]
    return lines


def compare(old_root: Path, new_root: Path) -> tuple[list[tuple[str, str, list[str]]], list]:
    rows = []
    for rel in _files(old_root):
        a, b = old_root / rel, new_root / rel
        if not b.is_file():
            rows.append((str(rel), "missing", []))
            continue
        da, db = a.read_bytes(), b.read_bytes()
        if da == db:
            rows.append((str(rel), "same", []))
            continue
        suffix = rel.suffix.lower()
        try:
            ta, tb = da.decode("utf-8"), db.decode("utf-8")
        except UnicodeDecodeError:
            rows.append((str(rel), "differs", ["binary"]))
            continue
        if suffix == ".csv":
            what = csv_diff(ta, tb)
        elif suffix == ".json":
            what = json_diff(ta, tb)
        elif suffix == ".md":
            what = md_diff(ta, tb)
        elif suffix == ".html":
            what = html_diff(ta, tb)
        else:
            what = text_diff(ta, tb)
        times = bool(what) and all(TIME.search(w) for w in what)
        rows.append((str(rel), "times" if times else "differs", what))
    extra = [str(p) for p in _files(new_root) if not (old_root / p).is_file()]
    return rows, extra


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old", type=Path, help="the committed results (e.g. results/)")
    ap.add_argument("new", type=Path, help="the regenerated tree")
    ap.add_argument(
        "--quiet", action="store_true", help="list only the files that differ in more than times"
    )
    args = ap.parse_args(argv)
    rows, extra = compare(args.old, args.new)
    for rel, status, what in rows:
        if status in ("same", "times") and args.quiet:
            continue
        print(f"{status:8s} {rel}")
        shown = what if len(what) <= SHOW_LINES else [*what[:SHOW_LINES], f"… {len(what)} in all"]
        for w in shown:
            print(f"           {w[:160]}")
    for rel in extra:
        print(f"new      {rel}")
    n_same = sum(s == "same" for _, s, _ in rows)
    n_times = sum(s == "times" for _, s, _ in rows)
    print(
        f"{n_same}/{len(rows)} files byte-identical, {n_times} differ only in times, "
        f"{len(rows) - n_same - n_times} otherwise; {len(extra)} only in {args.new}"
    )
    return 0 if n_same + n_times == len(rows) else 1


if __name__ == "__main__":
    sys.exit(main())
