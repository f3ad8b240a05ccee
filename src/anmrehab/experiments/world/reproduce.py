"""The Artificial World reproduction (Tables 3–11): the plan, the tables, the report.

:func:`plan` lists every run of every experiment for a scale and seeds; :func:`results` turns
the records into tables and figures; :func:`write_report` writes them with the world's header;
:func:`reproduce_world` is all of it through :func:`anmrehab.experiments.framework.run.run_plan`
(the run folder is checked, resumed and finished there), which ``anmrehab reproduce world``
calls.
"""

from __future__ import annotations

from pathlib import Path

from anmrehab.experiments.framework.plan import RunPlan, seed_list
from anmrehab.experiments.framework.run import Outcome, reproduce_plan
from anmrehab.experiments.scales import SCALES, WorldScale
from anmrehab.experiments.world import adaptive, cross_task, perpetual, transfer
from anmrehab.experiments.world.movements import N_POINTS
from anmrehab.report.document import (
    MORE_COLUMNS,
    OURS_AND_PAPER,
    Report,
    dtw_note,
    params_lines,
    runs_line,
    seeds_phrase,
)
from anmrehab.report.document import write_report as write_document

__all__ = [
    "COMMAND",
    "EXPERIMENTS",
    "READING",
    "header_lines",
    "plan",
    "reproduce_world",
    "results",
    "write_report",
]

#: The experiment modules, in report order.
EXPERIMENTS = (perpetual, adaptive, transfer, cross_task)
COMMAND = "anmrehab reproduce world"


def plan(scale: str | WorldScale, seeds: int, out: str | Path) -> RunPlan:
    """Every run of Tables 3–11 at ``scale`` for seeds ``0 .. seeds − 1``."""
    sc = SCALES.get_scale("world", scale)
    seed_ids = seed_list(seeds)
    p = RunPlan(
        COMMAND,
        Path(out),
        sc,
        seed_ids,
        sc.params(),
        identity={"dataset": "world"},
        options={"scale": sc.name, "seeds": len(seed_ids)},
    )
    for mod in EXPERIMENTS:
        p.specs += mod.specs(sc, seed_ids)
    return p


def results(p: RunPlan, records: dict) -> list:
    """The tables and figures of every experiment (``ExperimentResult`` per experiment)."""
    return [mod.tables(records, p.scale, p.seeds) for mod in EXPERIMENTS]


def header_lines(manifest: dict) -> list[str]:
    """Where the numbers came from: version, scale, seeds, machine, times (Markdown lines)."""
    st = manifest.get("settings", {})
    sc = st.get("scale", {})
    inv = manifest.get("invocations", [{}])[-1]
    seeds = st.get("seeds", [])
    return [
        f"- anmrehab {st.get('anmrehab_version', '?')}, scale **{sc.get('name', '?')}** "
        f"({sc.get('description', '')}), {seeds_phrase(seeds)}.",
        f"- Command: `{COMMAND} --scale {sc.get('name', '?')} --seeds "
        f"{len(seeds)} --out DIR`; executor: {inv.get('executor', '?')}.",
        runs_line(manifest, "learning cycles"),
        f"- Cycle counts: Table 3 runs {sc.get('perpetual_cycles')} cycles, read at "
        f"{sc.get('report_cycle')}; adaptive stages {sc.get('adaptive_cycles')} cycles each; "
        f"transfer source {sc.get('transfer_source_cycles')} and target "
        f"{sc.get('transfer_cycles')} cycles; cross-task source {sc.get('cross_source_cycles')} "
        f"cycles, read {sc.get('cross_cycles')} cycle after the switch.",
        *params_lines(st),
    ]


READING = [
    OURS_AND_PAPER,
    dtw_note(
        "the fingertip's path and its target",
        N_POINTS,
        "Ours is on our MuJoCo arm; the paper's V-REP units are not stated and its arm differs.",
        30,
    ),
    MORE_COLUMNS,
    "Best-constant DTW: the DTW of the best flat line (every point at the target's per-axis "
    "median, docs/model.md §9). An improvement rate measured from a random start says little "
    "unless the result is also well below this floor.",
]

#: How the world report looks: ``report.md`` and ``report.html``.
REPORT = Report(
    title="Artificial World reproduction: Tables 3–11", header=header_lines, reading=READING
)


def write_report(out, sections, manifest: dict, *, figures: bool = True, finish=None) -> list[Path]:
    """Write every table (CSV, Markdown), figure (PNG), ``report.md``, ``report.html`` and
    ``report_verdict.json`` (``finish``: see :func:`anmrehab.report.document.write_report`)."""
    return write_document(out, sections, manifest, REPORT, figures=figures, finish=finish)


def reproduce_world(
    scale: str | WorldScale, seeds: int, out: str | Path, executor, progress=None, **options
) -> Outcome:
    """The Artificial World plan run and tabulated; ``options`` (``report``, ``figures``,
    ``force``) as :func:`~anmrehab.experiments.framework.run.reproduce_plan`."""
    return reproduce_plan(
        plan(scale, seeds, out), executor, results, write_report, progress=progress, **options
    )
