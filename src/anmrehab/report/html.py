"""The reproduction report as one HTML page (figures linked as PNG files beside it).

The page needs no network and no script: open ``report.html`` in a browser from the run folder.
"""

from __future__ import annotations

import html
import re

from anmrehab.report.tables import display_frame

__all__ = ["inline", "render_html", "table_html"]

_CSS = """
body { font-family: system-ui, -apple-system, 'Segoe UI', sans-serif; max-width: 1250px;
       margin: 2em auto; padding: 0 1em; color: #222; line-height: 1.45; }
h1 { font-size: 1.6em; } h2 { margin-top: 2em; border-bottom: 1px solid #ccc; }
h3 { font-size: 1.05em; margin-top: 1.5em; }
table { border-collapse: collapse; font-size: 0.8em; margin: 0.6em 0 1em; }
th, td { border: 1px solid #d0d0d0; padding: 3px 6px; }
th { background: #f2f2f2; position: sticky; top: 0; }
td.num { text-align: right; white-space: nowrap; font-variant-numeric: tabular-nums; }
td.paper, th.paper { background: #fbf6e9; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { font-size: 0.85em; color: #555; }
.scroll { overflow-x: auto; } code { background: #f4f4f4; padding: 0 3px; }
ul.notes { font-size: 0.9em; color: #333; }
"""


def inline(text: str) -> str:
    """Escape ``text`` and turn Markdown ``code``, **bold** and *italic* into HTML."""
    t = html.escape(str(text))
    t = re.sub(r"`([^`]+)`", r"<code>\1</code>", t)
    t = re.sub(r"\*\*([^*]+)\*\*", r"<b>\1</b>", t)
    t = re.sub(r"(?<![*\w])\*([^*]+)\*(?!\w)", r"<i>\1</i>", t)
    return t


def table_html(table) -> str:
    """One result table as an HTML table; the paper's columns are shaded."""
    df = display_frame(table)
    nkeys = len(table.keys)
    head = "".join(
        f'<th class="{"paper" if h.endswith("(paper)") else ""}">{html.escape(h)}</th>'
        for h in df.columns
    )
    rows = []
    for _, r in df.iterrows():
        cells = []
        for i, (h, v) in enumerate(zip(df.columns, r, strict=True)):
            cls = [] if i < nkeys else ["num"]
            if h.endswith("(paper)"):
                cls.append("paper")
            cells.append(f'<td class="{" ".join(cls)}">{html.escape(str(v))}</td>')
        rows.append("<tr>" + "".join(cells) + "</tr>")
    body = "\n".join(rows)
    return (
        f'<div class="scroll"><table><thead><tr>{head}</tr></thead>\n'
        f"<tbody>{body}</tbody></table></div>"
    )


def render_html(
    sections,
    manifest: dict,
    *,
    title: str,
    header: list[str],
    reading: list[str],
    banner: str | None = None,
) -> str:
    """The whole report as an HTML page (``header``, ``reading`` and ``banner`` as for
    :func:`anmrehab.report.markdown.render_markdown`)."""
    parts = [
        f"<!doctype html><html lang='en'><head><meta charset='utf-8'>"
        f"<title>{html.escape(title)}</title><style>{_CSS}</style></head><body>",
        f"<h1>{html.escape(title)}</h1>",
    ]
    if banner:
        parts.append(f"<p style='color:#b00000'><b>{html.escape(banner)}</b></p>")
    parts.append("<ul>")
    parts += [f"<li>{inline(x[2:])}</li>" for x in header]
    parts.append("</ul>")
    if reading:  # an empty list leaves the section out
        parts += ["<h2>How to read the tables</h2>", "<ul>"]
        parts += [f"<li>{inline(x)}</li>" for x in reading] + ["</ul>"]
    for sec in sections:
        parts += [
            f"<h2 id='{html.escape(sec.name)}'>{inline(sec.title)}</h2>",
            f"<p>{inline(sec.description)}</p>",
        ]
        for t in sec.tables:
            parts += [f"<h3 id='{t.id}'>{inline(t.title)}</h3>", table_html(t)]
            if t.notes:
                parts += ["<ul class='notes'>"] + [f"<li>{inline(n)}</li>" for n in t.notes]
                parts.append("</ul>")
            if t.findings:
                parts += ["<p><b>Findings</b></p><ul>"]
                parts += [f"<li>{inline(f)}</li>" for f in t.findings] + ["</ul>"]
        for f in sec.figures:
            cap = f"<figcaption>{inline(f.caption)}</figcaption>" if f.caption else ""
            parts.append(
                f"<figure><img src='{html.escape(f.id)}.png' "
                f"alt='{html.escape(f.title)}'>{cap}</figure>"
            )
        if sec.discussion:
            parts += ["<h3>What differs and why</h3><ul>"]
            parts += [f"<li>{inline(d)}</li>" for d in sec.discussion] + ["</ul>"]
    parts.append("</body></html>\n")
    return "\n".join(parts)
