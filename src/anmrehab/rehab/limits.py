"""Safety limits for what a plan asks the robot to do to a patient's arm (docs/plan.md).

A :class:`Limits` holds, per joint of the arm's joint table (:mod:`anmrehab.arm.joints`):

- the patient's **range of motion** (ROM), in degrees, which must lie inside the arm's own
  joint limits (a therapist sets the patient's; the defaults are below);
- the **peak joint speed** (°/s) and **peak joint acceleration** (°/s²);

and the **fingertip workspace**: a box in the arm's frame (x forward, y left, z up, m; origin
at the sternum, :mod:`anmrehab.arm.joints`).

Every default is conservative and has a stated source (:data:`DEFAULT_SOURCES`); the plan
records the limits it used and where each number came from. :func:`load_limits` reads a TOML,
YAML or JSON file; :meth:`Limits.replace` applies command-line overrides. Any mistake in a file
(an unknown key, a wrong unit, a negative speed, a range outside the arm's limits) raises
:class:`LimitsError` naming the file, the key and what to write instead.

A file, every key optional (numbers are in the units shown; a string may carry its own unit,
``"0.5 rad/s"``, ``"12 cm"``)::

    max_speed = 30            # deg/s, every joint
    max_acceleration = 60     # deg/s^2, every joint

    [joints.elbow]
    range = [10, 120]         # deg, the patient's range of motion
    max_speed = "20 deg/s"

    [workspace]               # fingertip box, arm frame, m
    x = [0.0, 0.7]
    z = ["-80 cm", "10 cm"]
"""

from __future__ import annotations

import difflib
import json
import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from anmrehab.arm import joints
from anmrehab.data.reading import check_input_file
from anmrehab.errors import OptionError

__all__ = [
    "AXES",
    "DEFAULT_SOURCES",
    "Limits",
    "LimitsError",
    "default_limits",
    "load_limits",
    "parse_quantity",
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
    "workspace": (
        "a box around the arm's reach [our default]: the fingertip stays no more than 10 cm "
        "behind the sternum's frontal plane (x ≥ −0.10 m), no more than 15 cm across the "
        "midline (y ≤ 0.15 m), and below head height (z ≤ 0.25 m above the shoulder); the "
        "other faces lie beyond the arm's reach. A therapist should set the patient's own."
    ),
}

_N = joints.N_JOINTS
_ARM = np.array(joints.LIMITS_DEG, dtype=np.float64)

# ---------------------------------------------------------------------------- units
#: unit -> (kind, factor to the canonical unit: deg, deg/s, deg/s², m)
_UNITS: dict[str, tuple[str, float]] = {
    "deg": ("angle", 1.0),
    "°": ("angle", 1.0),
    "rad": ("angle", 180.0 / math.pi),
    "deg/s": ("speed", 1.0),
    "°/s": ("speed", 1.0),
    "rad/s": ("speed", 180.0 / math.pi),
    "deg/s^2": ("acceleration", 1.0),
    "deg/s2": ("acceleration", 1.0),
    "deg/s²": ("acceleration", 1.0),
    "°/s²": ("acceleration", 1.0),
    "°/s^2": ("acceleration", 1.0),
    "rad/s^2": ("acceleration", 180.0 / math.pi),
    "rad/s2": ("acceleration", 180.0 / math.pi),
    "rad/s²": ("acceleration", 180.0 / math.pi),
    "m": ("length", 1.0),
    "cm": ("length", 0.01),
    "mm": ("length", 0.001),
}
_CANONICAL = {"angle": "deg", "speed": "deg/s", "acceleration": "deg/s^2", "length": "m"}
_WORDS = {
    "angle": "an angle",
    "speed": "a joint speed",
    "acceleration": "a joint acceleration",
    "length": "a length",
}
_NUMBER = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(\S*)\s*$")


class LimitsError(OptionError):
    """A limits file or option is wrong; the message names the key and the fix."""


def parse_quantity(value, kind: str, where: str) -> float:
    """``value`` (a number in the canonical unit of ``kind``, or a string ``"<number> <unit>"``)
    in the canonical unit: deg, deg/s, deg/s² or m."""
    if isinstance(value, bool):
        raise LimitsError(f"{where}: {value!r} is not a number")
    if isinstance(value, int | float):
        v = float(value)
    elif isinstance(value, str):
        m = _NUMBER.match(value)
        if not m:
            raise LimitsError(
                f"{where}: {value!r} is not a number with a unit, e.g. '30 {_CANONICAL[kind]}'"
            )
        v, unit = float(m.group(1)), m.group(2)
        if unit:
            if unit not in _UNITS:
                ok = ", ".join(u for u, (k, _) in _UNITS.items() if k == kind)
                raise LimitsError(f"{where}: unknown unit {unit!r} in {value!r}; use one of {ok}")
            got, factor = _UNITS[unit]
            if got != kind:
                ok = ", ".join(u for u, (k, _) in _UNITS.items() if k == kind and "°" not in u)
                raise LimitsError(
                    f"{where}: {value!r} is {_WORDS[got]}, not {_WORDS[kind]}; give it in {ok}"
                )
            v *= factor
    else:
        raise LimitsError(f"{where}: {value!r} is not a number")
    if not math.isfinite(v):
        raise LimitsError(f"{where}: {value!r} is not finite")
    return v


def _pair(value, kind: str, where: str) -> tuple[float, float]:
    if not isinstance(value, list | tuple) or len(value) != 2:
        raise LimitsError(f"{where}: give [lower, upper], got {value!r}")
    lo, hi = (parse_quantity(v, kind, where) for v in value)
    if lo > hi:
        raise LimitsError(f"{where}: lower {lo:g} is above upper {hi:g}")
    return lo, hi


def _unknown(key: str, known, where: str) -> LimitsError:
    close = difflib.get_close_matches(str(key), list(known), n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    return LimitsError(f"{where}: unknown key {key!r}{hint} (keys: {', '.join(known)})")


def _joint(name: str, where: str) -> int:
    key = str(name).replace("_", "-")
    if key in joints.JOINT_NAMES:
        return joints.JOINT_NAMES.index(key)
    close = difflib.get_close_matches(key, joints.JOINT_NAMES, n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    raise LimitsError(
        f"{where}: unknown joint {name!r}{hint} (joints: {', '.join(joints.JOINT_NAMES)})"
    )


def _positive(v: float, where: str, unit: str) -> float:
    if v <= 0:
        raise LimitsError(f"{where}: must be a speed or acceleration > 0 {unit}, got {v:g}")
    return v


# ---------------------------------------------------------------------------- the limits
@dataclass(frozen=True, eq=False)
class Limits:
    """Per joint (in joint-table order): ``rom_deg`` (7, 2), ``max_speed`` (7,) deg/s,
    ``max_acceleration`` (7,) deg/s²; ``workspace`` (2, 3), the fingertip box's lower and upper
    corner in the arm frame, m. ``sources`` says where each number came from."""

    rom_deg: np.ndarray
    max_speed: np.ndarray
    max_acceleration: np.ndarray
    workspace: np.ndarray
    sources: dict = field(default_factory=dict)

    def __post_init__(self):
        for name, shape in (
            ("rom_deg", (_N, 2)),
            ("max_speed", (_N,)),
            ("max_acceleration", (_N,)),
            ("workspace", (2, 3)),
        ):
            a = np.array(getattr(self, name), dtype=np.float64)
            if a.shape != shape or not np.all(np.isfinite(a)):
                raise LimitsError(f"Limits.{name} must be a finite array of shape {shape}")
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        for i, n in enumerate(joints.JOINT_NAMES):
            lo, hi = self.rom_deg[i]
            alo, ahi = _ARM[i]
            if lo > hi:
                raise LimitsError(f"range of motion of {n}: lower {lo:g}° is above upper {hi:g}°")
            if lo < alo - 1e-9 or hi > ahi + 1e-9:
                raise LimitsError(
                    f"range of motion of {n}: {lo:g}° to {hi:g}° is outside the arm's joint "
                    f"limits {alo:g}° to {ahi:g}°; a patient's range must lie inside them"
                )
            _positive(float(self.max_speed[i]), f"max_speed of {n}", "deg/s")
            _positive(float(self.max_acceleration[i]), f"max_acceleration of {n}", "deg/s^2")
        if np.any(self.workspace[0] >= self.workspace[1]):
            raise LimitsError("workspace: each axis needs lower < upper")

    def replace(
        self,
        *,
        rom: dict[str, tuple[float, float]] | None = None,
        max_speed: float | None = None,
        max_acceleration: float | None = None,
        workspace: np.ndarray | None = None,
        source: str = "command line",
    ) -> Limits:
        """A copy with the given overrides (``rom`` by joint name, speeds for every joint)."""
        r, v, a = self.rom_deg.copy(), self.max_speed.copy(), self.max_acceleration.copy()
        w = self.workspace.copy()
        src = dict(self.sources)
        for name, pair in (rom or {}).items():
            i = _joint(name, f"--rom {name}")
            r[i] = pair
            src[f"range_of_motion.{joints.JOINT_NAMES[i]}"] = source
        if max_speed is not None:
            v[:] = _positive(float(max_speed), "--max-speed", "deg/s")
            src["max_speed"] = source
        if max_acceleration is not None:
            a[:] = _positive(float(max_acceleration), "--max-acceleration", "deg/s^2")
            src["max_acceleration"] = source
        if workspace is not None:
            w = np.asarray(workspace, dtype=np.float64).reshape(2, 3)
            src["workspace"] = source
        return Limits(r, v, a, w, src)

    def table(self) -> tuple[list[str], list[list[str]]]:
        """A header and one row per joint: range of motion, the arm's limits, peak speed and
        acceleration (for plan.md and plan.html)."""
        header = ["joint", "range of motion (°)", "arm's limits (°)", "peak speed (°/s)",
                  "peak acceleration (°/s²)"]  # fmt: skip
        rows = [
            [n, f"{self.rom_deg[i][0]:g} to {self.rom_deg[i][1]:g}",
             f"{_ARM[i][0]:g} to {_ARM[i][1]:g}", f"{self.max_speed[i]:g}",
             f"{self.max_acceleration[i]:g}"]
            for i, n in enumerate(joints.JOINT_NAMES)
        ]  # fmt: skip
        return header, rows

    def workspace_text(self) -> str:
        """``x lo to hi m, y …, z …``."""
        w = self.workspace
        return ", ".join(f"{ax} {w[0, k]:g} to {w[1, k]:g} m" for k, ax in enumerate(AXES))

    def to_dict(self) -> dict:
        """JSON-ready: per joint its range, the arm's limits, speed and acceleration."""
        return {
            "units": {
                "range": "deg",
                "max_speed": "deg/s",
                "max_acceleration": "deg/s^2",
                "workspace": "m, arm frame (x forward, y left, z up)",
            },
            "joints": {
                n: {
                    "range": self.rom_deg[i].tolist(),
                    "arm_limits": _ARM[i].tolist(),
                    "max_speed": float(self.max_speed[i]),
                    "max_acceleration": float(self.max_acceleration[i]),
                }
                for i, n in enumerate(joints.JOINT_NAMES)
            },
            "workspace": {ax: self.workspace[:, k].tolist() for k, ax in enumerate(AXES)},
            "sources": dict(self.sources),
        }


def default_limits() -> Limits:
    """The documented, conservative defaults (:data:`DEFAULT_SOURCES`)."""
    return Limits(
        rom_deg=[DEFAULT_ROM_DEG[n] for n in joints.JOINT_NAMES],
        max_speed=np.full(_N, DEFAULT_MAX_SPEED),
        max_acceleration=np.full(_N, DEFAULT_MAX_ACCELERATION),
        workspace=np.array([DEFAULT_WORKSPACE_M[a] for a in AXES]).T,
        sources={k: f"default: {v}" for k, v in DEFAULT_SOURCES.items()},
    )


_TOP = ("max_speed", "max_acceleration", "joints", "workspace")
_PER_JOINT = ("range", "max_speed", "max_acceleration")


#: The largest limits file read (a real one is a few hundred bytes).
MAX_LIMITS_BYTES = 1 << 20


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
    if data is None:
        data = {}
    if not isinstance(data, dict):
        keys = ", ".join(_TOP)
        raise LimitsError(f"--limits {path}: the file must hold a table of keys ({keys})")
    return data


def load_limits(path, base: Limits | None = None) -> Limits:
    """The limits in the TOML, YAML or JSON file ``path``, on top of ``base`` (the defaults).

    Top-level ``max_speed`` and ``max_acceleration`` apply to every joint; ``joints.<name>``
    sets one joint's ``range``, ``max_speed``, ``max_acceleration``; ``workspace`` sets ``x``,
    ``y``, ``z`` as ``[lower, upper]``. Keys left out keep ``base``'s values.
    """
    path = Path(path)
    data = _read(path)
    lim = base if base is not None else default_limits()
    r, v, a = lim.rom_deg.copy(), lim.max_speed.copy(), lim.max_acceleration.copy()
    w = lim.workspace.copy()
    src = dict(lim.sources)
    here = f"{path.name}"
    for key in data:
        if key not in _TOP:
            raise _unknown(key, _TOP, here)
    if "max_speed" in data:
        v[:] = _positive(
            parse_quantity(data["max_speed"], "speed", f"{here}: max_speed"),
            f"{here}: max_speed",
            "deg/s",
        )
        src["max_speed"] = str(path)
    if "max_acceleration" in data:
        q = parse_quantity(data["max_acceleration"], "acceleration", f"{here}: max_acceleration")
        a[:] = _positive(q, f"{here}: max_acceleration", "deg/s^2")
        src["max_acceleration"] = str(path)
    js = data.get("joints", {})
    if not isinstance(js, dict):
        raise LimitsError(f"{here}: joints must be a table of joint names")
    for name, spec in js.items():
        i = _joint(name, f"{here}: joints")
        n = joints.JOINT_NAMES[i]
        where = f"{here}: joints.{name}"
        if not isinstance(spec, dict):
            raise LimitsError(f"{where}: must be a table with keys {', '.join(_PER_JOINT)}")
        for key in spec:
            if key not in _PER_JOINT:
                raise _unknown(key, _PER_JOINT, where)
        if "range" in spec:
            r[i] = _pair(spec["range"], "angle", f"{where}.range")
            src[f"range_of_motion.{n}"] = str(path)
        if "max_speed" in spec:
            q = parse_quantity(spec["max_speed"], "speed", f"{where}.max_speed")
            v[i] = _positive(q, f"{where}.max_speed", "deg/s")
            src[f"max_speed.{n}"] = str(path)
        if "max_acceleration" in spec:
            key = f"{where}.max_acceleration"
            q = parse_quantity(spec["max_acceleration"], "acceleration", key)
            a[i] = _positive(q, f"{where}.max_acceleration", "deg/s^2")
            src[f"max_acceleration.{n}"] = str(path)
    ws = data.get("workspace", {})
    if not isinstance(ws, dict):
        raise LimitsError(f"{here}: workspace must be a table with keys x, y, z")
    for key, pair in ws.items():
        if key not in AXES:
            raise _unknown(key, AXES, f"{here}: workspace")
        k = AXES.index(key)
        w[0, k], w[1, k] = _pair(pair, "length", f"{here}: workspace.{key}")
        src["workspace"] = str(path)
    try:
        return Limits(r, v, a, w, src)
    except LimitsError as exc:
        raise LimitsError(f"{here}: {exc}") from None
