"""A report as Markdown: a title, where the numbers came from, how to read them, then every
section's tables, findings, figures and discussion.

A report is a list of sections (objects with ``name``, ``title``, ``description``, ``tables``,
``figures`` and ``discussion``, e.g. :class:`anmrehab.experiments.common.ExperimentResult`)
and the run folder's manifest; the experiment supplies the header lines and reading notes
(:class:`anmrehab.report.document.Report`). :func:`anmrehab.report.document.write_report`
writes the files.
"""

from __future__ import annotations

from anmrehab.report.tables import to_markdown

__all__ = ["render_markdown"]


def render_markdown(
    sections,
    manifest: dict,
    *,
    title: str,
    header: list[str],
    reading: list[str],
    banner: str | None = None,
) -> str:
    """The whole report as Markdown (figures linked as ``<id>.png`` beside it).

    ``header`` are Markdown list lines (where the numbers came from); ``reading`` the notes of
    "How to read the tables" (an empty list leaves the section out); ``banner`` (e.g. a
    synthetic-data warning) is printed in bold under the title.
    """
    out = [f"# {title}", ""]
    if banner:
        out += [f"**{banner}**", ""]
    out += header
    out.append("")
    if reading:
        out += ["## How to read the tables", ""] + [f"- {x}" for x in reading] + [""]
    for sec in sections:
        out += [f"## {sec.title}", "", sec.description, ""]
        for t in sec.tables:
            out += [to_markdown(t), ""]
            if t.findings:
                out += ["Findings:", ""] + [f"- {f}" for f in t.findings] + [""]
        for f in sec.figures:
            out += [f"![{f.title}]({f.id}.png)", ""]
            if f.caption:
                out += [f"*{f.caption}*", ""]
        if sec.discussion:
            out += ["### What differs and why", ""] + [f"- {d}" for d in sec.discussion] + [""]
    return "\n".join(out).rstrip() + "\n"
