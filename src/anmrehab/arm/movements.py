"""The Artificial World movements: shrug, swing, side-lift, up-lift and their 15 combinations.

docs/model.md §11 [ours]: a movement takes its motor from rest to a preset angle and back
once, with a minimum-jerk profile, inside the 15 s window; presets are shrug 25°, swing 45°,
side-lift 80°, up-lift 90°. A combination moves its motors at the same time [paper]. The
fingertip is recorded every 300 ms, 50 points (t = 0, 0.3, …, 14.7 s) [paper].

One movement of amplitude ``A``, onset ``t0`` and duration ``D`` (out and back) is

    θ(t) = A · s(1 − |2(t − t0)/D − 1|)   for t0 ≤ t ≤ t0 + D, else 0,
    s(τ) = 10τ³ − 15τ⁴ + 6τ⁵                (minimum jerk, rest to rest),

two minimum-jerk strokes, rest → A in D/2 and back in D/2, with zero velocity and acceleration
at both ends and at the peak. The default timing, onset 1.2 s and duration 12 s, puts the peak
on a sample (t = 7.2 s, sample 24), so the recorded trajectory reaches the preset exactly.
"""

from __future__ import annotations

import difflib
import itertools
import math
from collections.abc import Iterable, Mapping

import numpy as np

from anmrehab.arm.joints import MOTOR_NAMES, MOTOR_RANGES
from anmrehab.arm.kinematics import forward
from anmrehab.data.trajectory import Trajectory
from anmrehab.errors import OptionError

__all__ = [
    "AMPLITUDES",
    "DT",
    "MOVEMENTS",
    "N_POINTS",
    "RANDOM_AMPLITUDE_SPAN",
    "RANDOM_MIN_DURATION",
    "TIMING",
    "angle_profiles",
    "combination_name",
    "combinations",
    "minimum_jerk",
    "parse_combo",
    "random_movement",
    "world_dataset",
    "world_trajectory",
]

#: The four movements in canonical order; movement i drives motor i + 1 (docs/model.md §11).
MOVEMENTS: tuple[str, ...] = MOTOR_NAMES
#: Preset amplitudes, deg [default].
AMPLITUDES: dict[str, float] = {"shrug": 25.0, "swing": 45.0, "side-lift": 80.0, "up-lift": 90.0}
#: Points per trajectory and sampling interval, s [paper: every 300 ms, 50 points].
N_POINTS = 50
DT = 0.3
#: Default (onset, duration) of every movement, s [default]: peak at 7.2 s = sample 24.
TIMING: tuple[float, float] = (1.2, 12.0)
#: Random amplitudes are drawn from this span times the preset, capped at the upper limit.
RANDOM_AMPLITUDE_SPAN: tuple[float, float] = (0.25, 1.25)
#: Shortest random movement (out and back), s.
RANDOM_MIN_DURATION = 3.0

_SEP = "+"


def combination_name(combo: Iterable[str]) -> str:
    """'shrug+swing' for ('shrug', 'swing'); the movements must be in canonical order."""
    return _SEP.join(combo)


def combinations() -> list[tuple[str, ...]]:
    """All 15 combinations [paper]: 4 singles, 6 pairs, 4 triples, 1 with all four."""
    return [c for r in range(1, len(MOVEMENTS) + 1) for c in itertools.combinations(MOVEMENTS, r)]


def parse_combo(combo: str | Iterable[str]) -> tuple[str, ...]:
    """The canonical tuple of a combination given by name ('swing+shrug') or as names.

    Order and repetition do not matter. An unknown name raises :class:`OptionError` with the
    closest valid combination or movement.
    """
    if isinstance(combo, str):
        parts = [p.strip() for p in combo.split(_SEP)]
        label = combo
    else:
        parts = [str(p).strip() for p in combo]
        label = combination_name(parts)
    unknown = [p for p in parts if p not in MOVEMENTS]
    if unknown or not parts:
        valid = [combination_name(c) for c in combinations()]
        close = difflib.get_close_matches(label, valid, n=1, cutoff=0.5)
        if not close and unknown:
            close = difflib.get_close_matches(unknown[0], MOVEMENTS, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise OptionError(
            f"unknown movement combination {label!r}{hint} (movements: "
            f"{', '.join(MOVEMENTS)}, joined by '+', e.g. 'shrug+swing')"
        )
    return tuple(m for m in MOVEMENTS if m in parts)


def minimum_jerk(tau) -> np.ndarray:
    """The minimum-jerk rest-to-rest profile s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, τ clipped to [0, 1]."""
    t = np.clip(np.asarray(tau, dtype=np.float64), 0.0, 1.0)
    return t**3 * (10.0 + t * (-15.0 + 6.0 * t))


def _stroke(times: np.ndarray, amplitude: float, onset: float, duration: float) -> np.ndarray:
    phase = (times - onset) / duration  # 0 at onset, 1 at the end of the return
    tau = 1.0 - np.abs(2.0 * phase - 1.0)  # 0 → 1 at the peak → 0
    return amplitude * np.where((phase >= 0) & (phase <= 1), minimum_jerk(tau), 0.0)


def _check_timing(name: str, onset: float, duration: float, window: float) -> None:
    ok = all(isinstance(v, int | float) and math.isfinite(v) for v in (onset, duration))
    if not ok or duration <= 0 or onset < 0 or onset + duration > window + 1e-9:
        raise OptionError(
            f"timing of {name!r}: (onset {onset!r} s, duration {duration!r} s) must lie inside "
            f"the window [0, {window:g}] s with duration > 0"
        )


def angle_profiles(
    combo: str | Iterable[str],
    n: int = N_POINTS,
    dt: float = DT,
    amplitudes: Mapping[str, float] | None = None,
    timings: Mapping[str, tuple[float, float]] | None = None,
) -> np.ndarray:
    """Motor angles (n, 4), deg, of a combination sampled at t = 0, dt, …, (n − 1)·dt.

    ``amplitudes`` and ``timings`` (``{movement: (onset, duration)}``, seconds) override the
    presets per movement; motors not in the combination stay at rest (0°). Amplitudes must lie
    inside the motor's working range.
    """
    moving = parse_combo(combo)
    if not isinstance(n, int | np.integer) or n < 2:
        raise OptionError(f"angle_profiles: n must be an integer ≥ 2, got {n!r}")
    if not (isinstance(dt, int | float) and math.isfinite(dt) and dt > 0):
        raise OptionError(f"angle_profiles: dt must be a number > 0, got {dt!r}")
    for label, given in (("amplitudes", amplitudes), ("timings", timings)):
        extra = set(given or ()) - set(moving)
        if extra:
            raise OptionError(
                f"angle_profiles: {label} given for {sorted(extra)}, which "
                f"{combination_name(moving)!r} does not move"
            )
    times = dt * np.arange(n)
    window = times[-1]
    out = np.zeros((n, len(MOVEMENTS)))
    for m in moving:
        i = MOVEMENTS.index(m)
        amp = float((amplitudes or {}).get(m, AMPLITUDES[m]))
        lo, hi = MOTOR_RANGES[i]
        if not (math.isfinite(amp) and lo <= amp <= hi):
            raise OptionError(
                f"amplitude of {m!r} is {amp!r}°, outside its working range [{lo:g}, {hi:g}]°"
            )
        onset, duration = (timings or {}).get(m, TIMING)
        _check_timing(m, onset, duration, window)
        out[:, i] = _stroke(times, amp, onset, duration)
    return out


def world_trajectory(combo: str | Iterable[str]) -> Trajectory:
    """The fingertip path of a combination with preset amplitudes and timing (50 × 0.3 s)."""
    moving = parse_combo(combo)
    points = forward(angle_profiles(moving)).points
    return Trajectory(points, DT, combination_name(moving))


def world_dataset() -> dict[str, Trajectory]:
    """The Artificial World dataset: the 15 combinations' trajectories, by name, in order."""
    return {combination_name(c): world_trajectory(c) for c in combinations()}


def random_movement(
    rng: np.random.Generator, n: int = N_POINTS, dt: float = DT
) -> tuple[str, np.ndarray, Trajectory]:
    """A random movement for perpetual learning [paper: "randomly changing movement trajectories"].

    Draws a combination uniformly from the 15, then per moving motor an amplitude uniform in
    :data:`RANDOM_AMPLITUDE_SPAN` × preset (capped at the motor's upper limit) and a timing: a
    duration uniform in [:data:`RANDOM_MIN_DURATION`, window] and an onset uniform in what
    is left of the window. Returns (name, angles (n, 4) deg, fingertip trajectory).
    """
    if not isinstance(rng, np.random.Generator):
        raise OptionError(
            f"random_movement: rng must be a numpy.random.Generator "
            f"(np.random.default_rng(seed)), got {type(rng).__name__}"
        )
    window = dt * (n - 1)
    if window < RANDOM_MIN_DURATION:
        raise OptionError(
            f"random_movement: the window {window:g} s is shorter than the shortest movement "
            f"({RANDOM_MIN_DURATION:g} s); use more points or a longer dt"
        )
    combos = combinations()
    moving = combos[int(rng.integers(len(combos)))]
    amplitudes, timings = {}, {}
    for m in moving:
        upper = MOTOR_RANGES[MOVEMENTS.index(m), 1]
        lo, hi = (f * AMPLITUDES[m] for f in RANDOM_AMPLITUDE_SPAN)
        amplitudes[m] = min(float(rng.uniform(lo, hi)), float(upper))
        duration = float(rng.uniform(RANDOM_MIN_DURATION, window))
        timings[m] = (float(rng.uniform(0.0, window - duration)), duration)
    angles = angle_profiles(moving, n, dt, amplitudes, timings)
    name = combination_name(moving)
    return name, angles, Trajectory(forward(angles).points, dt, name)
