"""Everything about a plan as one JSON-ready dict (``plan.json``): the request whole, the
match, the limits, and per stage its facts (:attr:`Plan.facts`) and checks; docs/plan.md
lists the fields.
"""

from __future__ import annotations

from anmrehab import __version__
from anmrehab.plan.model import Plan, PlanStage

__all__ = ["plan_summary"]


def _stage_check(ps: PlanStage) -> dict:
    out = ps.robot.check()
    out["replay"] = None if ps.replay is None else ps.replay.summary()
    out["replay_gravity"] = None if ps.gravity is None else ps.gravity.summary()
    return out


def plan_summary(plan: Plan, *, banner: str | None, command: str = "") -> dict:
    """Everything about the plan as one JSON-ready dict (``plan.json``)."""
    src = plan.source
    rows = [dict(r) for r in plan.facts]
    for row, ps in zip(rows, plan.stages):
        row["check"] = _stage_check(ps)
    return {
        "anmrehab_version": __version__,
        "command": command,
        "provenance": None if plan.provenance is None else plan.provenance.to_dict(),
        "synthetic": src.synthetic,
        "banner": banner,
        "synthetic_info": src.synthetic_info,
        # the synthetic stand-in is made in a temporary folder: record what it was, not where
        "source": (plan.settings.get("data") or {}).get("source", "the synthetic stand-in")
        if src.synthetic
        else src.root,
        "data_warnings": list(src.warnings),
        "patient": src.patient,
        "movement": src.movement,
        "side": src.side,
        "learner": plan.learner,
        "match": {
            "healthy": src.healthy,
            "distance": src.distance,
            "metric": src.metric,
            "compensation": "LnFwr",
            "passed_over": src.passed_over,
            "ranking": [{"healthy": h, "distance": d} for h, d in src.ranking],
        },
        "request": plan.request.to_dict(),
        "settings": {
            "stage_budget": {
                "evaluations": plan.stage_evals,
                "stop_rule": None if plan.stop is None else plan.stop.to_dict(),
            },
            "bounds": src.bounds.as_dict(),
            **plan.settings,
        },
        "limits": plan.limits.to_dict(),
        "warm_start_run": plan.warm,
        "body_frame": src.frame.to_dict(),
        "stages": rows,
        "accepted_stages": [r["stage"] for r in rows if r["accepted"]],
        "refused_stages": [r["stage"] for r in rows if not r["accepted"]],
        "review_stages": [r["stage"] for r in rows if r["status"] == "review"],
        "within_tolerance": f"{plan.within_tolerance} of {len(rows)}",
        "total_cycles": plan.total_cycles,
        "wall_time_s": plan.wall_time_s,
        "timings_s": dict(plan.timings),
    }
