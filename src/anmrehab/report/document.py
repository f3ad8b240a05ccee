"""A whole report written to a folder: every table, every figure, and the report itself.

:class:`Report` is how one experiment's report looks (its title, the header lines that say
where the numbers came from, the reading notes, the file stem, and an optional banner such as
"synthetic data"); :func:`write_report` writes, per table, a CSV (``<id>.csv``, and
``<id>_seeds.csv`` per seed) and a Markdown table (``<id>.md``), every figure as a PNG,
``<stem>.md`` and ``<stem>.html`` gathering them all (one :class:`~anmrehab.report.page.ReportPage`
rendered by the templates ``report.md`` and ``report.html``), and ``<stem>_verdict.json``: the
verdict of every table and where the ANM stands against the baselines, which the landing page
(:mod:`anmrehab.report.index`) reads. With a banner, every file says it: the first line of each
CSV and Markdown file, the report's title and each figure's title.

The header's wall time is the manifest's: ``write_report`` takes a ``finish`` hook that
completes the run folder's manifest once the tables and figures are written, and writes the
pages from the manifest it returns.
"""

from __future__ import annotations

import copy
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from PIL import Image

from anmrehab.atomic import atomic_write_json, atomic_write_text
from anmrehab.report.figures import draw
from anmrehab.report.page import ReportPage, report_page
from anmrehab.report.tables import write_table
from anmrehab.report.templating import markdown_table, render
from anmrehab.report.verdict import RULE

__all__ = [
    "MORE_COLUMNS",
    "OURS_AND_PAPER",
    "VERDICT_NOTE",
    "Report",
    "css_size",
    "dtw_note",
    "fmt_seconds",
    "params_lines",
    "plural",
    "render_html",
    "render_markdown",
    "runs_line",
    "seeds_phrase",
    "summary",
    "write_report",
]

#: The first reading note of a reproduction's report.
OURS_AND_PAPER = (
    "Ours: the median across seeds with the inter-quartile range under it (in brackets in the "
    "Markdown files); the paper's: its single run, in the shaded column marked (paper). A "
    "dash (—) is a value the table does not have: e.g. a row only the paper has."
)

#: The reading note on where a table's other columns are.
MORE_COLUMNS = (
    "On the HTML page each table shows the columns its findings quote, and 'More columns' under "
    "it opens the others; the Markdown tables and each table's CSV hold every column, its "
    "_seeds.csv every seed."
)


def dtw_note(what: str, points: int, paper: str, example: float) -> str:
    """The reading note on DTW units: what is summed, per point (``example``: a typical DTW),
    the ratio, the paper's."""
    return (
        f"DTW (Eq. 3) adds up, along the whole path, the distances between aligned points of "
        f"{what} on each of x, y and z, in metres; so it grows with the {points} points of a "
        f"trajectory: a DTW of {example:g} is {100 * example / points:.0f} cm a point, not a "
        f"{example:g} m error. So each of our DTW cells leads with its ratio to the target's "
        f"best-constant DTW (× b.c.; below 1 beats a flat line), or, for the best constant "
        f"itself, the DTW per point (cm/pt: the DTW over the {points} points, in cm), with its "
        f"spread in the same unit and the raw DTW (m) under it; the header names both units. "
        f"{paper} So raw DTWs are not comparable across the two; improvement rates, ratios, "
        f"ranks and who wins are."
    )


#: How the checks compare (the note under the verdict; :data:`~anmrehab.report.verdict.RULE`
#: says how they make a verdict).
VERDICT_NOTE = (
    "Each verdict compares what can be compared: improvement rates, who wins, and ranks, never "
    "raw DTWs (the units differ). 'Within our spread': the paper's single run lies inside the "
    "range of our seeds. Were the paper's run one more of our n seeds, that would happen in a "
    "share (n − 1)/(n + 1) of the rows; the check fails when fewer rows are inside than that "
    "share allows (one-sided binomial test at 5 %), passes when at least as many are inside as "
    "expected, and cannot decide in between. A rank check passes at a rank correlation of 0.5 "
    "or more that chance would give less than 5 % of the time, a who-wins check when our "
    "winner is the paper's in more rows than chance explains (sign test at 5 %)."
)


def plural(n: int, word: str, many: str | None = None) -> str:
    """``1 seed``, ``3 seeds``."""
    return f"{n} {word if n == 1 else (many or word + 's')}"


def seeds_phrase(seeds) -> str:
    """``1 seed (0)`` or ``3 seeds (0, 1, 2)``."""
    seeds = list(seeds)
    return f"{plural(len(seeds), 'seed')} ({', '.join(map(str, seeds))})"


def fmt_seconds(seconds) -> str:
    """``42 s`` or ``3.5 min`` (``?`` if unknown)."""
    if seconds is None:
        return "?"
    s = float(seconds)
    return f"{s:.0f} s" if s < 120 else f"{s / 60:.1f} min"


def runs_line(manifest: dict, what: str = "learning cycles", units: str = "cycles") -> str:
    """``- Runs: 102 (325,362 learning cycles); wall time 3.7 min, …`` from a manifest: the
    wall time it keeps (over every invocation, when the folder was resumed)."""
    inv = manifest.get("invocations", [])
    over = f" over {len(inv)} invocations" if len(inv) > 1 else ""
    return (
        f"- Runs: {manifest.get('runs_total', '?')} ({manifest.get(f'{units}_total', 0):,} "
        f"{what}); wall time {fmt_seconds(manifest.get('wall_time_s'))}{over}, run time "
        f"summed over runs {fmt_seconds(manifest.get('run_time_s'))}."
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
    """How a report looks. ``header(manifest)`` gives the Markdown list lines of how its
    numbers were made; ``banner`` (manifest → line or None) flags every file, and prefixes the
    title and the figure titles with ``flag_prefix``; ``index_href`` is the link back to the
    results' landing page (``results/index.html``, relative to the report's folder in the
    results' layout: ``results/world/``, ``results/compare/world/``)."""

    title: str
    header: Callable[[dict], list[str]]
    reading: list[str] = field(default_factory=list)
    stem: str = "report"
    banner: Callable[[dict], str | None] | None = None
    flag_prefix: str = "SYNTHETIC DATA — "
    verdict_note: str = VERDICT_NOTE
    rule: str = RULE
    index_href: str | None = "../index.html"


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


def css_size(png: Path) -> tuple[int, int] | None:
    """The size a PNG shows at on a page, in CSS px (96 an inch, from the dots per inch the
    PNG records; 96 if it records none)."""
    try:
        with Image.open(png) as im:
            dpi = float(im.info.get("dpi", (96, 96))[0]) or 96.0
            w, h = im.size
    except OSError:
        return None
    return round(w * 96 / dpi), round(h * 96 / dpi)


def summary(sections, manifest: dict, report: Report, title: str, flag: str | None) -> dict:
    """What ``<stem>_verdict.json`` holds: the report's title and scale, and per table its
    verdict and where the ANM stands against the baselines."""
    st = manifest.get("settings", {})
    tables = []
    for sec in sections:
        for t in sec.tables:
            if t.verdict is None and not t.standing:
                continue
            entry = {"id": t.id, "title": t.title, "standing": list(t.standing)}
            if t.verdict is not None:
                entry.update(t.verdict.to_dict())
            tables.append(entry)
    return {
        "title": title,
        "page": f"{report.stem}.html",
        "banner": flag,
        "command": manifest.get("command"),
        "provenance": manifest.get("provenance"),
        "scale": st.get("scale", {}).get("name"),
        "seeds": st.get("seeds", []),
        "status": manifest.get("status"),
        "tables": tables,
    }


def render_html(page: ReportPage) -> str:
    """The report page as HTML (template ``report.html``)."""
    return render(
        "report.html",
        page=page,
        title=page.title,
        banner=page.banner,
        index_href=page.index_href,
        provenance=page.provenance,
        page_class="report",
    )


def _md(text: str) -> str:
    return text.replace("\n", " ")


def render_markdown(page: ReportPage) -> str:
    """The report page as Markdown (template ``report.md``; its tables by
    :func:`~anmrehab.report.templating.markdown_table`)."""
    badges = markdown_table(
        ["table", "verdict", "compared"],
        [
            [f"[{v.label}](#{v.md_anchor})", f"**{v.status}**", _md(v.measure)]
            for v in page.verdicts
        ],
    )
    checks = markdown_table(
        ["table", "verdict", "what we see"],
        [
            [v.label, f"**{v.status}**", "<br>".join(f"{c.symbol} {c.text}" for c in v.checks)]
            for v in page.verdicts
        ],
    )
    text = render("report.md", page=page, verdict_badges=badges, verdict_checks=checks)
    return re.sub(r"\n{3,}", "\n\n", text).rstrip() + "\n"


def write_report(
    out: str | Path,
    sections,
    manifest: dict,
    report: Report,
    *,
    figures: bool = True,
    finish: Callable[[], dict] | None = None,
) -> list[Path]:
    """Write every table, figure (unless ``figures`` is False: then the report leaves them
    out too), ``<stem>.md``, ``<stem>.html`` and ``<stem>_verdict.json`` to ``out``; return the
    files written. ``finish()``, if given, is called before the pages are written and returns
    the manifest they describe (so that its wall time includes the figures)."""
    out = Path(out)
    flag = report.banner(manifest) if report.banner is not None else None
    sections = _sections(sections, report.flag_prefix if flag else None, figures)
    written: list[Path] = []
    sizes = {}
    for sec in sections:
        for t in sec.tables:
            written += write_table(t, out, banner=flag)
        for f in sec.figures:
            path = draw(f, out / f"{f.id}.png")
            written.append(path)
            sizes[f.id] = css_size(path)
    if finish is not None:
        manifest = finish()
    title = (report.flag_prefix if flag else "") + report.title
    page = report_page(
        sections,
        manifest,
        title=title,
        header=report.header(manifest),
        reading=report.reading,
        banner=flag,
        verdict_note=report.verdict_note,
        rule=report.rule,
        figure_sizes=sizes,
        index_href=report.index_href,
    )
    md = render_markdown(page)
    html = render_html(page)
    written.append(atomic_write_text(out / f"{report.stem}.md", md))
    written.append(atomic_write_text(out / f"{report.stem}.html", html))
    written.append(
        atomic_write_json(
            out / f"{report.stem}_verdict.json", summary(sections, manifest, report, title, flag)
        )
    )
    return written
