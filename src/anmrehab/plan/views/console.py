"""The command's table of a plan: the stages' facts (:attr:`~anmrehab.plan.model.Plan.facts`)
as a ``rich`` table, which the command line prints."""

from __future__ import annotations

from rich.table import Table

from anmrehab.plan.model import Plan

__all__ = ["stage_table"]


def stage_table(plan: Plan) -> Table:
    """One row per stage: what it spent, its DTW and path error, reach, checks, timing."""
    src = plan.source
    spent = plan.unit
    table = Table(title=f"{src.patient} {src.task} → {src.healthy}'s normal movement")
    cols = (spent, "final DTW (m)", "path error (cm)", "reach", "checks", "duration (s)",
            "peak °/s", "replay err (cm)")  # fmt: skip
    table.add_column("stage")
    table.add_column("target")
    for col in cols:
        table.add_column(col, justify="left" if col == "checks" else "right")
    for r in plan.facts:
        bad = r["unreachable_points"]
        table.add_row(
            str(r["stage"]),
            r["target"],
            str(r[spent]),
            f"{r['final_dtw']:.3f}",
            f"{r['path_error_mean_cm']:.1f} / {r['path_error_max_cm']:.1f}",
            f"{r['points'] - bad}/{r['points']}",
            "passed" if r["accepted"] else "[bold red]refused[/]",
            f"{r['learned_duration_s']:.2f}"
            + ("" if r["retimed_duration_s"] is None else f" → {r['retimed_duration_s']:.2f}"),
            "–" if r["peak_speed_deg_s"] is None else f"{r['peak_speed_deg_s']:.1f}",
            "–" if r["replay_error_max_cm"] is None else f"{r['replay_error_max_cm']:.2f}",
        )
    return table
