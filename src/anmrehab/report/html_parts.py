"""The pieces of a report page: its style sheet, a result table (headline or detail), a figure,
the verdict block and the table of contents. :mod:`anmrehab.report.html` puts them together.

Every table a page shows in full (the **headline**) fits a 1280 px window: it sits in no
scroll box, so its header row sticks to the top of the window while the table scrolls by. The
**detail** table (the columns marked ``detail``) opens below it, in a bounded scroll box whose
header row and first column stay in view.
"""

from __future__ import annotations

import html
import re

from anmrehab.report.tables import Cell, Table, display_cells, has_detail, minus_signs
from anmrehab.report.verdict import status_class

__all__ = ["CSS", "contents", "figure_html", "inline", "table_block", "verdict_block"]

CSS = """
body { font-family: system-ui, -apple-system, 'Segoe UI', sans-serif; max-width: 1250px;
       margin: 0 auto 3em; padding: 0 1em; color: #222; line-height: 1.45; }
.banner { background: #b00020; color: #fff; font-weight: 600; padding: 10px 16px;
          margin: 0 -1em 1em; text-align: center; }
h1 { font-size: 1.6em; margin-top: 0.8em; }
h2 { margin-top: 2em; border-bottom: 1px solid #ccc; }
h3 { font-size: 1.05em; margin-top: 1.6em; }
code { background: #f4f4f4; padding: 0 3px; }
ul.notes { font-size: 0.9em; color: #333; }
nav.toc { background: #f7f8fa; border: 1px solid #e1e4e8; border-radius: 6px;
          padding: 0.4em 1.2em; font-size: 0.92em; }
nav.toc ol { margin: 0.3em 0; } nav.toc li { margin: 0.1em 0; }
table.t { border-collapse: separate; border-spacing: 0; font-size: 0.8em;
          margin: 0.6em 0 0.8em; }
table.t th, table.t td { border-right: 1px solid #d0d0d0; border-bottom: 1px solid #d0d0d0;
                         padding: 3px 6px; vertical-align: top; }
table.t tr > :first-child { border-left: 1px solid #d0d0d0; }
table.t thead th { border-top: 1px solid #d0d0d0; background: #f2f2f2; position: sticky;
                   top: 0; z-index: 2; }
table.t td { background: #fff; }
table.t td.num { text-align: right; white-space: nowrap; font-variant-numeric: tabular-nums; }
table.t td.paper, table.t th.paper { background: #fbf6e9; }
table.t td .q, table.t td .x { display: block; font-size: 0.86em; }
table.t td .q { color: #666; } table.t td .x { color: #1d6b3a; }
table.t td b { font-weight: 700; }
.box { max-height: 75vh; overflow: auto; border: 1px solid #e3e3e3; }
.box table.t { margin: 0; }
.box table.t tr > :first-child { position: sticky; left: 0; z-index: 1; }
.box table.t thead tr > :first-child { z-index: 3; }
@media (max-width: 1100px) { .fit { overflow-x: auto; } }
details.more { margin: 0.2em 0 0.8em; font-size: 0.92em; }
details.more summary { cursor: pointer; color: #0b5394; }
p.files { font-size: 0.85em; color: #555; margin: 0.2em 0 0.8em; }
.figs { display: flex; flex-wrap: wrap; gap: 12px; align-items: flex-start; }
figure { margin: 0.6em 0; max-width: 100%; }
figure img { max-width: 100%; height: auto; border: 1px solid #eee; }
figcaption { font-size: 0.85em; color: #555; max-width: 62em; }
table.verdicts { border-collapse: collapse; font-size: 0.88em; width: 100%; }
table.verdicts th, table.verdicts td { border: 1px solid #d8d8d8; padding: 4px 7px;
                                       vertical-align: top; text-align: left; }
table.verdicts th { background: #f2f2f2; }
table.verdicts ul { margin: 0; padding-left: 1.1em; }
li.pass::marker { content: '✓  '; color: #11702b; }
li.fail::marker { content: '✗  '; color: #b00020; }
li.open::marker { content: '?  '; color: #666; }
.badge { display: inline-block; padding: 1px 8px; border-radius: 10px; font-weight: 600;
         white-space: nowrap; font-size: 0.92em; }
.st-reproduces { background: #dff3e4; color: #11602b; }
.st-partly { background: #fff1cc; color: #7a5200; }
.st-does-not-reproduce { background: #fbe0e3; color: #9b0018; }
.st-undecided { background: #eceff3; color: #444; }
"""


def inline(text: str) -> str:
    """Escape ``text`` and turn Markdown ``code``, **bold** and *italic* into HTML."""
    t = html.escape(str(text))
    t = re.sub(r"`([^`]+)`", r"<code>\1</code>", t)
    t = re.sub(r"\*\*([^*]+)\*\*", r"<b>\1</b>", t)
    t = re.sub(r"(?<![*\w])\*([^*]+)\*(?!\w)", r"<i>\1</i>", t)
    return t


IQR_TITLE = "inter-quartile range across seeds"


def _cell(c: Cell) -> str:
    cls = [] if c.key else ["num"]
    if c.paper:
        cls.append("paper")
    text = html.escape(c.text)
    if c.bold:
        text = f"<b>{text}</b>"
    if c.spread:
        text += f"<span class='q' title='{IQR_TITLE}'>{html.escape(c.spread)}</span>"
    for x in c.extra:
        text += f"<span class='x'>{html.escape(x)}</span>"
    return f'<td class="{" ".join(cls)}">{text}</td>'


def table_html(table: Table, part: str = "headline") -> str:
    """``part`` ("headline", "detail" or "all") of ``table`` as an HTML table; the paper's
    columns are shaded. A detail table repeats the keys."""
    headers, rows = display_cells(table, part)
    head = "".join(
        f'<th class="{"paper" if h.paper else ""}" scope="col">{html.escape(h.text)}</th>'
        for h in headers
    )
    body = "\n".join("<tr>" + "".join(_cell(c) for c in r) + "</tr>" for r in rows)
    return (
        f'<table class="t {part}" data-table="{html.escape(table.id)}"><thead><tr>{head}'
        f"</tr></thead>\n<tbody>{body}</tbody></table>"
    )


def _items(lines, cls: str = "") -> str:
    attr = f" class='{cls}'" if cls else ""
    return f"<ul{attr}>" + "".join(f"<li>{inline(x)}</li>" for x in lines) + "</ul>"


def figure_html(fig, size: tuple[int, int] | None) -> str:
    """A figure at its own size (``size``: CSS px, from its pixels and dots per inch)."""
    dims = f" width='{size[0]}' height='{size[1]}'" if size else ""
    cap = f"<figcaption>{inline(fig.caption)}</figcaption>" if fig.caption else ""
    return (
        f"<figure id='fig-{html.escape(fig.id)}'><img src='{html.escape(fig.id)}.png'{dims} "
        f"alt='{html.escape(fig.title)}'>{cap}</figure>"
    )


def table_block(table: Table, figures, sizes: dict) -> list[str]:
    """A table's heading, headline table, detail table, notes, findings and its figures."""
    tid = html.escape(table.id)
    parts = [
        f"<h3 id='{tid}'>{inline(table.title)}</h3>",
        f"<div class='fit'>{table_html(table)}</div>",
    ]
    files = (
        f"all columns: <a href='{tid}.csv'>{tid}.csv</a>, every seed: "
        f"<a href='{tid}_seeds.csv'>{tid}_seeds.csv</a>"
    )
    if has_detail(table):
        headers, _ = display_cells(table, "detail")
        names = ", ".join(h.text for h in headers if not h.key)
        parts.append(
            f"<details class='more'><summary>More columns: {html.escape(names)}</summary>"
            f"<div class='box'>{table_html(table, 'detail')}</div>"
            f"<p class='files'>{files}</p></details>"
        )
    else:
        parts.append(f"<p class='files'>{files[0].upper()}{files[1:]}</p>")
    if table.notes:
        parts.append(_items(table.notes, "notes"))
    if table.findings:
        parts += ["<p><b>Findings</b></p>", _items([minus_signs(f) for f in table.findings])]
    if figures:
        parts.append(
            "<div class='figs'>"
            + "".join(figure_html(f, sizes.get(f.id)) for f in figures)
            + "</div>"
        )
    return parts


def _table_label(table: Table) -> str:
    head = table.title.split(":", 1)[0]
    return head if head.startswith("Table") else table.title


def _mark(passed: bool | None) -> str:
    return "open" if passed is None else ("pass" if passed else "fail")


def verdict_block(sections, note: str) -> list[str]:
    """The verdict at the top: per table, what was compared, the status and the checks; then
    where the ANM stands against the baselines. Empty when no table has either."""
    rows, standing = [], []
    for sec in sections:
        for t in sec.tables:
            link = f"<a href='#{html.escape(t.id)}'>{inline(_table_label(t))}</a>"
            if t.verdict is not None:
                v = t.verdict
                checks = "".join(
                    f"<li class='{_mark(c.passed)}'>{inline(minus_signs(c.text))}</li>"
                    for c in v.checks
                )
                rows.append(
                    f"<tr><td>{link}</td><td>{inline(v.measure)}</td><td><span class='badge "
                    f"{status_class(v.status)}'>{html.escape(v.status)}</span></td>"
                    f"<td><ul>{checks}</ul></td></tr>"
                )
            if len(t.standing) == 1:
                standing.append(f"{link}: {inline(t.standing[0])}")
            elif t.standing:
                standing.append(f"{link}:" + _items(t.standing))
    if not rows and not standing:
        return []
    out = ["<section id='verdict'><h2>Verdict</h2>"]
    if rows:
        if note:
            out.append(f"<p>{inline(note)}</p>")
        out.append(
            "<table class='verdicts'><thead><tr><th>table</th><th>compared</th><th>verdict</th>"
            "<th>what we see</th></tr></thead><tbody>" + "".join(rows) + "</tbody></table>"
        )
    if standing:
        out += ["<h3 id='standing'>The ANM against the baselines</h3>", "<ul>"]
        out += [f"<li>{s}</li>" for s in standing] + ["</ul>"]
    out.append("</section>")
    return out


def contents(sections, *, verdict: bool, reading: bool) -> list[str]:
    """The table of contents: the verdict, how to read, every section and its tables."""
    items = []
    if verdict:
        items.append("<li><a href='#verdict'>Verdict</a></li>")
    if reading:
        items.append("<li><a href='#reading'>How to read the tables</a></li>")
    for sec in sections:
        sub = "".join(
            f"<li><a href='#{html.escape(t.id)}'>{inline(t.title)}</a></li>" for t in sec.tables
        )
        items.append(
            f"<li><a href='#sec-{html.escape(sec.name)}'>{inline(sec.title)}</a>"
            + (f"<ol>{sub}</ol>" if sub else "")
            + "</li>"
        )
    return ["<nav class='toc' id='contents'><b>Contents</b><ol>", *items, "</ol></nav>"]
