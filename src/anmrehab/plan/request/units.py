"""Numbers with units in a limits file or an option, read by ``pint`` (docs/plan.md).

A value is a number in the canonical unit of its kind (deg, deg/s, deg/s², deg/s³ or m) or a
string carrying its own unit (``"0.5 rad/s"``, ``"12 cm"``, ``"400 deg/s^3"``); pint converts
it and refuses a unit of another kind (``'30 deg' is an angle, not a joint speed``). An angle
must name an angular unit (deg, °, rad): pint counts angles as pure numbers, so ``"30 Hz"``
would otherwise pass for a speed. The types below are what the limits schema
(:mod:`.limits`) declares its fields with.
"""

from __future__ import annotations

import difflib
import math
from typing import Annotated

import pint
from pydantic import BeforeValidator

from anmrehab.arm import joints
from anmrehab.errors import OptionError

__all__ = [
    "Acceleration",
    "Angle",
    "Jerk",
    "JointName",
    "Length",
    "LimitsError",
    "Speed",
    "parse_quantity",
]

UNITS = pint.UnitRegistry()

#: kind -> (canonical unit, its dimensionality, whether an angular unit must be named, words)
_KINDS = {
    "angle": ("deg", "", True, "an angle"),
    "speed": ("deg/s", "1 / [time]", True, "a joint speed"),
    "acceleration": ("deg/s^2", "1 / [time] ** 2", True, "a joint acceleration"),
    "jerk": ("deg/s^3", "1 / [time] ** 3", True, "a joint jerk"),
    "length": ("m", "[length]", False, "a length"),
}
_EXAMPLES = {
    "angle": "deg, rad",
    "speed": "deg/s, rad/s",
    "acceleration": "deg/s^2, rad/s^2",
    "jerk": "deg/s^3, rad/s^3",
    "length": "m, cm, mm",
}


class LimitsError(OptionError):
    """A limits file or option is wrong; the message names the key and the fix."""


def _kind_of(q: pint.Quantity) -> str | None:
    dim = str(q.dimensionality)
    angular = any(u in str(q.units) for u in ("degree", "radian"))
    for kind, (_, d, needs_angle, _) in _KINDS.items():
        if (dim == d or (d == "" and dim == "dimensionless")) and angular == needs_angle:
            return kind
    return None


def parse_quantity(value, kind: str) -> float:
    """``value`` (a number in the canonical unit of ``kind``, or ``"<number> <unit>"``) in
    the canonical unit; ``ValueError`` with the fix otherwise."""
    unit, _, _, words = _KINDS[kind]
    if isinstance(value, bool) or not isinstance(value, int | float | str):
        raise ValueError(f"{value!r} is not a number")
    if isinstance(value, str):
        text = value.strip().replace("°", " deg ")
        try:
            q = UNITS.Quantity(text)
        except (pint.errors.PintError, ValueError, TypeError, AttributeError):
            raise ValueError(f"{value!r} is not a number with a unit, e.g. '30 {unit}'") from None
        if not isinstance(q, pint.Quantity):
            q = UNITS.Quantity(float(q), unit)
        elif q.dimensionless and not any(u in str(q.units) for u in ("degree", "radian")):
            q = UNITS.Quantity(q.magnitude, unit)  # a bare number in a string
        got = _kind_of(q)
        if got != kind:
            what = _KINDS[got][3] if got else f"in {q.units:~}"
            raise ValueError(f"{value!r} is {what}, not {words}; give it in {_EXAMPLES[kind]}")
        v = float(q.to(unit).magnitude)
    else:
        v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{value!r} is not finite")
    return v


def _quantity(kind: str):
    return Annotated[float, BeforeValidator(lambda v: parse_quantity(v, kind))]


def _joint(name) -> str:
    key = str(name).replace("_", "-")
    if key in joints.JOINT_NAMES:
        return key
    close = difflib.get_close_matches(key, joints.JOINT_NAMES, n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    raise ValueError(f"unknown joint {name!r}{hint} (joints: {', '.join(joints.JOINT_NAMES)})")


Angle = _quantity("angle")
Speed = _quantity("speed")
Acceleration = _quantity("acceleration")
Jerk = _quantity("jerk")
Length = _quantity("length")
#: A joint of the joint table (``_`` may stand for ``-``).
JointName = Annotated[str, BeforeValidator(_joint)]
