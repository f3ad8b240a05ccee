"""Every constant of the synthetic stand-in, in one frozen dataclass, :class:`SynthParams`.

Each field's metadata holds its unit and meaning; the parameter table of ``docs/trsp.md`` is
generated from this class (:func:`synth_params_markdown`, ``python
scripts/write_parameters_doc.py``), and a test keeps the two in step. The magnitudes follow
what is known of the real recordings (docs/trsp.md, "Realistic magnitudes"); the rest are our
choices, marked as such in the table. Lengths are metres, times seconds; "× size" means the
value is multiplied by the person's body size (1 = a 1.75 m adult).
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields

__all__ = ["PARAMS", "SynthParams", "synth_params_markdown"]

GROUPS = {
    "styles": "Latent movement styles of the healthy participants",
    "person": "One person: body, seat, how they deviate from their style",
    "timing": "Repetitions in time",
    "reach": "The hand's path",
    "compensation": "Compensations (simulated by the healthy, natural in patients)",
    "patient": "Patients' affected side",
    "body": "The skeleton (body frame: X the person's right, Y up, Z forward)",
    "sensor": "The camera and the Kinect's noise",
}


def _p(default, unit: str, doc: str, group: str, *, pair: bool = False):
    """A field; ``pair`` marks two numbers that are not a range (shown as ``(a, b)``)."""
    meta = {"unit": unit, "doc": doc, "group": group, "pair": pair}
    return field(default=default, metadata=meta)


@dataclass(frozen=True)
class SynthParams:
    """The synthetic generator's constants (see the module docstring and docs/trsp.md)."""

    # --- styles
    n_styles: int = _p(4, "", "latent healthy styles (2–4); the paper finds 3–4 clusters", "styles")
    style_reach: float = _p(
        0.04, "m", "± reach offset of a style from the middle of the range", "styles"
    )
    style_bulge: float = _p(0.05, "m", "± sideways bulge of a style's outward path", "styles")
    style_depth: float = _p(0.025, "m", "± forward offset of a style's rest position", "styles")
    style_jitter: tuple = _p(
        (0.9, 1.1), "×", "random factor on each of those three per style", "styles"
    )
    style_back_ratio: tuple = _p(
        (0.3, 0.9), "", "return-path bulge / outward bulge, spread over the styles", "styles"
    )
    style_lift: tuple = _p(
        (0.0, 0.03), "m", "hand lift at mid-reach, spread over the styles", "styles"
    )
    style_skew: tuple = _p(
        (0.8, 1.25), "", "velocity skew (time-warp exponent), spread over the styles", "styles"
    )
    style_out_share: tuple = _p(
        (0.42, 0.56), "", "share of the moving time spent reaching out", "styles"
    )
    # --- one person
    body_size: tuple = _p((0.95, 1.05), "×", "body size of a person (1 = a 1.75 m adult)", "person")
    seat_jitter: tuple = _p(
        (0.05, 0.10, 1.0), "m, m, °", "seat offset s.d.: sideways, depth, yaw", "person"
    )
    patient_spread: float = _p(
        2.0, "×", "patients deviate this much more from their style", "person"
    )
    person_reach_sd: float = _p(0.005, "m", "s.d. of a person's reach around the style's", "person")
    person_bulge_sd: float = _p(
        0.003, "m", "s.d. of a person's path bulge around the style's", "person"
    )
    person_back_ratio_sd: float = _p(0.05, "", "s.d. of the return-bulge ratio", "person")
    back_ratio_limits: tuple = _p((0.1, 1.2), "", "the return-bulge ratio is kept within", "person")
    person_lift_sd: float = _p(0.003, "m", "s.d. of the lift (never below 0)", "person")
    person_skew_sd: float = _p(0.02, "", "s.d. of the velocity skew", "person")
    skew_limits: tuple = _p((0.7, 1.4), "", "the velocity skew is kept within", "person")
    person_depth_sd: float = _p(0.004, "m", "s.d. of the rest depth", "person")
    person_out_share_sd: float = _p(0.01, "", "s.d. of the outward share", "person")
    out_share_limits: tuple = _p((0.35, 0.65), "", "the outward share is kept within", "person")
    age_healthy: tuple = _p((22, 61), "years", "invented ages of the healthy (half-open)", "person")
    age_patient: tuple = _p(
        (45, 81), "years", "invented ages of the patients (half-open)", "person"
    )
    # --- timing
    rep_healthy: tuple = _p(
        (2.0, 2.8), "s", "repetition duration, healthy (real data: 2–4 s)", "timing"
    )
    rep_patient: tuple = _p(
        (3.0, 8.0),
        "s",
        "repetition duration on an affected side, by severity (real: 3–8 s)",
        "timing",
    )
    rep_severity_sd: float = _p(
        0.05, "", "s.d. of the severity that sets an affected side's duration", "timing"
    )
    patient_slowdown: float = _p(
        1.15, "×", "a patient's unaffected side is this much slower", "timing"
    )
    rep_duration_sd: float = _p(0.06, "", "s.d. of one repetition's duration (relative)", "timing")
    rep_duration_limits: tuple = _p(
        (0.8, 1.2), "×", "a repetition's duration factor is kept within", "timing"
    )
    rest_healthy: tuple = _p((0.15, 0.5), "s", "rest between repetitions, healthy", "timing")
    rest_patient: tuple = _p((0.4, 1.5), "s", "rest between repetitions, patients", "timing")
    lead: tuple = _p(
        (0.3, 0.8), "s", "stillness before the first and after the last repetition", "timing"
    )
    hold: tuple = _p((0.05, 0.2), "s", "hold at the far point", "timing")
    affected_hold_factor: float = _p(
        2.0, "×", "holds last this much longer on an affected side", "timing"
    )
    min_moving: float = _p(0.4, "s", "shortest moving time of a repetition", "timing")
    tiny_time_scale: float = _p(
        0.5, "×", "the tiny profile's trials are this much shorter", "timing"
    )
    # --- reach
    fwr_reach: tuple = _p(
        (0.20, 0.35), "m", "healthy forward reach; styles sit around its middle", "reach"
    )
    side_reach: tuple = _p((0.25, 0.45), "m", "healthy side-to-side reach", "reach")
    hand_rest_fwr: tuple = _p(
        (0.16, 0.22, 0.18),
        "× size",
        "where the hand rests for Fwr_Bck (x towards the moving side)",
        "reach",
    )
    hand_rest_side: tuple = _p(
        (0.05, 0.22, 0.30), "× size", "where the hand rests for Sd2Sd_Bck", "reach"
    )
    rest_drift: float = _p(
        0.004, "m", "s.d. of the rest point from one repetition to the next", "reach"
    )
    rest_drift_axes: tuple = _p((1.0, 0.3, 1.0), "×", "that drift per axis (x, y, z)", "reach")
    rep_reach_sd: float = _p(0.03, "", "s.d. of one repetition's reach (relative)", "reach")
    rep_bulge_sd: float = _p(0.003, "m", "s.d. of one repetition's path bulge", "reach")
    unaffected_reach: tuple = _p(
        (0.9, 1.0), "×", "a patient's reach on the unaffected side", "reach"
    )
    # --- compensation
    lean: tuple = _p((0.08, 0.20), "m", "LnFwr upper-trunk displacement", "compensation")
    lean_reach: tuple = _p((0.9, 1.1), "×", "reach while leaning", "compensation")
    lean_drop: tuple = _p(
        (0.01, 0.03), "m", "the hand dips this much while leaning", "compensation"
    )
    lean_medial: tuple = _p((0.01, 0.03), "m", "and drifts this much medially", "compensation")
    trunk_height: float = _p(
        0.52, "× size", "pelvis to shoulders: the lever of the lean", "compensation"
    )
    max_lean_sine: float = _p(0.9, "", "the lean angle's sine is kept below", "compensation")
    rotation_deg: tuple = _p((10.0, 25.0), "°", "TrRot trunk yaw", "compensation")
    rotation_reach: tuple = _p((1.0, 1.1), "×", "reach with trunk rotation", "compensation")
    rotation_medial: float = _p(
        0.03, "m", "the path curves this much medially with trunk rotation", "compensation"
    )
    elevation: tuple = _p((0.03, 0.06), "m", "ShElev shoulder lift", "compensation")
    elevation_reach: tuple = _p((0.9, 1.0), "×", "reach with shoulder elevation", "compensation")
    elevation_hand_share: float = _p(
        0.5, "×", "the hand rises by this share of the shoulder lift", "compensation"
    )
    rep_compensation_sd: float = _p(
        0.08, "", "s.d. of one repetition's compensation (relative)", "compensation"
    )
    label_threshold: float = _p(
        0.2, "", "share of the compensation's peak above which a frame is labelled", "compensation"
    )
    # --- patients
    severity: tuple = _p((0.2, 0.9), "", "a patient's severity (0 healthy … 1 severe)", "patient")
    affected_reach_loss: float = _p(
        0.55, "× severity", "the reach is shortened by this on the affected side", "patient"
    )
    affected_bulge_factor: float = _p(
        1.5, "×", "the path bulges this much more on the affected side", "patient"
    )
    tremor: float = _p(0.004, "m × severity", "tremor amplitude", "patient")
    tremor_hz: tuple = _p((4.0, 6.0), "Hz", "tremor frequency", "patient")
    tremor_direction: tuple = _p((1.0, 1.0, 0.5), "", "tremor direction (normalised)", "patient")
    patient_compensations: tuple = _p(
        ("LnFwr", "LnFwr", "LnFwr", "TrRot", "ShElev"),
        "",
        "a patient's natural compensation is drawn from these (LnFwr 3/5)",
        "patient",
    )
    patient_compensation: tuple = _p(
        (0.25, 0.75), "", "its size: (a + b · severity) × the healthy maximum", "patient", pair=True
    )
    patient_compensation_jitter: tuple = _p((0.8, 1.0), "×", "and a random factor on it", "patient")
    fma: tuple = _p((66, 50), "", "invented FMA-UE score: a − b · severity", "patient", pair=True)
    # --- body
    trunk: tuple = _p(
        (
            ("SpineMid", (0.0, 0.26, 0.0)),
            ("SpineShoulder", (0.0, 0.52, -0.01)),
            ("Neck", (0.0, 0.58, 0.0)),
            ("Head", (0.0, 0.70, 0.02)),
            ("ShoulderLeft", (-0.17, 0.50, -0.01)),
            ("ShoulderRight", (0.17, 0.50, -0.01)),
        ),
        "x, y × size; z m",
        "the trunk's joints above SpineBase, which lean, turn and sway",
        "body",
    )
    legs: tuple = _p(
        (
            ("SpineBase", (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
            ("HipLeft", (-0.08, 0.0, 0.0), (0.0, -0.03, 0.02)),
            ("HipRight", (0.08, 0.0, 0.0), (0.0, -0.03, 0.02)),
            ("KneeLeft", (-0.10, 0.0, 0.42), (0.0, -0.05, 0.0)),
            ("KneeRight", (0.10, 0.0, 0.42), (0.0, -0.05, 0.0)),
            ("AnkleLeft", (-0.11, -0.48, 0.45), (0.0, 0.0, 0.0)),
            ("AnkleRight", (0.11, -0.48, 0.45), (0.0, 0.0, 0.0)),
            ("FootLeft", (-0.11, -0.52, 0.57), (0.0, 0.0, 0.0)),
            ("FootRight", (0.11, -0.52, 0.57), (0.0, 0.0, 0.0)),
        ),
        "× size, or m",
        "the seated pelvis and legs, fixed: per axis × size where the first triple is not 0, "
        "else the second (m)",
        "body",
    )
    sway: float = _p(0.003, "m", "breathing sway of the trunk", "body")
    sway_hz: float = _p(0.25, "Hz", "its frequency", "body")
    sway_lever: float = _p(0.5, "× size", "its lever (the sway angle is sway / lever)", "body")
    upper_arm: float = _p(0.31, "× size", "shoulder to elbow", "body")
    forearm: float = _p(0.27, "× size", "elbow to wrist", "body")
    hand: float = _p(0.08, "× size", "wrist to hand", "body")
    hand_tip: float = _p(0.07, "× size", "hand to hand tip", "body")
    thumb: tuple = _p(
        (0.04, 0.02), "× size, m", "the thumb: medial of the hand, and up", "body", pair=True
    )
    resting_hand: tuple = _p(
        (0.20, 0.20, 0.22), "× size", "where the other hand rests on the table", "body"
    )
    hand_direction_weights: tuple = _p(
        (1.0, 0.3, 1.0), "", "the hand points along shoulder → target, y damped", "body"
    )
    elbow_pole: tuple = _p(
        (0.6, -1.0, -0.3), "", "the elbow bends towards this (x outwards)", "body"
    )
    # --- sensor
    camera_distance: tuple = _p((2.3, 2.7), "m", "sensor to SpineBase", "sensor")
    camera_height: tuple = _p((0.45, 0.65), "m", "sensor above SpineBase", "sensor")
    camera_pitch_deg: tuple = _p((2.0, 6.0), "°", "sensor tilted down", "sensor")
    jitter: tuple = _p((0.005, 0.015), "m", "Kinect jitter s.d. per trial (also its cap)", "sensor")
    jitter_corr: float = _p(0.5, "", "AR(1) frame-to-frame correlation of the jitter", "sensor")
    hand_jitter: float = _p(1.3, "×", "the hands' joints jitter this much more", "sensor")
    patient_jitter: float = _p(1.15, "×", "patients' trials jitter this much more", "sensor")
    spike_rate: float = _p(0.001, "", "tracking spikes per joint and frame", "sensor")
    spike_size: float = _p(0.06, "m", "s.d. per axis of a spike", "sensor")
    spike_frames: tuple = _p((1, 4), "frames", "a spike lasts this long (half-open)", "sensor")


PARAMS = SynthParams()


def _numbers(values) -> str:
    return "(" + ", ".join(f"{v:g}" for v in values) + ")"


def _shown(value, unit: str, pair: bool = False) -> str:
    """A default as the table shows it: ``a–b unit`` for a range, ``(x, y, z) unit`` else."""
    if isinstance(value, tuple) and value and isinstance(value[0], tuple):  # named points
        return "; ".join(f"{name} " + " ".join(map(_numbers, xyz)) for name, *xyz in value)
    if isinstance(value, tuple) and all(isinstance(v, str) for v in value):
        return ", ".join(value)
    if isinstance(value, tuple):
        text = f"{value[0]:g}–{value[1]:g}" if len(value) == 2 and not pair else _numbers(value)
    else:
        text = f"{value:g}"
    if unit == "×":
        return f"×{text}"
    return f"{text} {unit}".strip()


def synth_params_markdown() -> str:
    """The parameter table of ``docs/trsp.md``, generated from :class:`SynthParams`."""
    lines = []
    for group, title in GROUPS.items():
        lines += [f"**{title}**", "", "| Field | Default | Meaning |", "|---|---|---|"]
        for f in fields(SynthParams):
            if f.metadata["group"] == group:
                shown = _shown(f.default, f.metadata["unit"], f.metadata["pair"])
                lines.append(f"| `{f.name}` | {shown} | {f.metadata['doc']} |")
        lines.append("")
    return "\n".join(lines)
