"""The Toronto reproduction (Tables 12–19, 22–25): plan, run resumably, tabulate, report.

The same run folder as ``reproduce world`` (:mod:`anmrehab.experiments.reproduce`):
``manifest.json`` (settings; a folder made with other settings or other data is refused),
``runs/<experiment>/<key>.s<seed>.json`` (one record per finished run, so an interrupted
reproduction resumes), and per table a CSV, a per-seed CSV and a Markdown table, PNG figures,
``report.md`` and ``report.html``. From synthetic data every one of them says so: a first line
``# SYNTHETIC DATA: …`` in each CSV, a bold first line in each Markdown file and report,
``SYNTHETIC DATA —`` in each figure's title, and ``"synthetic": true`` in the manifest.
"""

from __future__ import annotations

import copy
import hashlib
import json
import time
from dataclasses import dataclass, field
from pathlib import Path

from anmrehab import __version__
from anmrehab.anm import ANMParams
from anmrehab.atomic import atomic_write_json, atomic_write_text
from anmrehab.errors import OptionError
from anmrehab.experiments import reproduce as world_reproduce
from anmrehab.experiments import toronto_adaptive, toronto_progressive
from anmrehab.experiments.runs import RECORD_FORMAT, RunStore, run_plan
from anmrehab.experiments.toronto import (
    TorontoData,
    TorontoScale,
    TorontoSpec,
    banner,
    get_scale,
)
from anmrehab.report.figures import draw
from anmrehab.report.tables import to_csv, to_markdown

__all__ = [
    "EXPERIMENTS",
    "TorontoPlan",
    "finish",
    "open_folder",
    "plan",
    "reproduce_toronto",
    "results",
    "run",
    "write_report",
]

EXPERIMENTS = (toronto_adaptive, toronto_progressive)
COMMAND = "anmrehab reproduce toronto"


@dataclass
class TorontoPlan:
    out: Path
    scale: TorontoScale
    seeds: list[int]
    params: ANMParams
    data: TorontoData
    specs: list[TorontoSpec] = field(default_factory=list)

    def settings(self) -> dict:
        """What the folder's results depend on; resuming requires all of it to match."""
        info = self.data.info
        return {
            "anmrehab_version": __version__,
            "record_format": RECORD_FORMAT,
            "dataset": "toronto",
            "data": {
                "synthetic": bool(info.get("synthetic")),
                "synthetic_info": info.get("synthetic_info"),
                "digest": self.data.digest(),
            },
            "bounds_scope": self.data.bounds_scope,
            "scale": self.scale.to_dict(),
            "seeds": list(self.seeds),
            "params": self.params.to_dict(),
            "params_digest": self.params.digest(),
        }

    def settings_digest(self) -> str:
        blob = json.dumps(self.settings(), sort_keys=True).encode()
        return hashlib.sha256(blob).hexdigest()[:16]

    @property
    def store(self) -> RunStore:
        return RunStore(self.out / world_reproduce.RUNS)

    @property
    def cycles(self) -> int:
        return sum(s.cycles for s in self.specs)


def plan(scale: str | TorontoScale, seeds: int, out, data: TorontoData) -> TorontoPlan:
    """Every run of Tables 12–19 and 22–25 at ``scale`` for seeds ``0 .. seeds − 1``."""
    sc = get_scale(scale) if isinstance(scale, str) else scale
    if isinstance(seeds, bool) or int(seeds) < 1:
        raise OptionError(f"--seeds must be an integer ≥ 1, got {seeds!r}")
    seed_list = list(range(int(seeds)))
    p = TorontoPlan(Path(out), sc, seed_list, sc.params(), data)
    for mod in EXPERIMENTS:
        p.specs += mod.specs(data, sc, seed_list)
    return p


def open_folder(p: TorontoPlan, *, executor: str = "") -> dict:
    """Check (or start) the run folder's manifest, as ``reproduce world`` does."""
    manifest = world_reproduce.open_folder(p, executor=executor)
    manifest["command"] = COMMAND
    manifest["synthetic"] = bool(p.data.info.get("synthetic"))
    manifest["source"] = p.data.info.get("source")
    atomic_write_json(p.out / world_reproduce.MANIFEST, manifest)
    return manifest


def run(p: TorontoPlan, executor, progress=None) -> dict[str, dict]:
    """Execute every run not yet recorded; ``progress(done, total, cycles_done, cycles_total)``
    after each."""
    from anmrehab.experiments.toronto import execute

    return run_plan(p.specs, executor, p.store, progress, total=p.cycles, fn=execute)


def results(p: TorontoPlan, records: dict) -> list:
    """The tables and figures of both experiments (one ``ExperimentResult`` each)."""
    return [mod.tables(records, p.data, p.scale, p.seeds) for mod in EXPERIMENTS]


def finish(
    p: TorontoPlan, manifest: dict, records: dict, *, wall_time_s: float, executed: int
) -> dict:
    return world_reproduce.finish(p, manifest, records, wall_time_s=wall_time_s, executed=executed)


# ---------------------------------------------------------------------- the report
def _fmt_s(seconds) -> str:
    if seconds is None:
        return "?"
    s = float(seconds)
    return f"{s:.0f} s" if s < 120 else f"{s / 60:.1f} min"


def header_lines(manifest: dict) -> list[str]:
    """Where the numbers came from (Markdown list items)."""
    st = manifest.get("settings", {})
    sc = st.get("scale", {})
    stop = sc.get("stop", {})
    m = manifest.get("machine", {})
    inv = manifest.get("invocations", [{}])[-1]
    seeds = st.get("seeds", [])
    data = st.get("data", {})
    lines = [
        f"- anmrehab {st.get('anmrehab_version', '?')}, scale **{sc.get('name', '?')}** "
        f"({sc.get('description', '')}), {len(seeds)} seeds ({', '.join(map(str, seeds))}).",
        f"- Command: `{COMMAND} --scale {sc.get('name', '?')} --seeds {len(seeds)} "
        f"--out DIR`; executor: {inv.get('executor', '?')}.",
        f"- Data: {manifest.get('source', '?')}; "
        + ("**synthetic**" if data.get("synthetic") else "real recordings")
        + f" (digest `{data.get('digest', '?')}`); learner bounds: "
        f"`{st.get('bounds_scope', '?')}`.",
        f"- Machine: {m.get('cpu', '?')}, {m.get('cores', '?')} cores, {m.get('platform', '?')}, "
        f"Python {m.get('python', '?')}, numpy {m.get('numpy', '?')}, numba {m.get('numba', '?')}.",
        f"- Runs: {manifest.get('runs_total', '?')} ({manifest.get('cycles_total', 0):,} "
        f"learning cycles at most); wall time {_fmt_s(manifest.get('wall_time_s'))}, run time "
        f"summed over runs {_fmt_s(manifest.get('run_time_s'))}.",
        f"- Cycle counts: {sc.get('adaptive_cycles')} per adaptive run (Tables 12–19) and as "
        f"the fixed budget (Tables 22–23); until no improvement: ≤ "
        f"{100 * stop.get('min_improvement', 0):g} % better over {stop.get('patience')} "
        f"cycles, at most {stop.get('max_cycles')} a stage (Tables 24–25); K = "
        f"{sc.get('stages_k')} intermediate trajectories; stage inputs "
        + ", ".join(f"`{s}`" for s in sc.get("stage_inputs", []))
        + ".",
        "- ANM parameters (digest `"
        + str(st.get("params_digest", "?"))
        + "`): "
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
    "DTW (Eq. 3) is the sum of the per-axis DTWs of the hand's x, y and z, in metres of Kinect "
    "coordinates (relative to SpineBase). The paper's Toronto DTWs are in unstated units of its "
    "Eq. 2 outputs, so raw DTWs are not comparable across the two; improvement rates and who "
    "wins are.",
    "Best-constant DTW: the DTW of the best flat line (SPEC §1.4). A result at or above it has "
    "learned nothing a constant could not do.",
]


def _labelled(sections, flag: str | None):
    """Copies of the sections whose figure titles say SYNTHETIC DATA (for synthetic data)."""
    if not flag:
        return sections
    out = []
    for sec in sections:
        s = copy.copy(sec)
        s.figures = []
        for f in sec.figures:
            g = copy.copy(f)
            g.title = "SYNTHETIC DATA — " + f.title
            s.figures.append(g)
        out.append(s)
    return out


def render_markdown(sections, manifest: dict, *, title: str, flag: str | None) -> str:
    """``report.md``: the shared renderer with the Toronto header and reading notes."""
    from anmrehab.report.markdown import render_markdown as render

    return render(
        sections, manifest, title=title, header=header_lines(manifest), reading=READING, banner=flag
    )


def render_html(sections, manifest: dict, *, title: str, flag: str | None) -> str:
    """``report.html``: the shared renderer with the Toronto header and reading notes."""
    from anmrehab.report.html import render_html as render

    return render(
        sections, manifest, title=title, header=header_lines(manifest), reading=READING, banner=flag
    )


def write_report(
    out,
    sections,
    manifest: dict,
    *,
    figures: bool = True,
    title: str = "Toronto reproduction: Tables 12–19 and 22–25",
) -> list[Path]:
    """Write every table (CSV, per-seed CSV, Markdown), figure (PNG), ``report.md`` and
    ``report.html``, labelled synthetic when the data is."""
    out = Path(out)
    flag = banner(
        {
            "synthetic": manifest.get("synthetic"),
            "synthetic_info": manifest.get("settings", {}).get("data", {}).get("synthetic_info"),
        }
    )
    head_csv = f"# {flag}\n" if flag else ""
    head_md = f"**{flag}**\n\n" if flag else ""
    sections = _labelled(sections, flag)
    if not figures:
        sections = [copy.copy(s) for s in sections]
        for s in sections:
            s.figures = []
    written: list[Path] = []
    for sec in sections:
        for t in sec.tables:
            written.append(atomic_write_text(out / f"{t.id}.csv", head_csv + to_csv(t.summary)))
            written.append(
                atomic_write_text(out / f"{t.id}_seeds.csv", head_csv + to_csv(t.per_seed))
            )
            written.append(atomic_write_text(out / f"{t.id}.md", head_md + to_markdown(t)))
        for f in sec.figures:
            written.append(draw(f, out / f"{f.id}.png"))
    full = ("SYNTHETIC DATA — " if flag else "") + title
    written.append(
        atomic_write_text(
            out / "report.md", render_markdown(sections, manifest, title=full, flag=flag)
        )
    )
    written.append(
        atomic_write_text(
            out / "report.html", render_html(sections, manifest, title=full, flag=flag)
        )
    )
    return written


def reproduce_toronto(scale, seeds: int, out, executor, data: TorontoData, progress=None):
    """Plan, check the folder, run, tabulate: ``(plan, records, results, manifest)``."""
    t0 = time.perf_counter()
    p = plan(scale, seeds, out, data)
    manifest = open_folder(p, executor=getattr(executor, "description", ""))
    before = sum(p.store.path(s).is_file() for s in p.specs)
    records = run(p, executor, progress)
    res = results(p, records)
    manifest = finish(
        p, manifest, records, wall_time_s=time.perf_counter() - t0, executed=len(p.specs) - before
    )
    return p, records, res, manifest
