"""A whole report written to a folder: every table, every figure, and the report itself.

:class:`Report` is how one experiment's report looks (its title, the header lines that say
where the numbers came from, the reading notes, the file stem, and an optional banner such as
"synthetic data"); :func:`write_report` writes, per table, a CSV (``<id>.csv``, and
``<id>_seeds.csv`` per seed) and a Markdown table (``<id>.md``), every figure as a PNG, and
``<stem>.md`` and ``<stem>.html`` gathering them all. With a banner, every file says it: the
first line of each CSV and Markdown file, the report's title and each figure's title.
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from anmrehab.atomic import atomic_write_text
from anmrehab.report.figures import draw
from anmrehab.report.html import render_html
from anmrehab.report.markdown import render_markdown
from anmrehab.report.tables import write_table

__all__ = [
    "OURS_AND_PAPER",
    "Report",
    "fmt_seconds",
    "machine_line",
    "params_lines",
    "write_report",
]

#: The first reading note of a reproduction's report.
OURS_AND_PAPER = (
    "Ours: the median across seeds with the inter-quartile range in brackets; the paper: its "
    "single run, in the column marked (paper)."
)


def fmt_seconds(seconds) -> str:
    """``42 s`` or ``3.5 min`` (``?`` if unknown)."""
    if seconds is None:
        return "?"
    s = float(seconds)
    return f"{s:.0f} s" if s < 120 else f"{s / 60:.1f} min"


def machine_line(manifest: dict) -> str:
    """``- Machine: CPU, cores, platform, Python, numpy, numba`` from a manifest."""
    m = manifest.get("machine", {})
    return (
        f"- Machine: {m.get('cpu', '?')}, {m.get('cores', '?')} cores, {m.get('platform', '?')}, "
        f"Python {m.get('python', '?')}, numpy {m.get('numpy', '?')}, numba {m.get('numba', '?')}."
    )


def params_lines(settings: dict) -> list[str]:
    """The ANM parameters a run folder used, and the scale's overrides if it has any."""
    lines = [
        f"- ANM parameters (digest `{settings.get('params_digest', '?')}`): "
        + ", ".join(f"`{k}={v}`" for k, v in settings.get("params", {}).items())
        + "."
    ]
    overrides = settings.get("scale", {}).get("overrides")
    if overrides:
        lines.append(
            "- Overrides at this scale: "
            + ", ".join(f"`{k}={v}`" for k, v in overrides.items())
            + "."
        )
    return lines


@dataclass(frozen=True)
class Report:
    """How a report looks. ``header(manifest)`` gives its Markdown list lines; ``banner``
    (manifest → line or None) flags every file, and prefixes the title and the figure titles
    with ``flag_prefix``."""

    title: str
    header: Callable[[dict], list[str]]
    reading: list[str] = field(default_factory=list)
    stem: str = "report"
    banner: Callable[[dict], str | None] | None = None
    flag_prefix: str = "SYNTHETIC DATA — "


def _sections(sections, prefix: str | None, figures: bool) -> list:
    """Copies of the sections without figures, or with their titles prefixed."""
    out = []
    for sec in sections:
        s = copy.copy(sec)
        s.figures = []
        if figures:
            for f in sec.figures:
                g = copy.copy(f)
                if prefix:
                    g.title = prefix + f.title
                s.figures.append(g)
        out.append(s)
    return out


def write_report(
    out: str | Path, sections, manifest: dict, report: Report, *, figures: bool = True
) -> list[Path]:
    """Write every table, figure (unless ``figures`` is False: then the report leaves them
    out too), ``<stem>.md`` and ``<stem>.html`` to ``out``; return the files written."""
    out = Path(out)
    flag = report.banner(manifest) if report.banner is not None else None
    sections = _sections(sections, report.flag_prefix if flag else None, figures)
    written: list[Path] = []
    for sec in sections:
        for t in sec.tables:
            written += write_table(t, out, banner=flag)
        for f in sec.figures:
            written.append(draw(f, out / f"{f.id}.png"))
    title = (report.flag_prefix if flag else "") + report.title
    kw = {"title": title, "header": report.header(manifest), "reading": report.reading}
    md = render_markdown(sections, manifest, banner=flag, **kw)
    html = render_html(sections, manifest, banner=flag, **kw)
    written.append(atomic_write_text(out / f"{report.stem}.md", md))
    written.append(atomic_write_text(out / f"{report.stem}.html", html))
    return written
