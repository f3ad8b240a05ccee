"""The landing page of a results folder: ``index.html``, a link to every report and plan in it.

:func:`find_entries` walks the folder (not ``runs/`` folders) and finds

- **reports**: a ``report.html`` or ``compare.html`` (or, without one, its ``.md``) beside a
  ``manifest.json``; with the ``<stem>_verdict.json`` the report wrote beside it, the entry
  carries every table's verdict and where the ANM stands against the baselines;
- **plans**: a ``plan.json`` beside ``plan.html`` (or ``plan.md``): patient, movement, the
  matched healthy participant, stages passed and refused;
- **notes**: any other Markdown file at the top of the folder (e.g. ``learning_check.md``).

:func:`index_page` lays them out; :func:`write_index` writes ``<folder>/index.html``. The page
is made from the files alone (nothing is timed or dated at writing), so the same folder gives
the same page, and it links only to files that exist. It needs no network and no script.
"""

from __future__ import annotations

import html
import json
from dataclasses import dataclass, field
from pathlib import Path

from anmrehab.atomic import atomic_write_text
from anmrehab.report.html_parts import inline
from anmrehab.report.verdict import STATUSES, status_class

__all__ = ["INDEX", "Entry", "find_entries", "index_page", "write_index"]

INDEX = "index.html"
_PAGES = ("report", "compare")
FLAG = "SYNTHETIC DATA — "
#: How many tables have each status, said as a phrase.
_SAID = {
    "reproduces": ("reproduces", "reproduce"),
    "partly": ("partly", "partly"),
    "does not reproduce": ("does not", "do not"),
    "undecided": ("undecided", "undecided"),
}
_CSS = """
body { font-family: system-ui, -apple-system, 'Segoe UI', sans-serif; max-width: 1100px;
       margin: 0 auto 3em; padding: 0 1em; color: #222; line-height: 1.45; }
h1 { font-size: 1.6em; margin-top: 0.8em; } h2 { margin-top: 1.6em; border-bottom: 1px solid #ccc; }
.card { border: 1px solid #d8dbe0; border-radius: 6px; padding: 0.6em 1em; margin: 0.8em 0;
        background: #fff; }
.card h3 { margin: 0.2em 0 0.3em; font-size: 1.08em; }
.synthetic { display: inline-block; background: #b00020; color: #fff; font-size: 0.8em;
             font-weight: 600; padding: 1px 7px; border-radius: 4px; margin-left: 0.4em; }
.meta { color: #555; font-size: 0.9em; margin: 0.2em 0; }
.links a { margin-right: 1em; }
.tables { display: flex; flex-wrap: wrap; gap: 6px; margin: 0.5em 0; padding: 0; list-style: none; }
.tables li { font-size: 0.86em; }
.badge { display: inline-block; padding: 1px 8px; border-radius: 10px; font-weight: 600;
         white-space: nowrap; }
.st-reproduces { background: #dff3e4; color: #11602b; }
.st-partly { background: #fff1cc; color: #7a5200; }
.st-does-not-reproduce { background: #fbe0e3; color: #9b0018; }
.st-undecided { background: #eceff3; color: #444; }
ul.standing { font-size: 0.9em; margin: 0.3em 0; }
code { background: #f4f4f4; padding: 0 3px; }
"""


@dataclass
class Entry:
    """One thing the landing page links: a report, a plan or a note."""

    kind: str  # "report", "plan" or "note"
    folder: str  # relative to the results folder ("" for its top)
    title: str
    links: list[tuple[str, str]]  # (label, relative path), every one an existing file
    meta: list[str] = field(default_factory=list)
    synthetic: bool = False
    tables: list[dict] = field(default_factory=list)  # id, label, status, page anchor
    standing: list[tuple[str, list[str]]] = field(default_factory=list)  # (table, lines)
    note: str = ""


def _json(path: Path) -> dict:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}


def _rel(path: Path, root: Path) -> str:
    return path.relative_to(root).as_posix()


def _label(title: str) -> str:
    head = title.split(":", 1)[0]
    return head if head.startswith("Table") else title


def _command(manifest: dict, folder: str) -> str:
    st = manifest.get("settings", {})
    cmd = manifest.get("command", "anmrehab")
    bits = [cmd]
    if st.get("suite"):
        bits.append(f"--suite {st['suite']}")
    if st.get("scale", {}).get("name"):
        bits.append(f"--scale {st['scale']['name']}")
    if st.get("seeds"):
        bits.append(f"--seeds {len(st['seeds'])}")
    return " ".join([*bits, f"--out {folder or '.'}"])


def _report(folder: Path, root: Path, stem: str) -> Entry | None:
    page = folder / f"{stem}.html"
    md = folder / f"{stem}.md"
    if not (page.is_file() or md.is_file()):
        return None
    man = _json(folder / "manifest.json")
    ver = _json(folder / f"{stem}_verdict.json")
    rel = _rel(folder, root)
    links = [(name, _rel(p, root)) for name, p in (("page", page), ("Markdown", md),
             ("manifest", folder / "manifest.json")) if p.is_file()]  # fmt: skip
    main = _rel(page, root) if page.is_file() else _rel(md, root)
    title = (ver.get("title") or _first_heading(md) or rel).removeprefix(FLAG)
    st = man.get("settings", {})
    seeds = st.get("seeds", [])
    meta = []
    if st.get("scale"):
        meta.append(
            f"scale {st['scale'].get('name', '?')}, {len(seeds)} seed"
            + ("" if len(seeds) == 1 else "s")
            + (f", anmrehab {st['anmrehab_version']}" if st.get("anmrehab_version") else "")
            + (f", finished {man['finished'][:10]}" if man.get("finished") else "")
        )
    if man:
        meta.append(f"made with `{_command(man, rel)}`")
    tables, standing = [], []
    for t in ver.get("tables", []):
        label = _label(t["title"])
        if t.get("status"):
            tables.append(
                {"label": label, "status": t["status"], "href": f"{main}#{t['id']}",
                 "measure": t.get("measure", "")}
            )  # fmt: skip
        if t.get("standing"):
            standing.append((label, list(t["standing"])))
    synthetic = bool(man.get("synthetic") or st.get("data", {}).get("synthetic") or
                     ver.get("banner"))  # fmt: skip
    note = "" if ver else "No verdict recorded: this report predates them; regenerate it."
    return Entry("report", rel, title, links, meta, synthetic, tables, standing, note)


def _first_heading(md: Path) -> str:
    try:
        for line in md.read_text(encoding="utf-8").splitlines():
            if line.startswith("# "):
                return line[2:].strip()
    except OSError:
        pass
    return ""


def _plan(folder: Path, root: Path) -> Entry | None:
    info = _json(folder / "plan.json")
    if not info:
        return None
    rel = _rel(folder, root)
    links = [(name, _rel(p, root)) for name, p in (("page", folder / "plan.html"),
             ("Markdown", folder / "plan.md"), ("plan.json", folder / "plan.json"),
             ("arm.urdf", folder / "arm.urdf")) if p.is_file()]  # fmt: skip
    match = info.get("match", {})
    stages = info.get("stages", [])
    n_acc = sum(bool(st.get("accepted", True)) for st in stages)
    n_ref = len(stages) - n_acc
    title = (
        f"Progressive plan for {info.get('patient', '?')}: {info.get('movement', '?')} with "
        f"the {'left' if info.get('side') == 'L' else 'right'} arm"
    )
    meta = [
        f"matched to {match.get('healthy', '?')} ({match.get('compensation', 'LnFwr')}, "
        f"{match.get('metric', '?')})"
        + (f"; learner {info['learner']}" if info.get("learner") else "")
        + f"; {len(stages)} stages, {n_acc} passed the limit checks, {n_ref} refused",
    ]
    if info.get("command"):
        meta.append(f"made with `{info['command']}`")
    return Entry("plan", rel, title, links, meta, bool(info.get("synthetic")))


def find_entries(root: str | Path) -> list[Entry]:
    """Every report, plan and note under ``root`` (see the module docstring), in a fixed
    order: reports, then plans, then notes, each by folder."""
    root = Path(root)
    reports, plans = [], []
    for folder in sorted([root, *(p for p in root.rglob("*") if p.is_dir())]):
        if "runs" in folder.relative_to(root).parts:
            continue
        for stem in _PAGES:
            e = _report(folder, root, stem)
            if e is not None and (folder / "manifest.json").is_file():
                reports.append(e)
        p = _plan(folder, root)
        if p is not None:
            plans.append(p)
    notes = [
        Entry("note", "", _first_heading(md) or md.stem, [("Markdown", md.name)])
        for md in sorted(root.glob("*.md"))
    ]
    order = {"world": 0, "toronto": 1, "compare/world": 2, "compare/toronto": 3}
    reports.sort(key=lambda e: (order.get(e.folder, 4), e.folder))
    return reports + plans + notes


def _links(e: Entry) -> str:
    return "".join(f"<a href='{html.escape(h)}'>{html.escape(lab)}</a>" for lab, h in e.links)


def _card(e: Entry) -> str:
    flag = "<span class='synthetic'>SYNTHETIC DATA</span>" if e.synthetic else ""
    main = e.links[0][1] if e.links else ""
    parts = [
        f"<div class='card'><h3><a href='{html.escape(main)}'>{html.escape(e.title)}</a>{flag}"
        "</h3>",
        f"<p class='meta'>{html.escape(e.folder or '.')}/ · <span class='links'>{_links(e)}"
        "</span></p>",
    ]
    parts += [f"<p class='meta'>{inline(m)}</p>" for m in e.meta]
    if e.tables:
        counts = {s: sum(t["status"] == s for t in e.tables) for s in STATUSES}
        said = ", ".join(f"{n} {_SAID[s][n != 1]}" for s, n in counts.items() if n)
        parts.append(
            f"<p class='meta'>Verdict on {len(e.tables)} of the paper's tables: "
            f"{html.escape(said)}.</p><ul class='tables'>"
        )
        parts += [
            f"<li><a href='{html.escape(t['href'])}' title='{html.escape(t['measure'])}'>"
            f"{html.escape(t['label'])}</a> <span class='badge {status_class(t['status'])}'>"
            f"{html.escape(t['status'])}</span></li>"
            for t in e.tables
        ]
        parts.append("</ul>")
    if e.standing:
        parts.append("<p class='meta'>The ANM against the baselines:</p><ul class='standing'>")
        for label, lines in e.standing:
            if len(lines) == 1:
                parts.append(f"<li>{html.escape(label)}: {inline(lines[0])}</li>")
            else:
                sub = "".join(f"<li>{inline(x)}</li>" for x in lines)
                parts.append(f"<li>{html.escape(label)}:<ul>{sub}</ul></li>")
        parts.append("</ul>")
    if e.note:
        parts.append(f"<p class='meta'><i>{html.escape(e.note)}</i></p>")
    parts.append("</div>")
    return "\n".join(parts)


def index_page(root: str | Path, *, title: str = "anmrehab results") -> str:
    """The landing page of ``root`` as HTML (links relative to ``root``)."""
    entries = find_entries(root)
    parts = [
        "<!doctype html><html lang='en'><head><meta charset='utf-8'>"
        "<meta name='viewport' content='width=device-width, initial-scale=1'>"
        f"<title>{html.escape(title)}</title><style>{_CSS}</style></head><body>",
        f"<h1>{html.escape(title)}</h1>",
        "<p>The reproductions of the paper's tables (Chen &amp; Cheng, <i>Actuators</i> 2024), "
        "the comparison with baselines, and the rehabilitation plans in this folder. Each "
        "report opens with its verdict: which tables reproduce within our seeds' spread, and "
        "where the ANM stands against the baselines. Results from the synthetic stand-in for "
        "the Toronto data say nothing about real people.</p>",
    ]
    for kind, heading in (("report", "Reports"), ("plan", "Rehabilitation plans"),
                          ("note", "Notes")):  # fmt: skip
        group = [e for e in entries if e.kind == kind]
        if group:
            parts.append(f"<h2 id='{kind}s'>{heading}</h2>")
            parts += [_card(e) for e in group]
    if not entries:
        parts.append("<p>Nothing here yet.</p>")
    parts.append("</body></html>\n")
    return "\n".join(parts)


def write_index(root: str | Path) -> Path:
    """Write ``<root>/index.html`` (:func:`index_page`); return its path."""
    root = Path(root)
    return atomic_write_text(root / INDEX, index_page(root))
