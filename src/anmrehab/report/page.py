"""A report page as data: everything ``report.html`` and ``report.md`` show, built once.

:func:`report_page` takes the sections (objects with ``name``, ``title``, ``description``,
``tables``, ``figures`` and ``discussion``, e.g.
:class:`anmrehab.experiments.framework.result.ExperimentResult`), the run folder's manifest
and how the report looks (:class:`anmrehab.report.document.Report`), and returns a
:class:`ReportPage`. The templates lay it out, answer first:

1. the banner (synthetic data), the link back to the results' landing page, the title and
   one line of what was run;
2. the **verdict**: how many of the paper's tables reproduce, a badge per table, where the ANM
   stands against the baselines, then what each verdict rests on (its checks) and the rule;
3. the contents, how to read the tables, every section (each table with its notes, findings
   and the figures that belong beside it, the section's other figures, what differs and why);
4. how the numbers were made (the report's header lines) and, in the footer, the provenance.

Nothing here writes HTML or Markdown; every id a page uses is checked to be unique.
"""

from __future__ import annotations

import unicodedata
from collections import Counter
from dataclasses import dataclass, field

from anmrehab.provenance import Provenance
from anmrehab.report.tables import Cell, Header, display_cells, has_detail, minus_signs
from anmrehab.report.tables import to_markdown as table_markdown
from anmrehab.report.verdict import STATUSES, count_phrase, status_class

__all__ = [
    "FigureView",
    "ReportPage",
    "SectionView",
    "TableView",
    "VerdictRow",
    "github_slug",
    "manifest_provenance",
    "report_page",
    "split_figures",
    "table_label",
]

#: What a page that compares none of the paper's tables says at its verdict.
NO_TABLES = "None of the paper's tables is compared here; this is where the ANM stands."
#: What a verdict without checks says.
NO_CHECK = "No check could be made: too few rows or cells that both tables fill."
#: How each check is marked, and its symbol in Markdown.
MARKS = {True: ("pass", "✓"), False: ("fail", "✗"), None: ("open", "?")}


def github_slug(heading: str) -> str:
    """The anchor a code host (GitHub) gives a Markdown heading: lower case; letters, marks,
    digits, ``_`` and ``-`` kept, every other character dropped (``²``, ``→``, ``×``,
    punctuation); each space a ``-``."""
    out = []
    for ch in heading.strip().lower():
        cat = unicodedata.category(ch)
        if ch == " ":
            out.append("-")
        elif ch == "-" or cat[0] in "LM" or cat in ("Nd", "Pc"):
            out.append(ch)
    return "".join(out)


def table_label(title: str) -> str:
    """``Table 3`` of ``Table 3: perpetual learning …`` (a title that names no table: itself)."""
    head = title.split(":", 1)[0]
    return head if head.startswith("Table") else title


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


@dataclass(frozen=True)
class CheckView:
    mark: str  # "pass", "fail" or "open"
    symbol: str  # ✓, ✗ or ?
    text: str


@dataclass(frozen=True)
class VerdictRow:
    """One table's verdict: what was compared, the status and the checks made."""

    id: str
    label: str
    measure: str
    status: str
    checks: tuple[CheckView, ...]
    title: str = ""  # the table's title (its heading in the Markdown)

    @property
    def status_class(self) -> str:
        return status_class(self.status)

    @property
    def md_anchor(self) -> str:
        """The anchor of the table's heading in the Markdown (a code host's)."""
        return github_slug(self.title or self.label)


@dataclass(frozen=True)
class StandingView:
    """Where the ANM stands against the baselines in one table."""

    id: str
    label: str
    lines: tuple[str, ...]


@dataclass(frozen=True)
class FigureView:
    id: str
    title: str
    caption: str
    src: str
    size: tuple[int, int] | None  # CSS px (its own size), if known


@dataclass
class TableView:
    """A table as shown: its headline (and detail) cells, notes, findings and figures."""

    id: str
    title: str
    headline: tuple[list[Header], list[list[Cell]]]
    detail: tuple[list[Header], list[list[Cell]]] | None
    notes: list[str]
    findings: list[str]
    figures: list[FigureView]
    markdown: str  # the table in Markdown (headline, detail, notes), as ``<id>.md`` holds it

    @property
    def detail_names(self) -> str:
        """The columns of the detail table (its keys aside), for "More columns: …"."""
        return ", ".join(h.text for h in self.detail[0] if not h.key) if self.detail else ""


@dataclass
class SectionView:
    id: str  # ``sec-<name>``
    title: str
    description: str
    tables: list[TableView]
    figures: list[FigureView]
    discussion: list[str]


@dataclass
class ReportPage:
    """Everything a report page shows (the module docstring)."""

    title: str
    banner: str | None
    lead: str  # one line of what was run (Markdown)
    summary: str  # "Of the paper's 9 tables, 3 reproduce, …" ("" without verdicts)
    verdicts: list[VerdictRow]
    standing: list[StandingView]
    verdict_note: str  # how the checks compare (Markdown)
    rule: str  # how the checks make a verdict (Markdown)
    reading: list[str]
    sections: list[SectionView]
    runs: list[str]  # how the numbers were made (Markdown list items, "- …")
    provenance: Provenance | None
    index_href: str | None
    ids: list[str] = field(default_factory=list)

    def md_anchor(self, heading: str) -> str:
        return github_slug(heading)


def manifest_provenance(manifest: dict) -> Provenance | None:
    """The provenance a run folder's manifest records (older manifests: what they hold)."""
    if manifest.get("provenance"):
        return Provenance.from_dict(manifest["provenance"])
    if not manifest.get("machine"):  # not a run folder's manifest
        return None
    st = manifest.get("settings", {})
    return Provenance(
        version=str(st.get("anmrehab_version", "?")),
        commit=None,
        dirty=None,
        date=str(manifest.get("finished") or manifest.get("started") or "?"),
        command=str(manifest.get("command", "?")),
        machine=dict(manifest.get("machine") or {}),
        seeds=tuple(int(s) for s in st.get("seeds") or ()),
    )


def _lead(manifest: dict, prov: Provenance | None) -> str:
    st = manifest.get("settings", {})
    bits = []
    if st.get("suite"):
        bits.append(f"suite **{st['suite']}**")
    scale = st.get("scale", {}).get("name")
    if scale:
        bits.append(f"scale **{scale}**")
    seeds = st.get("seeds", [])
    if seeds:
        bits.append(f"{len(seeds)} seed{'' if len(seeds) == 1 else 's'}")
    if prov is not None:
        bits.append(f"anmrehab {prov.version}")
        if prov.commit:
            bits.append(f"commit `{prov.commit[:12]}`" + (" (modified)" if prov.dirty else ""))
        bits.append(prov.date[:10])
    return " · ".join(bits)


def _verdicts(sections) -> tuple[list[VerdictRow], list[StandingView]]:
    rows, standing = [], []
    for sec in sections:
        for t in sec.tables:
            label = table_label(t.title)
            if t.verdict is not None:
                v = t.verdict
                checks = tuple(CheckView(*MARKS[c.passed], minus_signs(c.text)) for c in v.checks)
                rows.append(VerdictRow(t.id, label, v.measure, v.status, checks, t.title))
            if t.standing:
                standing.append(StandingView(t.id, label, tuple(t.standing)))
    return rows, standing


def _summary(rows: list[VerdictRow]) -> str:
    if not rows:
        return ""
    counts = Counter(r.status for r in rows)
    n = len(rows)
    return (
        f"Of the paper's {n} table{'' if n == 1 else 's'} compared here: "
        f"{count_phrase({s: counts.get(s, 0) for s in STATUSES})}."
    )


def _figure(f, sizes: dict) -> FigureView:
    return FigureView(f.id, f.title, f.caption, f"{f.id}.png", sizes.get(f.id))


def _check_ids(ids: list[str]) -> None:
    dup = [i for i, n in Counter(ids).items() if n > 1]
    if dup:
        raise ValueError(f"report page: element id(s) used twice: {', '.join(dup)}")


def report_page(
    sections,
    manifest: dict,
    *,
    title: str,
    header: list[str],
    reading: list[str],
    banner: str | None = None,
    verdict_note: str = "",
    rule: str = "",
    figure_sizes: dict | None = None,
    index_href: str | None = None,
) -> ReportPage:
    """The page of a report (the module docstring). ``header``: the Markdown list lines of
    how the numbers were made; ``reading``: the notes of "How to read the tables" (empty: no
    such section); ``figure_sizes``: figure id → its own size in CSS px."""
    sizes = figure_sizes or {}
    prov = manifest_provenance(manifest)
    verdicts, standing = _verdicts(sections)
    views = []
    ids = ["contents", "runs"]
    if verdicts or standing:
        ids.append("verdict")
    if standing:
        ids.append("standing")
    if verdicts:
        ids.append("checks")
    if reading:
        ids.append("reading")
    for sec in sections:
        beside, rest = split_figures(sec)
        tables = []
        for t in sec.tables:
            figs = [_figure(f, sizes) for f in beside.get(t.id, [])]
            tables.append(
                TableView(
                    t.id,
                    t.title,
                    display_cells(t, "headline"),
                    display_cells(t, "detail") if has_detail(t) else None,
                    list(t.notes),
                    [minus_signs(f) for f in t.findings],
                    figs,
                    table_markdown(t),
                )
            )
            ids += [t.id, *(f"fig-{f.id}" for f in figs)]
        figs = [_figure(f, sizes) for f in rest]
        ids += [f"sec-{sec.name}", *(f"fig-{f.id}" for f in figs)]
        views.append(
            SectionView(
                f"sec-{sec.name}", sec.title, sec.description, tables, figs, list(sec.discussion)
            )
        )
    _check_ids(ids)
    return ReportPage(
        title=title,
        banner=banner,
        lead=_lead(manifest, prov),
        summary=_summary(verdicts) or (NO_TABLES if standing else ""),
        verdicts=verdicts,
        standing=standing,
        verdict_note=verdict_note if verdicts else "",
        rule=rule if verdicts else "",
        reading=list(reading),
        sections=views,
        runs=list(header),
        provenance=prov,
        index_href=index_href,
        ids=ids,
    )
