"""The reproduction report as one HTML page (figures linked as PNG files beside it).

The page needs no network and no script: open ``report.html`` in a browser from the run folder.
From the top: a banner (e.g. synthetic data), the title, where the numbers came from, the table
of contents, the verdict (which tables reproduce and where the ANM stands against the
baselines), how to read the tables, then each section: every table with its notes, findings and
figures beside it, the section's other figures, and what differs from the paper and why.
Element ids are unique: ``sec-<name>`` for a section, the table's id, ``fig-<id>`` for a figure.
"""

from __future__ import annotations

import html
from collections import Counter

from anmrehab.report.html_parts import (
    CSS,
    contents,
    figure_html,
    inline,
    table_block,
    verdict_block,
)

__all__ = ["inline", "render_html", "split_figures"]


def split_figures(section) -> tuple[dict[str, list], list]:
    """A section's figures: those that belong beside a table (by table id), and the rest."""
    tables = {t.id for t in section.tables}
    beside: dict[str, list] = {}
    rest = []
    for f in section.figures:
        target = getattr(f, "table", None)
        if target in tables:
            beside.setdefault(target, []).append(f)
        else:
            rest.append(f)
    return beside, rest


def _check_ids(ids: list[str]) -> None:
    dup = [i for i, n in Counter(ids).items() if n > 1]
    if dup:
        raise ValueError(f"report page: element id(s) used twice: {', '.join(dup)}")


def render_html(
    sections,
    manifest: dict,
    *,
    title: str,
    header: list[str],
    reading: list[str],
    banner: str | None = None,
    verdict_note: str = "",
    figure_sizes: dict | None = None,
) -> str:
    """The whole report as an HTML page (``header``, ``reading`` and ``banner`` as for
    :func:`anmrehab.report.markdown.render_markdown`; ``figure_sizes``: figure id → CSS px)."""
    sizes = figure_sizes or {}
    parts = [
        "<!doctype html><html lang='en'><head><meta charset='utf-8'>"
        "<meta name='viewport' content='width=device-width, initial-scale=1'>"
        f"<title>{html.escape(title)}</title><style>{CSS}</style></head><body>",
    ]
    if banner:
        parts.append(f"<div class='banner'>{html.escape(banner)}</div>")
    parts.append(f"<h1>{html.escape(title)}</h1>")
    parts.append("<ul>" + "".join(f"<li>{inline(x[2:])}</li>" for x in header) + "</ul>")
    verdict = verdict_block(sections, verdict_note)
    parts += contents(sections, verdict=bool(verdict), reading=bool(reading))
    parts += verdict
    ids = ["contents", *(["verdict"] if verdict else [])]
    if any("id='standing'" in v for v in verdict):
        ids.append("standing")
    if reading:  # an empty list leaves the section out
        parts += ["<h2 id='reading'>How to read the tables</h2>", "<ul>"]
        parts += [f"<li>{inline(x)}</li>" for x in reading] + ["</ul>"]
        ids.append("reading")
    for sec in sections:
        beside, rest = split_figures(sec)
        ids.append(f"sec-{sec.name}")
        parts += [
            f"<section id='sec-{html.escape(sec.name)}'><h2>{inline(sec.title)}</h2>",
            f"<p>{inline(sec.description)}</p>",
        ]
        for t in sec.tables:
            ids.append(t.id)
            ids += [f"fig-{f.id}" for f in beside.get(t.id, [])]
            parts += table_block(t, beside.get(t.id, []), sizes)
        if rest:
            ids += [f"fig-{f.id}" for f in rest]
            parts.append(
                "<div class='figs'>"
                + "".join(figure_html(f, sizes.get(f.id)) for f in rest)
                + "</div>"
            )
        if sec.discussion:
            parts += ["<h3>What differs and why</h3><ul>"]
            parts += [f"<li>{inline(d)}</li>" for d in sec.discussion] + ["</ul>"]
        parts.append("</section>")
    _check_ids(ids)
    parts.append("</body></html>\n")
    return "\n".join(parts)
