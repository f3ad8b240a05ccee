"""A note: a page that answers one question in its first line, then shows the table and the
notes the answer rests on, and where it came from (e.g. ``results/learning_check.html``).

:class:`Note` is the content as plain data; :func:`write_note` writes ``<stem>.html`` and
``<stem>.md`` (templates ``note.html`` and ``note.md``) and returns their paths. The landing
page of a results folder lists the note with its answer (:mod:`anmrehab.report.index`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from anmrehab.atomic import atomic_write_text
from anmrehab.provenance import Provenance
from anmrehab.report.templating import markdown_table, render

__all__ = ["Note", "render_note_html", "render_note_markdown", "write_note"]


@dataclass(frozen=True)
class Note:
    """``answer`` is the first line under the title (Markdown); ``headers``/``rows`` the
    table it rests on (cells as Markdown text), ``align`` its columns' alignment; ``notes``
    are Markdown paragraphs under it."""

    title: str
    answer: str
    headers: list[str]
    rows: list[list[str]]
    provenance: Provenance
    notes: list[str] = field(default_factory=list)
    align: list[str] | None = None
    index_href: str | None = "index.html"


def render_note_html(note: Note) -> str:
    return render(
        "note.html",
        note=note,
        title=note.title,
        index_href=note.index_href,
        provenance=note.provenance,
        page_class="note",
    )


def render_note_markdown(note: Note) -> str:
    table = markdown_table(note.headers, note.rows, note.align)
    text = render("note.md", note=note, table=table)
    return re.sub(r"\n{3,}", "\n\n", text).rstrip() + "\n"


def write_note(folder: str | Path, stem: str, note: Note) -> list[Path]:
    """Write ``<stem>.html`` and ``<stem>.md`` to ``folder``; return their paths."""
    folder = Path(folder)
    return [
        atomic_write_text(folder / f"{stem}.html", render_note_html(note)),
        atomic_write_text(folder / f"{stem}.md", render_note_markdown(note)),
    ]
