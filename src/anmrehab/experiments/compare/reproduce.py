"""The comparison from options to report: :func:`plan`, :func:`write_report` and
:func:`compare`, which ``anmrehab compare`` calls."""

from __future__ import annotations

import difflib
from functools import partial
from pathlib import Path

from anmrehab.errors import OptionError
from anmrehab.experiments.compare.context import SUITES, Comparison, evals_per_cycle
from anmrehab.experiments.compare.data import toronto_pairs
from anmrehab.experiments.compare.learners import BOUNDS, LEARNERS
from anmrehab.experiments.compare.sections import results
from anmrehab.experiments.compare.specs import (
    progressive_specs,
    toronto_bound_specs,
    weight,
    world_pairs,
    world_specs,
)
from anmrehab.experiments.framework.plan import RunPlan, seed_list
from anmrehab.experiments.framework.run import Outcome, run_plan
from anmrehab.experiments.scales import SCALES, CompareScale
from anmrehab.experiments.toronto.data import banner as synthetic_banner
from anmrehab.report.document import (
    Report,
    plural,
    runs_line,
)
from anmrehab.report.document import write_report as write_document

__all__ = ["COMMAND", "compare", "header_lines", "plan", "write_report"]

COMMAND = "anmrehab compare"


def _priority(spec) -> float:
    return -weight(spec)


def plan(
    suite: str, scale: str | CompareScale, seeds: int, out, *, data: str | None = None
) -> RunPlan:
    """Every run of the comparison for ``suite`` at ``scale`` and seeds ``0 .. seeds − 1``."""
    if suite not in SUITES:
        close = difflib.get_close_matches(str(suite), SUITES, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise OptionError(f"--suite {suite!r}: unknown suite{hint} (choose from world, toronto)")
    sc = SCALES.get_scale("compare", scale)
    seed_ids = seed_list(seeds)
    if suite == "world" and data is not None:
        raise OptionError("--data is for --suite toronto (a TRSP folder); the world suite has none")
    params = sc.params()
    ctx = Comparison(suite, evals_per_cycle(params))
    p = RunPlan(
        COMMAND,
        Path(out),
        sc,
        seed_ids,
        params,
        identity={"suite": suite},
        units="evals",
        context=ctx,
        priority=_priority,
        options={"suite": suite, "scale": sc.name, "seeds": len(seed_ids)},
    )
    if suite == "world":
        ctx.data = {"source": "Artificial World (built in)"}
        ctx.pairs = world_pairs(p)
        p.specs = world_specs(p) + progressive_specs(p, "arm", None)
    else:
        ctx.pairs, bounds, ctx.data = toronto_pairs(sc, data)
        ctx.data["pairs"] = [x["name"] for x in ctx.pairs]
        ctx.data["bounds"] = bounds.tolist()
        p.specs = progressive_specs(p, "cartesian", bounds) + toronto_bound_specs(p, bounds)
        if data is not None and not ctx.data.get("synthetic"):
            p.options["data"] = data
    p.extra = {
        "evals_per_cycle": ctx.per_cycle,
        "learners": list(LEARNERS),
        "bounds": list(BOUNDS),
        "data": ctx.data,
    }
    return p


def header_lines(manifest: dict) -> list[str]:
    st = manifest.get("settings", {})
    sc = st.get("scale", {})
    inv = manifest.get("invocations", [{}])[-1]
    seeds = st.get("seeds", [])
    per = st.get("evals_per_cycle", 8)
    data = st.get("data", {})
    lines = [
        f"- anmrehab {st.get('anmrehab_version', '?')}, suite **{st.get('suite', '?')}**, "
        f"scale **{sc.get('name', '?')}** ({sc.get('description', '')}), "
        f"{plural(len(seeds), 'seed')}.",
        f"- Command: `anmrehab compare --suite {st.get('suite', '?')} --scale "
        f"{sc.get('name', '?')} --seeds {len(seeds)} --out DIR`; executor: "
        f"{inv.get('executor', '?')}.",
        f"- Budgets in fitness evaluations, at most {per} per ANM cycle: "
        + (
            f"world runs {sc.get('world_cycles', 0) * per:,}; transfer source "
            f"{sc.get('source_cycles', 0) * per:,} and target "
            f"{sc.get('target_cycles', 0) * per:,}; "
            if st.get("suite") == "world"
            else ""
        )
        + f"direct runs and the progressive stages together "
        f"{sc.get('progressive_cycles', 0) * per:,}.",
        f"- Data: {data.get('source', '?')}"
        + (" (**synthetic**: not the real TRSP data)" if data.get("synthetic") else "")
        + ".",
        runs_line(manifest, "fitness evaluations", units="evals"),
        f"- ANM parameters digest `{st.get('params_digest', '?')}`"
        + (
            "; overrides: " + ", ".join(f"`{k}={v}`" for k, v in sc["overrides"].items())
            if sc.get("overrides")
            else " (the defaults)"
        )
        + ".",
    ]
    return lines


#: How to read the comparison's tables.
READING = [
    "The median and its inter-quartile range (IQR, under it) over every (task, seed), or over "
    "seeds where a table says so.",
    "DTW (Eq. 3) sums the per-axis DTWs of the trajectory's x, y and z over the whole path, in "
    "metres, so it grows with the number of points. So a DTW cell leads with its ratio to the "
    "target's best-constant DTW (× b.c.; below 1 beats a flat line) or, where there is no "
    "such ratio, the DTW per point in cm (cm/pt: the DTW divided by the trajectory's points); "
    "the raw DTW (m) is under it, and the header names both units.",
    "Budgets are fitness evaluations: every learner gets the same number. An ANM cycle "
    "scores at most 8 candidates, and none whose output repeats its elite's (skip_repeats), "
    "so it may stop a few evaluations short of its budget; its best then holds.",
]


def _flag(manifest: dict) -> str | None:
    data = manifest.get("settings", {}).get("data", {})
    info = {k: data[k] for k in ("seed", "profile") if k in data}
    return synthetic_banner({"synthetic": data.get("synthetic"), "synthetic_info": info})


def write_report(out, sections, manifest: dict, *, figures: bool = True, finish=None) -> list[Path]:
    """Write every table (CSV, per-seed CSV, Markdown), figure (PNG), ``compare.md``,
    ``compare.html`` and ``compare_verdict.json`` to ``out``; from synthetic data every file
    says so."""
    suite = manifest.get("settings", {}).get("suite", "?")
    title = f"Baselines: the ANM against random search, a plain GA and CMA-ES ({suite})"
    report = Report(
        title=title,
        header=header_lines,
        reading=READING,
        stem="compare",
        banner=_flag,
        verdict_note="",
        index_href="../../index.html",
    )
    return write_document(out, sections, manifest, report, figures=figures, finish=finish)


def compare(
    suite, scale, seeds, out, executor, *, data=None, progress=None, report: bool = False,
    figures: bool = True, force: bool = False,
) -> Outcome:  # fmt: skip
    """Plan, check the folder, run, tabulate (and with ``report`` write the report):
    ``(plan, records, sections, manifest)``, with ``.executed`` and ``.written`` besides."""
    writer = partial(write_report, figures=figures) if report else None
    p = plan(suite, scale, seeds, out, data=data)
    return run_plan(p, executor, results, progress=progress, report=writer, force=force)
