"""Hand-built run records for the golden-value tests of the table builders.

A record here holds only what a table builder reads. Histories are strictly decreasing, so that
reading a stage one cycle too early or too late gives another number and fails a test.
"""

from __future__ import annotations

from anmrehab.experiments.framework.history import encode_history


def stage(
    history,
    *,
    label="",
    input="",
    target="",
    after=None,
    best_constant=1.0,
    carry_over=None,
    snapshots=None,
    start_cycle=0,
    stopped="budget",
    **extra,
) -> dict:
    """One stage record of the ANM engine with best-so-far ``history`` (one value a cycle)."""
    h = [float(v) for v in history]
    return {
        "label": label,
        "input": input,
        "target": target,
        "after": after,
        "carry_over": carry_over,
        "best_constant": float(best_constant),
        "history": encode_history(h),
        "first": h[0],
        "final": h[-1],
        "cycles": len(h),
        "start_cycle": start_cycle,
        "stopped": stopped,
        "snapshots": snapshots or {},
        **extra,
    }


def leg(
    history,
    *,
    label="",
    budget=None,
    best_constant=1.0,
    carry_over=None,
    wall_s=0.5,
    unreachable=None,
) -> dict:
    """One stage record of the learner engine: ``history`` has one value per evaluation."""
    h = [float(v) for v in history]
    info = {} if unreachable is None else {"unreachable": unreachable}
    return {
        "label": label,
        "history": encode_history(h),
        "first": h[0],
        "final": h[-1],
        "n_evals": len(h),
        "budget": len(h) if budget is None else budget,
        "carry_over": carry_over,
        "best_constant": float(best_constant),
        "wall_s": wall_s,
        "info": info,
    }


def records(*runs) -> dict:
    """``{name: record}`` from ``(experiment, key, seed, stages[, timing])`` tuples."""
    out = {}
    for experiment, key, seed, stages, *timing in runs:
        rec = {"stages": list(stages)}
        if timing:
            rec["timing"] = {"stage_wall_s": list(timing[0])}
        out[f"{experiment}/{key}.s{seed}"] = rec
    return out


def row(frame, **where):
    """The one row of ``frame`` where every column equals ``where``'s value."""
    sel = frame
    for k, v in where.items():
        sel = sel[sel[k] == v]
    assert len(sel) == 1, (where, len(sel))
    return sel.iloc[0]
