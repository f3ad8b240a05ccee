"""The ANM system's parameters: one frozen dataclass, the single list of defaults.

Each field declares its type and bounds (:mod:`anmrehab.schema.base`: checked by pydantic,
strictly, whenever a set of parameters is made) and its metadata says where its value comes
from:

- ``paper``: Chen & Cheng, *Actuators* 2024 states it;
- ``lit``: the authors' earlier ANM papers (Chen & Conrad 1994/1997/2000, and later);
- ``default``: the paper is silent and this is our choice (listed in ``docs/deviations.md``).

Adding a parameter is one field here: its type and bounds, its default, source and meaning.
``docs/parameters.md`` is generated from this class (``python scripts/write_parameters_doc.py``),
and a test keeps the two in step.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from dataclasses import fields
from typing import Literal

from anmrehab.errors import OptionError
from anmrehab.schema.base import Count, Real, Under, option, show, validated

__all__ = ["EARLIER", "LEGACY", "ANMParams", "random_neuron_chance"]

#: The least chance that one random draw of a neuron's sites has enough non-empty sites for
#: its enzymes: below it, making a population would take endless draws.
MIN_NEURON_CHANCE = 0.01


#: Fields added after the first release, with the value that reproduces what a stored dict
#: written without them meant (before ``decode`` existed, every run decoded by index).
LEGACY = {
    "decode": "index",
    "n_controls": 8,
    "control_interp": "linear",
    "reference_block": None,
    "skip_repeats": False,
    "decode_cells": "nearest",
    "shift_steps": 0,
    "shift_max": 8,
}


#: The fields whose defaults changed with the sample-and-hold decoding and the timing mutation
#: (and the mutation rate, re-chosen with them)
#: (docs/learner-screen.md), at the values that reproduce the learner before them, run for run:
#: ``ANMParams(**EARLIER)`` is the earlier default (docs/baselines.md).
EARLIER = {"decode_cells": "nearest", "shift_steps": 0, "p_neuron_mutation": 0.6}
#: Fields added after parameter digests and run keys were first recorded: left out of
#: :meth:`ANMParams.key_dict` (and so of :meth:`ANMParams.digest`) while they hold their
#: :data:`LEGACY` value, so that a setting that keeps them off keeps its digest.
ADDED_LATER = ("decode_cells", "shift_steps", "shift_max")


def _p(default, source: str, doc: str):
    return option(default, doc, source=source)


#: A chance that must stay below 1.
BelowOne = Under[0, 1]
Delay = Count[1, 64]
Energy = Count[0, 1000]
Threshold = Count[1, 1000]


@validated
class ANMParams:
    """Every constant of the ANM system. Frozen: make a new one with :meth:`replace`."""

    # --- docs/model.md §1 structure
    n_subnets: Count[2, 1024] = _p(8, "paper", "Comparable subnets: the evolving population.")
    neurons_per_subnet: Count[1, 4096] = _p(
        32, "paper", "Cytoskeletal neurons per subnet (one per bundle); 33 for Toronto (G = 3)."
    )
    n_high_level: Count[1, 1024] = _p(
        8, "default", "High-level reference neurons (masks over bundles)."
    )

    # --- docs/model.md §2-3 one neuron: the cellular automaton
    grid: Count[2, 32] = _p(8, "lit", "Side of the square, wrap-around grid of one neuron.")
    p_empty: BelowOne = _p(0.1, "default", "Chance a site is empty in a random neuron.")
    p_map: Real[0, 1] = _p(0.2, "default", "Chance each MAP edge is present in a random neuron.")
    n_readin: Count[1, 1024] = _p(
        8, "default", "Readin enzymes per neuron (distinct non-empty sites)."
    )
    n_readout: Count[1, 1024] = _p(
        4, "default", "Readout enzymes per neuron (distinct non-empty sites)."
    )
    delays: tuple[Delay, Delay, Delay] = _p(
        (3, 2, 1), "default", "Same-type propagation delay in steps for C1, C2, C3."
    )
    energies: tuple[Energy, Energy, Energy] = _p(
        (3, 2, 1), "default", "Energy passed through a MAP by an activated C1, C2, C3 site."
    )
    thresholds: tuple[Threshold, Threshold, Threshold] = _p(
        (3, 2, 1), "default", "Energy that activates a C1, C2, C3 site."
    )
    refractory_site: Count[0, 10_000] = _p(
        8, "default", "Steps a site ignores activations after one."
    )
    refractory_neuron: Count[0, 10_000] = _p(
        4, "default", "A neuron fires only if more steps than this passed."
    )

    # --- docs/model.md §4-5 encoding and decoding
    levels: Count[1, 1000] = _p(
        8, "default", "Quantisation levels per input axis (3·levels input lines)."
    )
    delta_in: Count[1, 1000] = _p(4, "default", "Steps between presented input points.")
    tail_steps: Count[0, 100_000] = _p(
        32, "default", "Steps after the last input point (window = N·Δ_in + tail)."
    )
    delta_max: Count[1, 100_000] = _p(
        24, "default", "Inter-spike interval (steps) normalised to t = 1."
    )
    output_range: Literal["task", "paper"] = _p(
        "task",
        "default",
        "'task': the sigmoid's [t=0, t=1] span is mapped onto the task's bounds; "
        "'paper': Eq. 1/2 constants as printed.",
    )
    decode: Literal["index", "controls", "time"] = _p(
        "time",
        "default",
        "How a group's m interval values become n_out samples: 'index' (spread by index), "
        "'controls' (index-resampled, averaged into n_controls cells, interpolated back) or "
        "'time' (time-aligned: cell i takes the intervals whose midpoints fall near knot i of "
        "the window; empty cells interpolated). 'time' was chosen over 300 paired runs per "
        "setting; see docs/deviations.md, The decoding, chosen by measurement.",
    )
    decode_cells: Literal["nearest", "cover"] = _p(
        "cover",
        "default",
        "decode='time' only (the others ignore it): which cells an interval's value counts "
        "in. 'nearest': the cell of the knot nearest its midpoint; 'cover': sample and hold, "
        "the interval holds its value over [first spike, second spike + 1) and a control is "
        "the duration-weighted mean of the values held in its nearest-knot region (the first "
        "and last regions open-ended). 'cover' chosen over 20 seeds (docs/learner-screen.md).",
    )
    n_controls: Count[2, 1000] = _p(
        8, "default", "Control points per output group for decode='controls' or 'time'."
    )
    control_interp: Literal["linear", "smooth"] = _p(
        "linear",
        "default",
        "Control points → samples for decode='controls'/'time': 'linear', or 'smooth' (a "
        "natural cubic spline, clipped to the output range).",
    )
    silent: Literal["top", "rest"] = _p(
        "rest",
        "default",
        "What a group with < 2 firings outputs: 'top' (the equation at t = 1) or 'rest'.",
    )

    # --- docs/model.md §6-7 evolution
    p_neuron_mutation: Real[0, 1] = _p(
        0.4,
        "default",
        "Chance each neuron of a mutated copy is mutated (in one class). 0.4 measured better "
        "than 0.6 with the sample-and-hold cells and the timing class over 20 seeds "
        "(docs/learner-screen.md); 0.6 was better with nearest-knot cells (docs/deviations.md).",
    )
    shift_steps: Count[0, 1000] = _p(
        2,
        "default",
        "0: off. s > 0 adds a fifth mutation class, timing: each chosen neuron's spike train "
        "is moved by ±1..s steps (equal odds of each sign and size) as it is decoded; the move "
        "is the neuron's offset, kept with its genome, capped at ±shift_max. With it, copy j "
        "mutates class (j + cycle) mod 5. 2 chosen over 20 seeds (docs/learner-screen.md).",
    )
    shift_max: Count[1, 100_000] = _p(
        8, "default", "The largest timing offset (steps) a neuron can reach (shift_steps > 0)."
    )
    p_mask_flip: Real[0, 1] = _p(
        1 / 32, "default", "Chance each mask bit flips (at least one flips)."
    )
    block: Count[1, 1_000_000] = _p(
        16, "default", "Cytoskeletal cycles per block (the level that learns first)."
    )
    reference_block: Count[0, 1_000_000] | None = _p(
        4,
        "default",
        "Reference cycles after each cytoskeletal block; None: as many as `block`; 0: the "
        "masks never learn. 4 measured better than 16 (docs/deviations.md).",
    )
    skip_repeats: bool = _p(
        True,
        "default",
        "Do not score again an output identical to the elite's (the unmutated copy, a neutral "
        "mutation): it gets the elite's known DTW and costs no fitness evaluation. Every "
        "cycle's result is the same either way.",
    )
    initial_mask: Literal["ones", "random"] = _p(
        "ones",
        "default",
        "Initial high-level masks: 'ones' (all bundles) or 'random'.",
    )

    def __post_init__(self):
        """The rules between fields (each field's own bounds are checked before)."""
        if self.shift_steps > self.shift_max:
            raise OptionError(
                f"ANMParams.shift_steps={self.shift_steps} moves a train farther in one step "
                f"than shift_max={self.shift_max} lets it go; lower shift_steps or raise shift_max"
            )
        cells = self.grid * self.grid
        for name in ("n_readin", "n_readout"):
            if getattr(self, name) > cells:
                raise OptionError(
                    f"ANMParams.{name}={getattr(self, name)} is more enzymes than the "
                    f"{self.grid}×{self.grid} grid's {cells} sites; lower it or raise grid"
                )
        need = max(self.n_readin, self.n_readout)
        chance = random_neuron_chance(cells, self.p_empty, need)
        if chance < MIN_NEURON_CHANCE:
            most = _max_p_empty(cells, need)
            raise OptionError(
                f"ANMParams.p_empty={show(self.p_empty)} leaves a {self.grid}×{self.grid} "
                f"neuron about {cells * (1 - self.p_empty):.1f} non-empty sites, and each "
                f"neuron needs {need} (n_readin, n_readout): a random population would take "
                f"endless draws; give p_empty ≤ {most:.2f}, or lower n_readin/n_readout, or "
                f"raise grid"
            )

    # --- derived sizes
    @property
    def n_lines(self) -> int:
        """Input lines: one per (axis, level)."""
        return 3 * self.levels

    def window(self, n_points: int) -> int:
        """Steps in one presentation of ``n_points`` input points."""
        return n_points * self.delta_in + self.tail_steps

    def replace(self, **changes) -> ANMParams:
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        return {
            f.name: (list(v) if isinstance(v := getattr(self, f.name), tuple) else v)
            for f in fields(self)
        }

    @classmethod
    def from_dict(cls, d: dict) -> ANMParams:
        """The parameters of a stored dict (a checkpoint's, a run record's).

        A field that the dict lacks was added after it was written: it takes the value that
        reproduces what the writer did (:data:`LEGACY`), not today's default.
        """
        if not isinstance(d, dict):
            raise OptionError(
                f"ANMParams: the stored parameters must be a JSON object, got {show(d)}"
            )
        names = {f.name for f in fields(cls)}
        unknown = {str(k) for k in d} - names
        if unknown:
            raise OptionError(f"ANMParams: unknown field(s) {sorted(unknown)}")
        kw = {k: v for k, v in LEGACY.items() if k not in d}
        kw.update(d)
        return cls(**kw)

    def key_dict(self) -> dict:
        """:meth:`to_dict` without the fields of :data:`ADDED_LATER` that hold their
        :data:`LEGACY` value (a run's identity, as recorded before they existed)."""
        return {
            k: v for k, v in self.to_dict().items() if not (k in ADDED_LATER and v == LEGACY[k])
        }

    def digest(self) -> str:
        """A short, stable hash of the parameters (recorded in checkpoints and results);
        :meth:`key_dict`'s, so the earlier settings keep their digests."""
        blob = json.dumps(self.key_dict(), sort_keys=True).encode()
        return hashlib.sha256(blob).hexdigest()[:16]

    def diff(self, other: ANMParams) -> dict:
        """Fields whose values differ: ``{name: (self_value, other_value)}``."""
        a, b = self.to_dict(), other.to_dict()
        return {k: (a[k], b[k]) for k in a if a[k] != b[k]}


def random_neuron_chance(sites: int, p_empty: float, need: int) -> float:
    """The chance that a random neuron of ``sites`` sites, each empty with ``p_empty``, has at
    least ``need`` non-empty sites (a binomial tail; :func:`anm.genome.random_neuron` draws
    again until it has)."""
    q = 1.0 - p_empty
    if q >= 1.0:
        return 1.0
    if q <= 0.0:
        return 0.0
    lq, lp = math.log(q), math.log1p(-q)
    total = 0.0
    for k in range(need, sites + 1):
        log_term = (
            math.lgamma(sites + 1) - math.lgamma(k + 1) - math.lgamma(sites - k + 1)
            + k * lq + (sites - k) * lp
        )  # fmt: skip
        total += math.exp(log_term)
    return min(1.0, total)


def _max_p_empty(sites: int, need: int) -> float:
    """The largest p_empty (to 0.01) at which a random neuron is drawn in reasonable time."""
    lo, hi = 0.0, 1.0
    for _ in range(40):
        mid = (lo + hi) / 2
        lo, hi = (
            (mid, hi)
            if random_neuron_chance(sites, mid, need) >= MIN_NEURON_CHANCE
            else (
                lo,
                mid,
            )
        )
    return math.floor(lo * 100) / 100
