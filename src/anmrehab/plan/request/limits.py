"""The safety limits a plan's stages keep, their defaults with sources, and the limits file
(docs/plan.md).

Per joint of the arm's joint table (:mod:`anmrehab.arm.joints`): the patient's **range of
motion** (deg; inside the arm's own joint limits), the peak joint **speed** (°/s),
**acceleration** (°/s²) and **jerk** (°/s³); for every joint, the **range-of-motion margin**
(degrees the exported trajectory keeps from the range's ends); the **accuracy tolerance**
(the mean path error a stage may have, cm, before it is marked for review); and the
fingertip **workspace**, a box in the arm's frame (x forward, y left, z up, m; origin at the
sternum).

Every default has a stated source (:data:`DEFAULT_SOURCES`), recorded in plan.json beside the
numbers. :func:`load_limits` reads a TOML, YAML or JSON file, and :func:`resolve_limits`
applies it and the command line's overrides over the defaults; both go through one pydantic
schema (:class:`LimitsFile`, units by :mod:`.units`), so that any mistake (an unknown key, a
wrong unit, a speed ≤ 0, a margin wider than the range) is one line naming the file, the key
and what to write instead. A file, every key optional::

    max_speed = 30            # deg/s, every joint (a string may carry its unit: "0.5 rad/s")
    max_acceleration = 60     # deg/s^2
    max_jerk = 400            # deg/s^3
    rom_margin = 5            # deg kept from the range's ends
    tolerance = "2 cm"        # mean path error before a stage needs review

    [joints.elbow]
    range = [10, 120]         # deg, the patient's range of motion
    max_speed = "20 deg/s"

    [workspace]               # fingertip box, arm frame, m
    x = [0.0, 0.7]
    z = ["-80 cm", "10 cm"]
"""

from __future__ import annotations

import json
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from anmrehab.arm import joints
from anmrehab.data.reading import check_input_file
from anmrehab.plan.request.schema import message
from anmrehab.plan.request.units import (
    Acceleration,
    Angle,
    Jerk,
    JointName,
    Length,
    LimitsError,
    Speed,
)

__all__ = [
    "AXES",
    "DEFAULT_SOURCES",
    "Limits",
    "LimitsFile",
    "check_limits",
    "default_limits",
    "load_limits",
    "resolve_limits",
]

AXES = ("x", "y", "z")

#: The patient's range of motion by default [default], deg: the arm's joint limits narrowed to
#: what is safe for a paretic arm (sources in :data:`DEFAULT_SOURCES`).
DEFAULT_ROM_DEG: dict[str, tuple[float, float]] = {
    "shrug": (-10.0, 40.0),
    "swing": (-30.0, 90.0),
    "side-lift": (-10.0, 90.0),
    "up-lift": (-30.0, 90.0),
    "elbow": (0.0, 140.0),
    "wrist": (-70.0, 80.0),
    "fingers": (0.0, 90.0),
}
#: Peak joint speed by default, deg/s (every joint).
DEFAULT_MAX_SPEED = 30.0
#: Peak joint acceleration by default, deg/s² (every joint).
DEFAULT_MAX_ACCELERATION = 60.0
#: Peak joint jerk by default, deg/s³ (every joint).
DEFAULT_MAX_JERK = 400.0
#: Degrees every joint keeps from the patient's range of motion, by default.
DEFAULT_ROM_MARGIN_DEG = 5.0
#: The mean path error a stage may have, by default, cm.
DEFAULT_TOLERANCE_CM = 2.0
#: The fingertip's workspace by default, arm frame, m: (lo, hi) per axis x, y, z.
DEFAULT_WORKSPACE_M: dict[str, tuple[float, float]] = {
    "x": (-0.10, 0.80),
    "y": (-1.00, 0.15),
    "z": (-0.85, 0.25),
}

#: Where each default comes from (written into plan.json and docs/plan.md).
DEFAULT_SOURCES: dict[str, str] = {
    "range_of_motion": (
        "the arm's joint limits, narrowed where normal adult ranges are smaller or a paretic "
        "shoulder needs care: flexion (up-lift) and abduction (side-lift) stop at 90°, shoulder "
        "height, because overhead movement of a hemiplegic shoulder (e.g. pulleys) is advised "
        "against (AHA/ASA guideline for adult stroke rehabilitation, Winstein et al., Stroke "
        "2016;47:e98); elbow 0–140°, the lower normal bound of flexion (AMA ≥140°; AAOS 150°, "
        "Norkin & White, Measurement of Joint Motion, App. A); shoulder extension (up-lift < 0) "
        "down to −30°, half of the AAOS normal 60°; shrug, swing, wrist and fingers: the arm's "
        "limits, which lie inside the normal ranges. A therapist should set the patient's own."
    ),
    "max_speed": (
        "30°/s for every joint [our default]: spasticity is a velocity-dependent resistance to "
        "passive stretch (Lance 1980), and in chronic hemiparetic elbows the stretch reflex "
        "grows over 15–150°/s (McPherson et al., Exp Brain Res 2019;237:121); 30°/s sits at "
        "the slow end of that range."
    ),
    "max_acceleration": (
        "60°/s² for every joint [our default]: the peak speed is reached in no less than "
        "0.5 s, a gentle start and stop; no published limit for passive mobilisation was found."
    ),
    "max_jerk": (
        "400°/s³ for every joint [our default]: the peak jerk of a minimum-jerk movement "
        "(Flash & Hogan, J Neurosci 1985;5:1688), the smooth profile of a human reach, that "
        "just reaches the speed and acceleration limits: for a minimum-jerk movement peak "
        "jerk = 3.375 a²/v, and 3.375 × 60²/30 = 405°/s³."
    ),
    "rom_margin": (
        "5° inside the patient's range of motion at every joint [our default]: the range is "
        "a goniometric measurement, and between two testers an upper-limb range must change "
        "by more than 5° to be a real change (Boone et al., Phys Ther 1978;58:1355); the "
        "plan keeps that far from the measured limits."
    ),
    "tolerance": (
        "2 cm mean path error per stage [our default]: the Kinect v2 places the arm's joints "
        "centimetres away from optical motion capture (Wang et al., IEEE ICHI 2015), so a "
        "learned path within 2 cm of its target is as close as the recordings can tell; a "
        "stage further off is marked for review."
    ),
    "workspace": (
        "a box around the arm's reach [our default]: the fingertip stays no more than 10 cm "
        "behind the sternum's frontal plane (x ≥ −0.10 m), no more than 15 cm across the "
        "midline (y ≤ 0.15 m), and below head height (z ≤ 0.25 m above the shoulder); the "
        "other faces lie beyond the arm's reach. A therapist should set the patient's own."
    ),
}

_N = joints.N_JOINTS
_ARM = np.array(joints.LIMITS_DEG, dtype=np.float64)
#: The joints a plan moves (motors 1–4 and the elbow); the wrist and fingers stay at rest.
MOVED = 5
#: The largest limits file read (a real one is a few hundred bytes).
MAX_LIMITS_BYTES = 1 << 20

_FILE = ConfigDict(strict=True, extra="forbid", allow_inf_nan=False, frozen=True)
Positive = Field(gt=0)


def _pair(kind):
    return Annotated[list[kind], Field(min_length=2, max_length=2)]


class _Ordered(BaseModel):
    model_config = _FILE

    @model_validator(mode="after")
    def _lower_first(self):
        for name, v in self:
            if isinstance(v, list) and len(v) == 2 and v[0] > v[1]:
                raise ValueError(f"{name}: lower {v[0]:g} is above upper {v[1]:g}")
        return self


class JointLimitsFile(_Ordered):
    """One joint's keys: ``range`` [lower, upper] deg, ``max_speed``, ``max_acceleration``,
    ``max_jerk``."""

    range: _pair(Angle) | None = None
    max_speed: Annotated[Speed, Positive] | None = None
    max_acceleration: Annotated[Acceleration, Positive] | None = None
    max_jerk: Annotated[Jerk, Positive] | None = None


class WorkspaceFile(_Ordered):
    """The fingertip box: ``x``, ``y``, ``z`` as [lower, upper], m."""

    x: _pair(Length) | None = None
    y: _pair(Length) | None = None
    z: _pair(Length) | None = None


class LimitsFile(BaseModel):
    """A limits file (or the command line's overrides): every key optional."""

    model_config = _FILE

    max_speed: Annotated[Speed, Positive] | None = None
    max_acceleration: Annotated[Acceleration, Positive] | None = None
    max_jerk: Annotated[Jerk, Positive] | None = None
    rom_margin: Annotated[Angle, Field(ge=0)] | None = None
    tolerance: Annotated[Length, Positive] | None = None
    joints: dict[JointName, JointLimitsFile] = {}
    workspace: WorkspaceFile = WorkspaceFile()


_TOP_KEYS = tuple(LimitsFile.model_fields)


def check_limits(values: dict, where: str) -> LimitsFile:
    """``values`` checked by the schema; :class:`LimitsError` of one line otherwise."""
    if not isinstance(values, dict):
        raise LimitsError(f"{where}: the file must hold a table of keys ({', '.join(_TOP_KEYS)})")
    try:
        return LimitsFile.model_validate(values)
    except ValidationError as exc:
        known = _TOP_KEYS
        loc = exc.errors()[0]["loc"]
        if loc and loc[0] == "joints" and len(loc) > 2:
            known = tuple(JointLimitsFile.model_fields)
        elif loc and loc[0] == "workspace":
            known = AXES
        raise LimitsError(message(exc, where, known=known)) from None


@dataclass(frozen=True, eq=False)
class Limits:
    """Per joint (in joint-table order): ``rom_deg`` (7, 2), ``max_speed`` (7,) deg/s,
    ``max_acceleration`` (7,) deg/s², ``max_jerk`` (7,) deg/s³; ``workspace`` (2, 3), the
    fingertip box's lower and upper corner in the arm frame, m; ``rom_margin_deg`` and
    ``tolerance_cm``. ``sources`` says where each number came from. Each value's own bounds
    are the schema's (:class:`LimitsFile`); what is checked here relates values: every range
    inside the arm's limits and wider than twice the margin."""

    rom_deg: np.ndarray
    max_speed: np.ndarray
    max_acceleration: np.ndarray
    max_jerk: np.ndarray
    workspace: np.ndarray
    rom_margin_deg: float = DEFAULT_ROM_MARGIN_DEG
    tolerance_cm: float = DEFAULT_TOLERANCE_CM
    sources: dict = field(default_factory=dict)

    def __post_init__(self):
        for name in ("rom_deg", "max_speed", "max_acceleration", "max_jerk", "workspace"):
            a = np.array(getattr(self, name), dtype=np.float64)
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        m = float(self.rom_margin_deg)
        for i, n in enumerate(joints.JOINT_NAMES):
            lo, hi = self.rom_deg[i]
            alo, ahi = _ARM[i]
            if lo < alo - 1e-9 or hi > ahi + 1e-9:
                raise LimitsError(
                    f"range of motion of {n}: {lo:g}° to {hi:g}° is outside the arm's joint "
                    f"limits {alo:g}° to {ahi:g}°; a patient's range must lie inside them"
                )
            if i < MOVED and hi - lo <= 2 * m:
                raise LimitsError(
                    f"rom_margin {m:g}° is wider than the range of motion of {n} allows "
                    f"({lo:g}° to {hi:g}°: {hi - lo:g}°, under twice the margin); give a "
                    f"smaller rom_margin or a wider range"
                )

    def with_values(self, values: dict, source: str = "command line") -> Limits:
        """A copy with ``values`` (the keys of a limits file) applied, checked as a file is."""
        return resolve_limits((check_limits(values, source), source), base=self)

    @property
    def inner_rom_deg(self) -> np.ndarray:
        """(7, 2) the range of motion of the joints a plan moves (motors 1–4, the elbow)
        narrowed by the margin: where the exports stay. The wrist and fingers, held at rest,
        keep their range."""
        r = self.rom_deg.copy()
        r[:MOVED, 0] += self.rom_margin_deg
        r[:MOVED, 1] -= self.rom_margin_deg
        return r

    def table(self) -> tuple[list[str], list[list[str]]]:
        """A header and one row per joint: range of motion, the arm's limits, peak speed,
        acceleration and jerk (for plan.md and plan.html)."""
        header = ["joint", "range of motion (°)", "arm's limits (°)", "peak speed (°/s)",
                  "peak acceleration (°/s²)", "peak jerk (°/s³)"]  # fmt: skip
        rows = [
            [n, f"{self.rom_deg[i][0]:g} to {self.rom_deg[i][1]:g}",
             f"{_ARM[i][0]:g} to {_ARM[i][1]:g}", f"{self.max_speed[i]:g}",
             f"{self.max_acceleration[i]:g}", f"{self.max_jerk[i]:g}"]
            for i, n in enumerate(joints.JOINT_NAMES)
        ]  # fmt: skip
        return header, rows

    def workspace_text(self) -> str:
        """``x lo to hi m, y …, z …``."""
        w = self.workspace
        return ", ".join(f"{ax} {w[0, k]:g} to {w[1, k]:g} m" for k, ax in enumerate(AXES))

    def to_dict(self) -> dict:
        """JSON-ready: per joint its range, the arm's limits, speed, acceleration and jerk."""
        return {
            "units": {
                "range": "deg",
                "max_speed": "deg/s",
                "max_acceleration": "deg/s^2",
                "max_jerk": "deg/s^3",
                "rom_margin": "deg",
                "tolerance": "cm, mean path error of a stage",
                "workspace": "m, arm frame (x forward, y left, z up)",
            },
            "joints": {
                n: {
                    "range": self.rom_deg[i].tolist(),
                    "arm_limits": _ARM[i].tolist(),
                    "max_speed": float(self.max_speed[i]),
                    "max_acceleration": float(self.max_acceleration[i]),
                    "max_jerk": float(self.max_jerk[i]),
                }
                for i, n in enumerate(joints.JOINT_NAMES)
            },
            "rom_margin": float(self.rom_margin_deg),
            "tolerance": float(self.tolerance_cm),
            "workspace": {ax: self.workspace[:, k].tolist() for k, ax in enumerate(AXES)},
            "sources": dict(self.sources),
        }


def default_limits() -> Limits:
    """The documented, conservative defaults (:data:`DEFAULT_SOURCES`)."""
    return Limits(
        rom_deg=[DEFAULT_ROM_DEG[n] for n in joints.JOINT_NAMES],
        max_speed=np.full(_N, DEFAULT_MAX_SPEED),
        max_acceleration=np.full(_N, DEFAULT_MAX_ACCELERATION),
        max_jerk=np.full(_N, DEFAULT_MAX_JERK),
        workspace=np.array([DEFAULT_WORKSPACE_M[a] for a in AXES]).T,
        rom_margin_deg=DEFAULT_ROM_MARGIN_DEG,
        tolerance_cm=DEFAULT_TOLERANCE_CM,
        sources={k: f"default: {v}" for k, v in DEFAULT_SOURCES.items()},
    )


def _read(path: Path) -> dict:
    suffix = path.suffix.lower()
    try:
        check_input_file(path, max_bytes=MAX_LIMITS_BYTES, raise_with="give a smaller one")
        text = path.read_text(encoding="utf-8")
    except ValueError as exc:  # missing, not a regular file, too large, or not UTF-8
        raise LimitsError(f"--limits {path}: cannot read it ({exc})") from None
    except OSError as exc:
        raise LimitsError(f"--limits {path}: cannot read it ({exc.strerror or exc})") from None
    try:
        if suffix == ".toml":
            data = tomllib.loads(text)
        elif suffix in (".yaml", ".yml"):
            data = yaml.safe_load(text)
        elif suffix == ".json":
            data = json.loads(text)
        else:
            raise LimitsError(f"--limits {path}: give a .toml, .yaml/.yml or .json file")
    except (tomllib.TOMLDecodeError, yaml.YAMLError, json.JSONDecodeError) as exc:
        first = str(exc).splitlines()[0]
        raise LimitsError(f"--limits {path}: not valid {suffix[1:].upper()}: {first}") from None
    return {} if data is None else data


def load_limits(path) -> LimitsFile:
    """The limits file ``path`` (TOML, YAML or JSON), checked."""
    path = Path(path)
    return check_limits(_read(path), path.name)


def _apply(lim: dict, given: LimitsFile, source: str) -> None:
    src = lim["sources"]
    for key in ("max_speed", "max_acceleration", "max_jerk"):
        v = getattr(given, key)
        if v is not None:
            lim[key][:] = v
            src[key] = source
    if given.rom_margin is not None:
        lim["rom_margin_deg"] = given.rom_margin
        src["rom_margin"] = source
    if given.tolerance is not None:
        lim["tolerance_cm"] = 100 * given.tolerance
        src["tolerance"] = source
    for name, spec in given.joints.items():
        i = joints.JOINT_NAMES.index(name)
        if spec.range is not None:
            lim["rom_deg"][i] = spec.range
            src[f"range_of_motion.{name}"] = source
        for key in ("max_speed", "max_acceleration", "max_jerk"):
            v = getattr(spec, key)
            if v is not None:
                lim[key][i] = v
                src[f"{key}.{name}"] = source
    for k, ax in enumerate(AXES):
        pair = getattr(given.workspace, ax)
        if pair is not None:
            lim["workspace"][:, k] = pair
            src["workspace"] = source


def resolve_limits(*layers: tuple[LimitsFile, str], base: Limits | None = None) -> Limits:
    """``base`` (the defaults) with each ``(values, source)`` layer applied in turn: a limits
    file, then the command line."""
    b = base if base is not None else default_limits()
    lim = {
        "rom_deg": b.rom_deg.copy(),
        "max_speed": b.max_speed.copy(),
        "max_acceleration": b.max_acceleration.copy(),
        "max_jerk": b.max_jerk.copy(),
        "workspace": b.workspace.copy(),
        "rom_margin_deg": b.rom_margin_deg,
        "tolerance_cm": b.tolerance_cm,
        "sources": dict(b.sources),
    }
    where = "the limits"
    for given, source in layers:
        _apply(lim, given, source)
        where = source
    if np.any(lim["workspace"][0] >= lim["workspace"][1]):
        raise LimitsError(f"{where}: workspace: each axis needs lower < upper")
    try:
        return Limits(**lim)
    except LimitsError as exc:
        raise LimitsError(f"{where}: {exc}") from None
