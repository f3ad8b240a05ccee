"""``plan.md``: a plan's summary for a team to read (docs/plan.md).

The match (Table 20), the warm start and the stop rule, what each stage learned (DTW, Eq. 3),
what the robot would do (checks, retimed durations, peak speeds, the replay), why a stage was
refused, the limits and their sources, the arm, the time each part took, and the files.
"""

from __future__ import annotations

import math

from anmrehab import __version__
from anmrehab.plan.model import Plan, plan_words
from anmrehab.plan.source.frame import ROBOT_ARM_LENGTH

__all__ = ["plan_markdown"]


def _num(x, nd: int = 4) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    return f"{x:.{nd}f}"


def _peak_cell(value, joint) -> str:
    return "–" if value is None else f"{value:.1f} ({joint})"


def _md_table(header: list[str], rows: list[list[str]], align: str) -> list[str]:
    return [
        "| " + " | ".join(header) + " |",
        "|" + "|".join("---:" if a == "r" else "---" for a in align) + "|",
        *["| " + " | ".join(r) + " |" for r in rows],
    ]


def _limits_md(plan: Plan) -> list[str]:
    lim = plan.limits
    header, rows = lim.table()
    ws = lim.workspace_text()
    out = _md_table(header, rows, "lrrrr")
    out += ["", f"Fingertip workspace (arm frame): {ws}.", "", "Where the numbers come from:", ""]
    out += [f"- `{k}`: {v}" for k, v in lim.sources.items()]
    return out


def _paragraphs(lines: list[str]) -> list[str]:
    """The plain-words sentences as separate paragraphs."""
    out = []
    for line in lines:
        out.append(line)
        if line and not line.startswith(("#", "**SYN")) and not line.startswith("Made by"):
            out.append("")
    return [x for i, x in enumerate(out) if not (x == "" and i and out[i - 1] == "")]


def plan_markdown(
    plan: Plan, rows: list[dict], files: list[str], banner: str | None, command: str
) -> str:
    """``plan.md``'s text: ``rows`` the plan's facts (:attr:`~anmrehab.plan.model.Plan.facts`),
    ``files`` the names the plan writes."""
    src = plan.source
    out = []
    if banner:
        out += [f"**{banner}**", ""]
    out += [f"# Progressive plan: {src.patient}, {src.movement} with the {src.side} arm", ""]
    if command:
        out += [f"Made by `{command}` (anmrehab {__version__}).", ""]
    if plan.provenance is not None:
        out += [" · ".join(f"{k}: {v}" for k, v in plan.provenance.items() if k != "command"), ""]
    words = plan_words(plan)
    out += ["## In plain words", ""]
    out += [words[k] for k in ("movement", "stages", "accuracy")]
    out += [f"**{words['verdict']}**", words["mirror"], words["replay"], ""]
    out = [line for line in out if line is not None]
    out = _paragraphs(out)
    n_ref = sum(not r["accepted"] for r in rows)
    verdict = (
        f"All {len(rows)} stages passed the limit checks and are exported."
        if not n_ref
        else f"**{n_ref} of {len(rows)} stages refused** (nothing exported for them; see "
        "below); the others are exported."
    )
    out += [
        f"Learner: **{plan.learner}**"
        + f" ({plan.record.label})"
        + (
            ""
            if plan.stage_evals is None
            else f", {plan.stage_evals} fitness evaluations per stage"
        )
        + ". "
        + verdict,
        "",
    ]
    passed = (
        f" ({', '.join(src.passed_over)} nearer but without the normal movement on this arm)"
        if src.passed_over
        else ""
    )
    if src.warnings:
        out += ["## Data warnings", ""]
        out += [f"- {w}" for w in src.warnings]
        out += ["", "The plan was made from the data as trimmed (see `anmrehab trsp info`).", ""]
    out += [
        "## Match (Table 20)",
        "",
        f"- Nearest healthy participant's LnFwr compensatory movement: **{src.healthy}** "
        f"({src.metric} distance {src.distance:.3f}){passed}.",
        "- Ranking: "
        + ", ".join(f"{h} {d:.3f}" for h, d in src.ranking[:6])
        + (" …" if len(src.ranking) > 6 else "")
        + ".",
        f"- The plan goes from {src.patient}'s own movement to {src.healthy}'s normal "
        f"movement in {plan.k + 1} stages ({plan.k} intermediate trajectories by linear "
        f"interpolation).",
        "",
    ]
    if plan.warm is not None:
        w = plan.warm
        spent = f"{w['spent']} {w['unit']}"
        who = f"the {plan.record.label} learner"
        out += [
            f"Warm start: {who} first learned {w['healthy']}'s "
            f"compensatory → normal movement for {spent} (DTW {w['first']:.3f} → "
            f"{w['final']:.3f}; best constant {w['best_constant']:.3f}).",
            "",
        ]
    else:
        out += ["Warm start: none (stage 1 starts from scratch).", ""]
    if plan.stop is None:
        rule = f"each stage gets {plan.stage_evals} fitness evaluations"
    else:
        rule = (
            "each stage learns until its best DTW improves by at most "
            f"{100 * plan.stop.min_improvement:g} % over {plan.stop.patience} cycles "
            f"(at most {plan.stop.max_cycles})"
        )
    out += [f"Learning: {rule}; stage input: `{plan.stage_input}`; seed {plan.seed}.", ""]
    spent_col = plan.unit
    out += ["## What was learned", ""]
    out += _md_table(
        [
            "stage",
            "target",
            "input",
            spent_col,
            "carry-over DTW",
            "first DTW",
            "final DTW",
            "best-constant DTW",
            "DTW to normal",
            "path error mean (cm)",
            "path error worst (cm)",
        ],
        [
            [
                str(r["stage"]),
                r["target"],
                r["input"],
                str(r[spent_col]),
                _num(r["carry_over_dtw"], 3),
                _num(r["first_dtw"], 3),
                _num(r["final_dtw"], 3),
                _num(r["best_constant_dtw"], 3),
                _num(r["dtw_to_normal"], 3),
                _num(r["path_error_mean_cm"], 1),
                _num(r["path_error_max_cm"], 1),
            ]
            for r in rows
        ],
        "lllrrrrrrrr",
    )
    out += [
        "",
        "DTW (Eq. 3) in metres, of the learned trajectory against the stage's target; "
        "carry-over: the previous state's DTW on the new stage before any cycle; "
        "best constant: the DTW of the best flat line (a result above it learned nothing "
        "useful). Path error: the distance between the learned path and the stage's target, "
        "point by point (the data's frame).",
        "",
        "## What the robot would do",
        "",
    ]

    out += _md_table(
        [
            "stage",
            "status",
            "path error mean (% of extent)",
            "learned duration (s)",
            "exported duration (s)",
            "peak speed (°/s)",
            "peak acceleration (°/s²)",
            "peak jerk (°/s³)",
            "time at ≥ 95 % of speed / accel. / jerk limit",
            "IK residual worst (mm)",
            "out of reach",
            "replay error mean, ideal (cm)",
            "replay error mean, gravity (cm)",
            "replay error worst, gravity (cm)",
        ],
        [
            [
                str(r["stage"]),
                {"passed": "passed", "review": "**review**", "refused": "**refused**"}[r["status"]],
                f"{r['path_error_mean_pct']:.0f} %",
                f"{r['learned_duration_s']:.2f}",
                _num(r["retimed_duration_s"], 2),
                _peak_cell(r["peak_speed_deg_s"], r["peak_speed_joint"]),
                _peak_cell(r["peak_acceleration_deg_s2"], r["peak_acceleration_joint"]),
                _peak_cell(r["peak_jerk_deg_s3"], r["peak_jerk_joint"]),
                "–"
                if r["time_at_speed_limit_pct"] is None
                else f"{r['time_at_speed_limit_pct']:.0f} / "
                f"{r['time_at_acceleration_limit_pct']:.0f} / {r['time_at_jerk_limit_pct']:.0f} %",
                f"{1000 * r['ik_residual_max_m']:.2f}",
                f"{r['unreachable_points']}/{r['points']}",
                _num(r["replay_error_mean_cm"], 2),
                _num(r["gravity_replay_error_mean_cm"], 2),
                _num(r["gravity_replay_error_max_cm"], 2),
            ]
            for r in rows
        ],
        "llrrrrrrrrrrrr",
    )
    out += [
        "",
        "Status: passed (the limit checks, and the mean path error within the "
        f"{plan.limits.tolerance_cm:g} cm tolerance), review (the checks passed, the path "
        "error is over the tolerance: a therapist should look before use), refused (the "
        "checks failed: nothing exported). Peaks: of the exported joint angles, the largest "
        "over the joints (which one in brackets); the share of time some joint is at 95 % or "
        "more of that limit. IK residual: how far the fingertip stays from a learned point. "
        "Replay: the exported stage played on the MuJoCo arm, ideal (gravity off, ideal "
        "servos) and with gravity (gravity compensation g(q_d) plus the same PD servos); its "
        "error is the distance between the simulated fingertip and the commanded one.",
        "",
    ]
    for r in rows:
        if not r["accepted"]:
            out += [f"- **Stage {r['stage']} ({r['target']}) refused:** {r['refusal']}.", ""]
    out += ["## Limits", "", *_limits_md(plan), ""]
    bad = [r for r in rows if r["unreachable_points"]]
    out += [
        "## The arm",
        "",
        f"- Each learned trajectory is taken relative to {src.patient}'s moving shoulder, "
        f"rotated into the arm's frame by {src.patient}'s body frame"
        + (", mirrored onto our right arm (y → −y)" if src.frame.mirrored else "")
        + f", and scaled by {ROBOT_ARM_LENGTH:.2f} m / {src.frame.human_arm_length:.3f} m "
        f"= {src.frame.scale:.3f}.",
        "- Joint angles: inverse kinematics with motors 1–4 and the elbow (wrist and "
        f"fingers at rest), within the patient's range of motion; reached = within "
        f"{plan.stages[0].ik.tol:g} m.",
        "- Timing: one jerk-limited profile along the path (ruckig) under the speed, "
        "acceleration and jerk limits, never faster than learned, from rest to rest with "
        "zero acceleration at both ends; the path in space is unchanged.",
    ]
    for r in bad:
        out.append(
            f"- **Stage {r['stage']} ({r['target']}): {r['unreachable_points']} of "
            f"{r['points']} points out of reach**; the fingertip stays up to "
            f"{r['ik_residual_max_m']:.3f} m away (see `reachable` and `ik_residual_m` "
            f"in its angles CSV)."
        )
    if not bad:
        out.append("- Every point of every stage is within reach.")
    tm = plan.timings
    if tm:
        out += [
            "",
            "## Time",
            "",
            "- "
            + ", ".join(
                f"{k.removesuffix('_s').replace('_', ' ')} {v:.1f} s" for k, v in tm.items()
            )
            + ".",
        ]
    out += ["", "## Files", ""] + [f"- `{f}`" for f in files] + [""]
    if banner:
        out += [
            "These numbers come from a synthetic stand-in, not from a real patient; they "
            "show that the plan can be made, not what it would do for anyone.",
            "",
        ]
    return "\n".join(out)
