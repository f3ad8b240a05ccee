"""The people of the synthetic stand-in: their latent styles, their bodies and seats, and the
camera that sees them; and the random streams everything is drawn from.

Every draw comes from ``default_rng(SeedSequence(seed, spawn_key=key))`` keyed by what is
drawn (0: the study's camera, 1: the styles, 2: a person, 3: a trial), so a trial does not
depend on the order of generation, and the same seed gives the same data.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from anmrehab.data.trsp.constants import AFFECTED_SIDE
from anmrehab.data.trsp.synth.cohort import FULL_HEALTHY, FULL_PATIENTS
from anmrehab.data.trsp.synth.params import SynthParams
from anmrehab.errors import OptionError

__all__ = ["Camera", "Person", "Style", "camera", "check_seed", "person", "stream", "uniform"]


def check_seed(seed) -> int:
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise OptionError(f"seed must be a non-negative integer, got {seed!r}")
    return int(seed)


def stream(seed: int, *key: int) -> np.random.Generator:
    """The generator of what ``key`` names (see the module docstring)."""
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=tuple(key)))


def uniform(rng: np.random.Generator, lohi) -> float:
    return float(rng.uniform(lohi[0], lohi[1]))


def subject_key(subject: str) -> tuple[int, int]:
    return (0 if subject[0] == "H" else 1, int(subject[1:]))


@dataclass(frozen=True)
class Style:
    reach: float  # m, offset of the reach length from the middle of the range
    curvature: float  # m, sideways bulge of the outward path at mid-reach
    back_ratio: float  # return-path bulge / outward bulge
    lift: float  # m, hand lift at mid-reach
    skew: float  # time-warp exponent: < 1 peaks velocity early, > 1 late
    start_depth: float  # m, where the hand rests (forward offset)
    out_share: float  # share of the moving time spent reaching out


#: Corners of a regular tetrahedron in (reach, bulge, rest depth): any two styles differ in
#: two of the three strong attributes, so all styles are about equally far apart and no pair
#: of styles forms a super-cluster.
_TETRAHEDRON = ((1, 1, 1), (1, -1, -1), (-1, 1, -1), (-1, -1, 1))


def style_prototypes(seed: int, p: SynthParams) -> list[Style]:
    """``n_styles`` (2–4) well-separated prototypes.

    The strong attributes sit on tetrahedron corners (:data:`_TETRAHEDRON`): reach
    ±``style_reach`` around the middle of the range, path bulge ±``style_bulge``, rest depth
    ±``style_depth`` (each times a ``style_jitter`` factor), so that each contributes about
    equally to the Euclidean distance of two central trajectories. Weak attributes (return
    bulge ratio, lift, velocity skew, outward share) take evenly spaced values, shuffled.
    """
    k = p.n_styles
    if not 2 <= k <= 4:
        raise OptionError(f"n_styles must be 2, 3 or 4, got {k!r}")
    rng = stream(seed, 1)
    corners = [_TETRAHEDRON[i] for i in rng.permutation(4)[:k]]

    def spread(lohi):
        return rng.permutation(np.linspace(lohi[0], lohi[1], k))

    back, lift, skew, share = (
        spread(p.style_back_ratio),
        spread(p.style_lift),
        spread(p.style_skew),
        spread(p.style_out_share),
    )
    out = []
    for i, (r, c, d) in enumerate(corners):
        j = rng.uniform(p.style_jitter[0], p.style_jitter[1], 3)
        out.append(
            Style(
                reach=float(r * p.style_reach * j[0]),
                curvature=float(c * p.style_bulge * j[1]),
                back_ratio=float(back[i]),
                lift=float(lift[i]),
                skew=float(skew[i]),
                start_depth=float(d * p.style_depth * j[2]),
                out_share=float(share[i]),
            )
        )
    return out


def style_assignment(seed: int, p: SynthParams) -> dict[str, int]:
    """Healthy H01–H10 → style index, every style used at least twice; patients → any."""
    rng = stream(seed, 1, 1)
    sizes = [len(FULL_HEALTHY) // p.n_styles] * p.n_styles
    for i in range(len(FULL_HEALTHY) - sum(sizes)):
        sizes[i] += 1
    pool = np.repeat(np.arange(p.n_styles), sizes)
    healthy = rng.permutation(pool)
    patients = rng.integers(0, p.n_styles, len(FULL_PATIENTS))
    out = {s: int(k) for s, k in zip(FULL_HEALTHY, healthy)}
    out.update({s: int(k) for s, k in zip(FULL_PATIENTS, patients)})
    return out


@dataclass(frozen=True)
class Person:
    subject: str
    size: float  # body-size scale (1 = 1.75 m adult)
    style: Style
    severity: float  # 0 healthy … 1 severe
    affected: str | None
    rep_time: float  # s per repetition on a normal (unaffected) arm
    seat: tuple  # lateral m, depth m, yaw rad
    ln_reach: float  # LnFwr reach factor
    ln_drop: float  # m, hand drop while leaning
    ln_medial: float  # m, medial drift while leaning
    comp_kind: str | None  # patients' natural compensation on the affected side
    age: int
    sex: str


@functools.lru_cache(maxsize=256)
def person(seed: int, subject: str, p: SynthParams) -> Person:
    """Subject ``subject``: their style (with their own deviation from it), body and seat."""
    protos = style_prototypes(seed, p)
    style_idx = style_assignment(seed, p)[subject]
    base = protos[style_idx]
    rng = stream(seed, 2, *subject_key(subject))
    patient = subject[0] == "P"
    spread = p.patient_spread if patient else 1.0  # patients vary more around their style
    style = Style(
        reach=base.reach + spread * rng.normal(0, p.person_reach_sd),
        curvature=base.curvature + spread * rng.normal(0, p.person_bulge_sd),
        back_ratio=float(
            np.clip(base.back_ratio + rng.normal(0, p.person_back_ratio_sd), *p.back_ratio_limits)
        ),
        lift=max(0.0, base.lift + rng.normal(0, p.person_lift_sd)),
        skew=float(np.clip(base.skew + spread * rng.normal(0, p.person_skew_sd), *p.skew_limits)),
        start_depth=base.start_depth + spread * rng.normal(0, p.person_depth_sd),
        out_share=float(
            np.clip(base.out_share + rng.normal(0, p.person_out_share_sd), *p.out_share_limits)
        ),
    )
    severity = uniform(rng, p.severity) if patient else 0.0
    seat = (
        rng.normal(0, p.seat_jitter[0]),
        rng.normal(0, p.seat_jitter[1]),
        math.radians(rng.normal(0, p.seat_jitter[2])),
    )
    kind = str(rng.choice(p.patient_compensations)) if patient else None
    return Person(
        subject=subject,
        size=uniform(rng, p.body_size),
        style=style,
        severity=severity,
        affected=AFFECTED_SIDE.get(subject),
        rep_time=uniform(rng, p.rep_healthy) * (p.patient_slowdown if patient else 1.0),
        seat=seat,
        ln_reach=uniform(rng, p.lean_reach),
        ln_drop=uniform(rng, p.lean_drop),
        ln_medial=uniform(rng, p.lean_medial),
        comp_kind=kind,
        age=int(rng.integers(*p.age_patient) if patient else rng.integers(*p.age_healthy)),
        sex=str(rng.choice(["F", "M"])),
    )


@dataclass(frozen=True)
class Camera:
    distance: float
    height: float
    pitch: float  # rad


def camera(seed: int, p: SynthParams) -> Camera:
    """The study's one camera."""
    rng = stream(seed, 0)
    return Camera(
        uniform(rng, p.camera_distance),
        uniform(rng, p.camera_height),
        math.radians(uniform(rng, p.camera_pitch_deg)),
    )
