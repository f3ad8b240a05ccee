"""A synthetic trial in time: 5 repetitions recorded continuously, each a minimum-jerk reach
out and back (Flash & Hogan 1985) with a hold at the far point, rests between repetitions and
still lead-in and lead-out."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from anmrehab.data.trsp.constants import DT
from anmrehab.data.trsp.synth.params import SynthParams
from anmrehab.data.trsp.synth.people import Person, uniform

__all__ = ["N_REPS", "Timeline", "min_jerk", "timeline"]

N_REPS = 5


def min_jerk(tau: np.ndarray) -> np.ndarray:
    """Minimum-jerk position profile 10τ³ − 15τ⁴ + 6τ⁵ on [0, 1] (Flash & Hogan 1985)."""
    t = np.clip(tau, 0.0, 1.0)
    return t**3 * (10.0 + t * (-15.0 + 6.0 * t))


@dataclass(frozen=True)
class Timeline:
    t: np.ndarray  # frame times
    progress: np.ndarray  # 0 at rest, 1 at the far point
    blend: np.ndarray  # 0→1 during the return of rep k: start point k → k+1
    rep: np.ndarray  # index of the current/last repetition start point (0..5)
    outward: np.ndarray  # True while reaching out or holding
    boundaries: tuple[tuple[int, int], ...]


def timeline(rng, person: Person, *, affected: bool, scale: float, p: SynthParams) -> Timeline:
    """When each repetition starts, reaches its far point and returns, frame by frame."""
    patient = person.severity > 0
    if affected:
        lo, hi = p.rep_patient
        severity = person.severity + rng.normal(0, p.rep_severity_sd)
        base = float(np.clip(lo + (hi - lo) * severity, *p.rep_patient))
    else:
        base = person.rep_time
    rest_range = p.rest_patient if patient else p.rest_healthy
    lead_in = uniform(rng, p.lead) * scale
    events = []  # (onset, out, hold, back)
    t = lead_in
    for k in range(N_REPS):
        dur = base * float(np.clip(1 + rng.normal(0, p.rep_duration_sd), *p.rep_duration_limits))
        dur *= scale
        hold = uniform(rng, p.hold) * (p.affected_hold_factor if affected else 1.0) * scale
        moving = max(dur - hold, p.min_moving * scale)
        share = person.style.out_share
        events.append((t, moving * share, hold, moving * (1 - share)))
        t += moving + hold
        if k < N_REPS - 1:
            t += uniform(rng, rest_range) * scale
    total = t + uniform(rng, p.lead) * scale
    n = math.ceil(total / DT) + 1
    times = np.arange(n) * DT
    progress = np.zeros(n)
    blend = np.zeros(n)
    rep = np.zeros(n, dtype=np.int64)
    outward = np.zeros(n, dtype=bool)
    bounds = []
    a = person.style.skew
    for k, (t0, t_out, t_hold, t_back) in enumerate(events):
        t1, t2, t3 = t0 + t_out, t0 + t_out + t_hold, t0 + t_out + t_hold + t_back
        m_out = (times >= t0) & (times < t1)
        m_hold = (times >= t1) & (times < t2)
        m_back = (times >= t2) & (times < t3)
        progress[m_out] = min_jerk(((times[m_out] - t0) / t_out) ** a)
        progress[m_hold] = 1.0
        tau = (times[m_back] - t2) / t_back
        progress[m_back] = 1.0 - min_jerk(tau ** (1.0 / a))
        blend[m_back] = min_jerk(tau)
        outward[m_out | m_hold] = True
        rep[times >= t0] = k
        after = times >= t3
        rep[after] = k + 1
        blend[after] = 0.0
        bounds.append((math.ceil(t0 / DT - 1e-9), math.floor(t3 / DT + 1e-9) + 1))
    return Timeline(times, progress, blend, rep, outward, tuple(bounds))
