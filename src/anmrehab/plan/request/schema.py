"""How a plan's settings are checked: the project's one schema (:mod:`anmrehab.schema.base`).

A settings class is a validated frozen dataclass (:func:`settings`, that is
:func:`~anmrehab.schema.base.validated`): its fields carry their bounds in their types
(``Count[1, 100]``, ``Literal[...]``) and a field's ``title`` names it as users type it
(``--stages``), so that a refusal is one line such as ``--stages must be in [1, 100], got 0``.
Cross-field rules go in the class's ``__post_init__``. Nothing is coerced: ``1.5`` is not a
number of stages, NaN is no limit. :func:`message` words a pydantic refusal of the limits
file's models the same way.
"""

from __future__ import annotations

import typing

from pydantic import BaseModel, ValidationError

from anmrehab.errors import OptionError
from anmrehab.schema import base

__all__ = ["UNITS", "build", "message", "settings"]

#: The unit a limits key's number is in (said after its bounds).
UNITS = {
    "max_speed": "deg/s",
    "max_acceleration": "deg/s^2",
    "max_jerk": "deg/s^3",
    "rom_margin": "deg",
    "range": "deg",
    "tolerance": "m",
    "x": "m",
    "y": "m",
    "z": "m",
}

#: A frozen dataclass checked by pydantic in strict mode.
settings = base.validated


def message(exc: ValidationError, where: str = "", model=None, known=()) -> str:
    """The first error of ``exc`` (a limits model's) as one line: ``where: key must be …``;
    an unknown key is matched against ``known``."""
    annotations = {}
    if isinstance(model, type) and issubclass(model, BaseModel):
        hints = typing.get_type_hints(model, include_extras=True)
        annotations = {n: hints[n] for n in model.model_fields}
    err = exc.errors(include_url=False)[0]
    if err["type"] == "extra_forbidden":
        loc = [x for x in err["loc"] if x != "[key]"]
        key, inside = str(loc[-1]), ".".join(map(str, loc[:-1]))
        hint = base.near_miss(err, None, known)
        keys = f" (keys: {', '.join(known)})" if known else ""
        head = ": ".join(p for p in (where, inside) if p)
        return f"{head}: unknown key {key!r}{hint}{keys}" if head else f"unknown key {key!r}"
    text = base.message(exc, "", annotations, names=known)
    keys = [x for x in err["loc"] if isinstance(x, str)]
    unit = UNITS.get(keys[-1]) if keys else None
    if unit and err["type"] in ("greater_than_equal", "less_than_equal", "greater_than",
                                "less_than"):  # fmt: skip
        text = text.replace(", got ", f" {unit}, got ", 1)
    return f"{where}: {text}" if where else text


def build(cls, values: dict, *, where: str = "", error=OptionError, known=()):
    """``cls(**values)``, or ``error`` with the refusal as one line (``where`` before it)."""
    try:
        return cls(**values)
    except OptionError as exc:
        raise error(f"{where}: {exc}" if where else str(exc)) from None
