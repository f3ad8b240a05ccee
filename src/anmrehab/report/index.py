"""The landing page of a results folder: ``index.html``, a link to every report and plan in it.

:func:`find_entries` walks the folder (not ``runs/`` folders) and finds

- **reports**: a ``report.html`` or ``compare.html`` (or, without one, its ``.md``) beside a
  ``manifest.json``; with the ``<stem>_verdict.json`` the report wrote beside it, the entry
  carries every table's verdict and where the ANM stands against the baselines;
- **plans**: a ``plan.json`` beside ``plan.html`` (or ``plan.md``): patient, movement, the
  matched healthy participant, stages passed and refused;
- **notes**: any other Markdown file at the top of the folder (e.g. ``learning_check.md``),
  with its HTML page if it has one, and its answer (the first line under its title).

:func:`index_page` lays them out (template ``index.html``); :func:`write_index` writes
``<folder>/index.html``. The page is made from the files alone (nothing is timed or dated at
writing), so the same folder gives the same page, and it links only to files that exist. Each
card says where its report came from (version, commit, date, command). It needs no network and
no script.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

from anmrehab.atomic import atomic_write_text
from anmrehab.report.page import table_label
from anmrehab.report.templating import render
from anmrehab.report.verdict import STATUSES, count_phrase, status_class

__all__ = ["INDEX", "Entry", "find_entries", "index_page", "write_index"]

INDEX = "index.html"
_PAGES = ("report", "compare")
FLAG = "SYNTHETIC DATA — "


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

    @property
    def main(self) -> str:
        """The link of the title: the entry's first link."""
        return self.links[0][1] if self.links else ""

    @property
    def verdict_line(self) -> str:
        """``Verdict on 9 of the paper's tables: 3 reproduce, …`` ("" without tables)."""
        if not self.tables:
            return ""
        counts = {s: sum(t["status"] == s for t in self.tables) for s in STATUSES}
        return f"Verdict on {len(self.tables)} of the paper's tables: {count_phrase(counts)}."


def _json(path: Path) -> dict:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}


def _rel(path: Path, root: Path) -> str:
    return path.relative_to(root).as_posix()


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
    prov = man.get("provenance") or {}
    if st.get("scale"):
        commit = ""
        if prov.get("commit"):
            commit = f", commit `{prov['commit'][:12]}`" + (
                " (with changes to the source)" if prov.get("dirty") else ""
            )
        meta.append(
            f"scale {st['scale'].get('name', '?')}, {len(seeds)} seed"
            + ("" if len(seeds) == 1 else "s")
            + (f", anmrehab {st['anmrehab_version']}" if st.get("anmrehab_version") else "")
            + commit
            + (f", finished {man['finished'][:10]}" if man.get("finished") else "")
        )
    if prov.get("command"):
        command = prov["command"].replace("--out DIR", f"--out {rel or '.'}")
        meta.append(f"made with `{command}`")
    elif man:
        meta.append(f"made with `{_command(man, rel)}`")
    tables, standing = [], []
    for t in ver.get("tables", []):
        label = table_label(t["title"])
        if t.get("status"):
            tables.append(
                {"label": label, "status": t["status"], "href": f"{main}#{t['id']}",
                 "measure": t.get("measure", ""), "class": status_class(t["status"])}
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


def _answer(md: Path) -> str:
    """The first line of text under a Markdown file's title (its answer, on a note page)."""
    try:
        lines = md.read_text(encoding="utf-8").splitlines()
    except OSError:
        return ""
    seen_title = False
    for line in lines:
        if line.startswith("# "):
            seen_title = True
        elif seen_title and line.strip() and not line.startswith(("[", "!", "|", "#", "**SYN")):
            return line.strip()
    return ""


def _note(md: Path) -> Entry:
    page = md.with_suffix(".html")
    links = ([("page", page.name)] if page.is_file() else []) + [("Markdown", md.name)]
    answer = _answer(md)
    return Entry("note", "", _first_heading(md) or md.stem, links, [answer] if answer else [])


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
    notes = [_note(md) for md in sorted(root.glob("*.md"))]
    order = {"world": 0, "toronto": 1, "compare/world": 2, "compare/toronto": 3}
    reports.sort(key=lambda e: (order.get(e.folder, 4), e.folder))
    return reports + plans + notes


def index_page(root: str | Path, *, title: str = "anmrehab results") -> str:
    """The landing page of ``root`` as HTML (links relative to ``root``)."""
    entries = find_entries(root)
    groups = [
        (kind, heading, [e for e in entries if e.kind == kind])
        for kind, heading in (
            ("report", "Reports"),
            ("plan", "Rehabilitation plans"),
            ("note", "Notes"),
        )
    ]
    return render(
        "index.html",
        title=title,
        groups=[g for g in groups if g[2]],
        empty=not entries,
        page_class="index",
    )


def write_index(root: str | Path) -> Path:
    """Write ``<root>/index.html`` (:func:`index_page`); return its path."""
    root = Path(root)
    return atomic_write_text(root / INDEX, index_page(root))
