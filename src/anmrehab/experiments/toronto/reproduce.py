"""The Toronto reproduction (Tables 12–20, 22–25): the plan, the tables, the report.

The same run folder as ``reproduce world``: ``manifest.json`` (settings; a folder made with
other settings or other data is refused), ``runs/<experiment>/<key>.s<seed>.json`` (one record
per finished run, so an interrupted reproduction resumes), and per table a CSV, a per-seed CSV
and a Markdown table, PNG figures, ``report.md`` and ``report.html``. From synthetic data
every one of them says so: a first line ``# SYNTHETIC DATA: …`` in each CSV, a bold first line
in each Markdown file and report, ``SYNTHETIC DATA —`` in each figure's title, and
``"synthetic": true`` in the manifest.
"""

from __future__ import annotations

from pathlib import Path

from anmrehab.data.trsp import N_POINTS
from anmrehab.experiments.framework.plan import RunPlan, seed_list
from anmrehab.experiments.framework.run import Outcome, reproduce_plan
from anmrehab.experiments.scales import SCALES, TorontoScale
from anmrehab.experiments.toronto import adaptive, matching, progressive
from anmrehab.experiments.toronto.data import TorontoData, banner
from anmrehab.report import document

__all__ = [
    "COMMAND",
    "EXPERIMENTS",
    "READING",
    "header_lines",
    "plan",
    "reproduce_toronto",
    "results",
    "write_report",
]

EXPERIMENTS = (adaptive, matching, progressive)
COMMAND = "anmrehab reproduce toronto"


def plan(scale: str | TorontoScale, seeds: int, out, data: TorontoData) -> RunPlan:
    """Every run of Tables 12–19 and 22–25 at ``scale`` for seeds ``0 .. seeds − 1`` (Table
    20 needs none)."""
    sc = SCALES.get_scale("toronto", scale)
    seed_ids = seed_list(seeds)
    info = data.info
    identity = {
        "dataset": "toronto",
        "data": {
            "synthetic": bool(info.get("synthetic")),
            "synthetic_info": info.get("synthetic_info"),
            "digest": data.digest(),
        },
        "bounds_scope": data.bounds_scope,
    }
    p = RunPlan(
        COMMAND,
        Path(out),
        sc,
        seed_ids,
        sc.params(),
        identity=identity,
        manifest_extra={"synthetic": bool(info.get("synthetic")), "source": info.get("source")},
        context=data,
        options={
            "scale": sc.name,
            "seeds": len(seed_ids),
            "trsp": None if info.get("synthetic") else info.get("source"),
            "bounds": data.bounds_scope,
        },
    )
    for mod in EXPERIMENTS:
        p.specs += mod.specs(data, sc, seed_ids)
    return p


def results(p: RunPlan, records: dict) -> list:
    """The tables and figures of the three experiments (one ``ExperimentResult`` each)."""
    return [mod.tables(records, p.context, p.scale, p.seeds) for mod in EXPERIMENTS]


def header_lines(manifest: dict) -> list[str]:
    """Where the numbers came from (Markdown list items)."""
    st = manifest.get("settings", {})
    sc = st.get("scale", {})
    stop = sc.get("stop", {})
    inv = manifest.get("invocations", [{}])[-1]
    seeds = st.get("seeds", [])
    data = st.get("data", {})
    return [
        f"- anmrehab {st.get('anmrehab_version', '?')}, scale **{sc.get('name', '?')}** "
        f"({sc.get('description', '')}), {document.seeds_phrase(seeds)}.",
        f"- Command: `{COMMAND} --scale {sc.get('name', '?')} --seeds {len(seeds)} "
        f"--out DIR`; executor: {inv.get('executor', '?')}.",
        f"- Data: {manifest.get('source', '?')}; "
        + ("**synthetic**" if data.get("synthetic") else "real recordings")
        + f" (digest `{data.get('digest', '?')}`); learner bounds: "
        f"`{st.get('bounds_scope', '?')}`.",
        document.runs_line(manifest, "learning cycles at most"),
        f"- Cycle counts: {sc.get('adaptive_cycles')} per adaptive run (Tables 12–19) and as "
        f"the fixed budget (Tables 22–23); until no improvement: ≤ "
        f"{100 * stop.get('min_improvement', 0):g} % better over {stop.get('patience')} "
        f"cycles, at most {stop.get('max_cycles')} a stage (Tables 24–25); K = "
        f"{sc.get('stages_k')} intermediate trajectories; stage inputs "
        + ", ".join(f"`{s}`" for s in sc.get("stage_inputs", []))
        + ".",
        *document.params_lines(st),
    ]


READING = [
    document.OURS_AND_PAPER,
    document.dtw_note(
        "the hand's path (Kinect coordinates relative to SpineBase) and its target",
        N_POINTS,
        "The paper's Toronto DTWs are in unstated units of its Eq. 2 outputs.",
        3,
    ),
    document.MORE_COLUMNS,
    "Best-constant DTW: the DTW of the best flat line (docs/model.md §9). A result at or above "
    "it has learned nothing a constant could not do.",
]


def _flag(manifest: dict) -> str | None:
    settings_data = manifest.get("settings", {}).get("data", {})
    return banner(
        {
            "synthetic": manifest.get("synthetic"),
            "synthetic_info": settings_data.get("synthetic_info"),
        }
    )


#: How the Toronto report looks; synthetic data flags every file.
REPORT = document.Report(
    title="Toronto reproduction: Tables 12–20 and 22–25",
    header=header_lines,
    reading=READING,
    banner=_flag,
)


def write_report(out, sections, manifest: dict, *, figures: bool = True, finish=None) -> list[Path]:
    """Write every table (CSV, per-seed CSV, Markdown), figure (PNG), ``report.md``,
    ``report.html`` and ``report_verdict.json``, labelled synthetic when the data is."""
    return document.write_report(out, sections, manifest, REPORT, figures=figures, finish=finish)


def reproduce_toronto(
    scale, seeds: int, out, executor, data: TorontoData, progress=None, **options
) -> Outcome:
    """The Toronto plan on ``data`` run and tabulated; ``options`` (``report``, ``figures``,
    ``force``) as :func:`~anmrehab.experiments.framework.run.reproduce_plan`."""
    return reproduce_plan(
        plan(scale, seeds, out, data), executor, results, write_report, progress=progress, **options
    )
