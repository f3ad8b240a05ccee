"""The ANM system's parameters: one frozen dataclass, the single list of defaults.

Each field's metadata says where its value comes from:

- ``paper``: Chen & Cheng, *Actuators* 2024 states it;
- ``lit``: the authors' earlier ANM papers (Chen & Conrad 1994/1997/2000, and later);
- ``default``: the paper is silent and this is our choice (listed in ``docs/deviations.md``).

``docs/parameters.md`` is generated from this class (``python scripts/write_parameters_doc.py``),
and a test keeps the two in step.
"""

from __future__ import annotations

import dataclasses
import difflib
import hashlib
import json
from dataclasses import dataclass, field, fields

from anmrehab.errors import OptionError

__all__ = ["LEGACY", "ANMParams", "params_markdown"]


#: Fields added after the first release, with the value that reproduces what a stored dict
#: written without them meant (before ``decode`` existed, every run decoded by index).
LEGACY = {
    "decode": "index",
    "n_controls": 8,
    "control_interp": "linear",
    "reference_block": None,
    "skip_repeats": False,
}


def _p(default, source: str, doc: str, **kw):
    return field(default=default, metadata={"source": source, "doc": doc, **kw})


@dataclass(frozen=True)
class ANMParams:
    """Every constant of the ANM system. Frozen: make a new one with :meth:`replace`."""

    # --- docs/model.md §1 structure
    n_subnets: int = _p(8, "paper", "Comparable subnets: the evolving population.")
    neurons_per_subnet: int = _p(
        32, "paper", "Cytoskeletal neurons per subnet (one per bundle); 33 for Toronto (G = 3)."
    )
    n_high_level: int = _p(8, "default", "High-level reference neurons (masks over bundles).")

    # --- docs/model.md §2-3 one neuron: the cellular automaton
    grid: int = _p(8, "lit", "Side of the square, wrap-around grid of one neuron.")
    p_empty: float = _p(0.1, "default", "Chance a site is empty in a random neuron.")
    p_map: float = _p(0.2, "default", "Chance each MAP edge is present in a random neuron.")
    n_readin: int = _p(8, "default", "Readin enzymes per neuron (distinct non-empty sites).")
    n_readout: int = _p(4, "default", "Readout enzymes per neuron (distinct non-empty sites).")
    delays: tuple[int, int, int] = _p(
        (3, 2, 1), "default", "Same-type propagation delay in steps for C1, C2, C3."
    )
    energies: tuple[int, int, int] = _p(
        (3, 2, 1), "default", "Energy passed through a MAP by an activated C1, C2, C3 site."
    )
    thresholds: tuple[int, int, int] = _p(
        (3, 2, 1), "default", "Energy that activates a C1, C2, C3 site."
    )
    refractory_site: int = _p(8, "default", "Steps a site ignores activations after one.")
    refractory_neuron: int = _p(4, "default", "A neuron fires only if more steps than this passed.")

    # --- docs/model.md §4-5 encoding and decoding
    levels: int = _p(8, "default", "Quantisation levels per input axis (3·levels input lines).")
    delta_in: int = _p(4, "default", "Steps between presented input points.")
    tail_steps: int = _p(
        32, "default", "Steps after the last input point (window = N·Δ_in + tail)."
    )
    delta_max: int = _p(24, "default", "Inter-spike interval (steps) normalised to t = 1.")
    output_range: str = _p(
        "task",
        "default",
        "'task': the sigmoid's [t=0, t=1] span is mapped onto the task's bounds; "
        "'paper': Eq. 1/2 constants as printed.",
        choices=("task", "paper"),
    )
    decode: str = _p(
        "time",
        "default",
        "How a group's m interval values become n_out samples: 'index' (spread by index), "
        "'controls' (index-resampled, averaged into n_controls cells, interpolated back) or "
        "'time' (time-aligned: cell i takes the intervals whose midpoints fall near knot i of "
        "the window; empty cells interpolated). 'time' was chosen over 300 paired runs per "
        "setting; see docs/deviations.md, The decoding, chosen by measurement.",
        choices=("index", "controls", "time"),
    )
    n_controls: int = _p(
        8, "default", "Control points per output group for decode='controls' or 'time'."
    )
    control_interp: str = _p(
        "linear",
        "default",
        "Control points → samples for decode='controls'/'time': 'linear', or 'smooth' (a "
        "natural cubic spline, clipped to the output range).",
        choices=("linear", "smooth"),
    )
    silent: str = _p(
        "rest",
        "default",
        "What a group with < 2 firings outputs: 'top' (the equation at t = 1) or 'rest'.",
        choices=("top", "rest"),
    )

    # --- docs/model.md §6-7 evolution
    p_neuron_mutation: float = _p(
        0.6,
        "default",
        "Chance each neuron of a mutated copy is mutated (in one class). 0.6 measured better "
        "than 0.1, 0.2, 0.4 and 0.8 with the time-aligned decoding (docs/deviations.md).",
    )
    p_mask_flip: float = _p(1 / 32, "default", "Chance each mask bit flips (at least one flips).")
    block: int = _p(16, "default", "Cytoskeletal cycles per block (the level that learns first).")
    reference_block: int | None = _p(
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
    initial_mask: str = _p(
        "ones",
        "default",
        "Initial high-level masks: 'ones' (all bundles) or 'random'.",
        choices=("ones", "random"),
    )

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            choices = f.metadata.get("choices")
            if choices is not None and v not in choices:
                close = difflib.get_close_matches(str(v), choices, n=1)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                raise OptionError(f"ANMParams.{f.name}: {v!r} is not one of {choices}{hint}")
        ints = [
            "n_subnets",
            "neurons_per_subnet",
            "n_high_level",
            "grid",
            "n_readin",
            "n_readout",
            "levels",
            "delta_in",
            "delta_max",
            "block",
        ]
        if int(self.n_controls) < 2:
            raise OptionError(f"ANMParams.n_controls must be ≥ 2, got {self.n_controls}")
        for name in ints:
            if int(getattr(self, name)) < 1:
                raise OptionError(f"ANMParams.{name} must be ≥ 1, got {getattr(self, name)}")
        if self.n_subnets < 2:
            raise OptionError("ANMParams.n_subnets must be ≥ 2 (an elite and a challenger)")
        for name in ("p_empty", "p_map", "p_neuron_mutation", "p_mask_flip"):
            v = getattr(self, name)
            if not 0.0 <= v <= 1.0:
                raise OptionError(f"ANMParams.{name} must be in [0, 1], got {v}")
        if self.p_empty >= 1.0:
            raise OptionError("ANMParams.p_empty must be < 1: a neuron needs non-empty sites")
        cells = self.grid * self.grid
        if self.n_readin > cells or self.n_readout > cells:
            raise OptionError("ANMParams: more enzymes than grid sites")
        for name in ("delays", "energies", "thresholds"):
            v = tuple(int(x) for x in getattr(self, name))
            if len(v) != 3:
                raise OptionError(f"ANMParams.{name} needs 3 values (C1, C2, C3), got {v}")
            object.__setattr__(self, name, v)
        if min(self.delays) < 1:
            raise OptionError(f"ANMParams.delays must each be ≥ 1 step, got {self.delays}")
        if min(self.thresholds) < 1:
            raise OptionError(f"ANMParams.thresholds must each be ≥ 1, got {self.thresholds}")
        if min(self.energies) < 0:
            raise OptionError(f"ANMParams.energies must each be ≥ 0, got {self.energies}")
        if self.reference_block is not None and int(self.reference_block) < 0:
            raise OptionError(
                f"ANMParams.reference_block must be ≥ 0 or None, got {self.reference_block}"
            )
        for name in ("refractory_site", "refractory_neuron", "tail_steps"):
            if int(getattr(self, name)) < 0:
                raise OptionError(f"ANMParams.{name} must be ≥ 0, got {getattr(self, name)}")
        if not 2 <= self.grid <= 32:
            raise OptionError(f"ANMParams.grid must be in [2, 32], got {self.grid}")
        if self.levels > 1000:  # readin enzymes store the line in 16 bits
            raise OptionError(f"ANMParams.levels must be ≤ 1000, got {self.levels}")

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
        names = {f.name for f in fields(cls)}
        unknown = set(d) - names
        if unknown:
            raise OptionError(f"ANMParams: unknown field(s) {sorted(unknown)}")
        kw = {k: v for k, v in LEGACY.items() if k not in d}
        kw.update({k: (tuple(v) if isinstance(v, list) else v) for k, v in d.items()})
        return cls(**kw)

    def digest(self) -> str:
        """A short, stable hash of the parameters (recorded in checkpoints and results)."""
        blob = json.dumps(self.to_dict(), sort_keys=True).encode()
        return hashlib.sha256(blob).hexdigest()[:16]

    def diff(self, other: ANMParams) -> dict:
        """Fields whose values differ: ``{name: (self_value, other_value)}``."""
        a, b = self.to_dict(), other.to_dict()
        return {k: (a[k], b[k]) for k in a if a[k] != b[k]}


def params_markdown() -> str:
    """The Markdown of ``docs/parameters.md``, generated from :class:`ANMParams`."""
    lines = [
        "# ANM parameters",
        "",
        "Generated from `anmrehab.anm.params.ANMParams` by "
        "`python scripts/write_parameters_doc.py`; "
        "a test keeps this file in step with the code. Source: **paper** = Chen & Cheng 2024 "
        "states it; **lit** = the authors' earlier ANM papers; **default** = the paper is "
        "silent and this is our choice (see `docs/deviations.md`).",
        "",
        "| parameter | default | source | meaning |",
        "|---|---|---|---|",
    ]
    for f in fields(ANMParams):
        v = f.default
        shown = f"{v:.6g}" if isinstance(v, float) else repr(v) if isinstance(v, str) else str(v)
        lines.append(f"| `{f.name}` | `{shown}` | {f.metadata['source']} | {f.metadata['doc']} |")
    lines.append("")
    return "\n".join(lines)
