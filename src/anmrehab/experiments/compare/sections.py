"""The comparison's sections: its tables and figures, ready for the report."""

from __future__ import annotations

from anmrehab.experiments.compare.context import K_INTERMEDIATE
from anmrehab.experiments.compare.design_tables import progressive_table, transfer_table
from anmrehab.experiments.compare.figures import learner_bars, world_curves
from anmrehab.experiments.compare.world_tables import world_tables
from anmrehab.experiments.framework.plan import RunPlan
from anmrehab.experiments.framework.result import ExperimentResult
from anmrehab.report.document import plural

__all__ = ["results"]


def results(p: RunPlan, records: dict) -> list[ExperimentResult]:
    """The comparison's sections: tables and figures, ready for :func:`write_report`."""
    sections = []
    world_tabs, wf = world_tables(p, records)
    b = p.context.per_cycle
    if world_tabs:
        what = (
            "the 15 Artificial World movements (input: the seed's random movement)"
            if p.context.suite == "world"
            else "the Toronto pairs (input: the compensatory movement, target: the normal one)"
        )
        sections.append(
            ExperimentResult(
                name=f"compare_{p.context.suite}",
                title="Final DTW at equal evaluations",
                description=(
                    f"Every learner on {what}, from scratch, with "
                    f"{int(wf['budget'].max()):,} fitness evaluations (at most {b} per ANM cycle); "
                    f"{plural(len(p.seeds), 'seed')}."
                ),
                tables=world_tabs,
                figures=world_curves(p, records, wf),
            )
        )
    if p.context.suite == "world":
        t, tf = transfer_table(p, records)
        if t is not None:
            sections.append(
                ExperimentResult(
                    name="compare_transfer",
                    title="Transfer: warm against cold start",
                    description="The Table 8 design for every learner (see the table notes).",
                    tables=[t],
                    figures=[
                        learner_bars(
                            "compare_transfer_bars",
                            "Transfer: warm against cold start, per learner",
                            tf,
                            ["cold_c", "warm_c", "cold_total_c"],
                            ["cold", "warm (from the 4-DOF state)", "cold, equal total"],
                            ["#1f77b4", "#d62728", "#7f7f7f"],
                            table=t.id,
                        )
                    ],
                )
            )
    t, pf = progressive_table(p, records)
    if t is not None:
        sections.append(
            ExperimentResult(
                name=f"compare_{p.context.suite}_progressive",
                title="Progressive against direct learning",
                description="The Tables 22–23 design for every learner (see the table notes).",
                tables=[t],
                figures=[
                    learner_bars(
                        f"compare_{p.context.suite}_progressive_bars",
                        "Progressive against direct, per learner",
                        pf,
                        ["direct_c", "progressive_c"],
                        ["direct", f"progressive ({K_INTERMEDIATE + 1} stages)"],
                        ["#1f77b4", "#d62728"],
                        table=t.id,
                    )
                ],
            )
        )
    return sections
