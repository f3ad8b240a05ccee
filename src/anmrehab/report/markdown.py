"""The reproduction report as Markdown, and :func:`write_report`, which writes every file.

A report is a list of sections (objects with ``name``, ``title``, ``description``, ``tables``,
``figures`` and ``discussion``, e.g. :class:`anmrehab.experiments.common.ExperimentResult`)
and the run folder's manifest. Per table, :func:`write_report` writes a CSV (``<id>.csv``, and
``<id>_seeds.csv`` per seed), a Markdown table (``<id>.md``) and its PNG figures; then
``report.md`` and ``report.html`` gather them all.
"""

from __future__ import annotations

import copy
from pathlib import Path

from anmrehab.atomic import atomic_write_text
from anmrehab.report import html as html_report
from anmrehab.report.figures import draw
from anmrehab.report.tables import to_markdown, write_table

__all__ = ["header_lines", "render_markdown", "write_report"]


def _fmt_s(seconds) -> str:
    if seconds is None:
        return "?"
    s = float(seconds)
    return f"{s:.0f} s" if s < 120 else f"{s / 60:.1f} min"


def header_lines(manifest: dict) -> list[str]:
    """Where the numbers came from: version, scale, seeds, machine, times (Markdown lines)."""
    st = manifest.get("settings", {})
    sc = st.get("scale", {})
    m = manifest.get("machine", {})
    inv = manifest.get("invocations", [{}])[-1]
    seeds = st.get("seeds", [])
    lines = [
        f"- anmrehab {st.get('anmrehab_version', '?')}, scale **{sc.get('name', '?')}** "
        f"({sc.get('description', '')}), {len(seeds)} seeds ({', '.join(map(str, seeds))}).",
        f"- Command: `anmrehab reproduce world --scale {sc.get('name', '?')} --seeds "
        f"{len(seeds)} --out DIR`; executor: {inv.get('executor', '?')}.",
        f"- Machine: {m.get('cpu', '?')}, {m.get('cores', '?')} cores, {m.get('platform', '?')}, "
        f"Python {m.get('python', '?')}, numpy {m.get('numpy', '?')}, numba {m.get('numba', '?')}.",
        f"- Runs: {manifest.get('runs_total', '?')} ({manifest.get('cycles_total', 0):,} "
        f"learning cycles); wall time {_fmt_s(manifest.get('wall_time_s'))}, run time summed "
        f"over runs {_fmt_s(manifest.get('run_time_s'))}.",
        f"- Cycle counts: Table 3 runs {sc.get('perpetual_cycles')} cycles, read at "
        f"{sc.get('report_cycle')}; adaptive stages {sc.get('adaptive_cycles')} cycles each; "
        f"transfer source {sc.get('transfer_source_cycles')} and target "
        f"{sc.get('transfer_cycles')} cycles; cross-task source {sc.get('cross_source_cycles')} "
        f"cycles, read {sc.get('cross_cycles')} cycle after the switch.",
        f"- ANM parameters (digest `{st.get('params_digest', '?')}`): "
        + ", ".join(f"`{k}={v}`" for k, v in st.get("params", {}).items())
        + ".",
    ]
    if sc.get("overrides"):
        lines.append(
            "- Overrides at this scale: "
            + ", ".join(f"`{k}={v}`" for k, v in sc["overrides"].items())
            + "."
        )
    return lines


READING = [
    "Ours: the median across seeds with the inter-quartile range in brackets; the paper: its "
    "single run, in the column marked (paper).",
    "DTW (Eq. 3) is the sum of the per-axis DTWs of the fingertip's x, y and z. Ours is in "
    "metres on our MuJoCo arm; the paper's V-REP units are not stated and its arm differs, so "
    "raw DTWs are not comparable across the two. Improvement rates, R² and rankings are.",
    "Best-constant DTW: the DTW of the best flat line (every point at the target's per-axis "
    "median, SPEC §1.4). An improvement rate measured from a random start says little unless "
    "the result is also well below this floor.",
]


def render_markdown(
    sections,
    manifest: dict,
    *,
    title: str,
    header: list[str] | None = None,
    reading: list[str] | None = None,
    banner: str | None = None,
) -> str:
    """The whole report as Markdown (figures linked as ``<id>.png`` beside it).

    ``header`` (Markdown list lines) and ``reading`` default to the Artificial World's
    :func:`header_lines` and :data:`READING`; ``banner`` (e.g. a synthetic-data warning) is
    printed in bold under the title.
    """
    out = [f"# {title}", ""]
    if banner:
        out += [f"**{banner}**", ""]
    out += header_lines(manifest) if header is None else header
    out.append("")
    reading = READING if reading is None else reading
    if reading:  # an empty list leaves the section out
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


def _without_figures(section):
    sec = copy.copy(section)
    sec.figures = []
    return sec


def write_report(
    out: str | Path,
    sections,
    manifest: dict,
    *,
    title: str = "Artificial World reproduction: Tables 3–11",
    figures: bool = True,
) -> list[Path]:
    """Write every table (CSV, Markdown), figure (PNG), ``report.md`` and ``report.html``.

    With ``figures=False`` no PNG is drawn and the reports leave the figures out.
    """
    out = Path(out)
    written: list[Path] = []
    if not figures:
        sections = [_without_figures(sec) for sec in sections]
    for sec in sections:
        for t in sec.tables:
            written += write_table(t, out)
        for f in sec.figures:
            written.append(draw(f, out / f"{f.id}.png"))
    written.append(
        atomic_write_text(out / "report.md", render_markdown(sections, manifest, title=title))
    )
    written.append(
        atomic_write_text(
            out / "report.html", html_report.render_html(sections, manifest, title=title)
        )
    )
    return written
