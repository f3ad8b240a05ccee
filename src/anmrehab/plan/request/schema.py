"""How a plan's settings are checked: a frozen pydantic dataclass per settings object, and
pydantic's refusal as one line naming the option or the key and what to give instead.

Fields carry their bounds in their types (``Annotated[int, Field(ge=1)]``, ``Literal[...]``);
``Field(title=...)`` names a field as users type it (``--stages``). Cross-field rules go in a
class's ``__post_init__`` and raise ``ValueError``, which becomes the same one line. Nothing
is coerced: ``1.5`` is not a number of stages, NaN is no limit.
"""

from __future__ import annotations

import dataclasses
import difflib

import pydantic
from pydantic import ConfigDict, ValidationError

from anmrehab.errors import OptionError

__all__ = ["STRICT", "build", "message", "settings"]

#: No unknown keys, no coercion but int → float, finite numbers only; values are frozen.
STRICT = ConfigDict(strict=True, extra="forbid", allow_inf_nan=False, arbitrary_types_allowed=True)


def settings(cls):
    """A frozen, validated pydantic dataclass of ``cls``."""
    return pydantic.dataclasses.dataclass(frozen=True, config=STRICT)(cls)


def _name(cls, loc: tuple) -> str:
    """How users know the field at ``loc``: its title (an option) or its dotted path."""
    if loc and dataclasses.is_dataclass(cls):
        fields = {f.name: f for f in dataclasses.fields(cls)}
        f = fields.get(str(loc[0]))
        info = getattr(f, "default", None) if f is not None else None
        title = getattr(info, "title", None)
        if title:
            name = ".".join([title, *map(str, loc[1:])])
            about = getattr(info, "description", None)
            return f"{name} ({about})" if about else name
    return ".".join(str(x) for x in loc)


_TYPES = {
    "greater_than_equal": "must be ≥ {ge}",
    "greater_than": "must be > {gt}",
    "less_than_equal": "must be ≤ {le}",
    "less_than": "must be < {lt}",
    "int_type": "must be a whole number",
    "float_type": "must be a number",
    "finite_number": "must be a finite number",
    "bool_type": "must be true or false",
    "string_type": "must be text",
    "too_short": "give [lower, upper] (or at least {min_length} item(s))",
    "too_long": "give [lower, upper] (or at most {max_length} item(s))",
    "list_type": "give a list such as [lower, upper]",
}


def message(exc: ValidationError, where: str = "", cls=None, known=()) -> str:
    """The first error of ``exc`` as one line: ``where: name: what is wrong, got value``."""
    err = exc.errors(include_url=False)[0]
    err["loc"] = tuple(x for x in err["loc"] if x != "[key]")
    loc = err["loc"]
    name = _name(cls, tuple(err["loc"])) if cls is not None else ".".join(map(str, loc))
    kind, ctx, got = err["type"], err.get("ctx", {}), err.get("input")
    if kind == "extra_forbidden":
        key = str(err["loc"][-1])
        close = difflib.get_close_matches(key, list(known), n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        keys = f" (keys: {', '.join(known)})" if known else ""
        text = f"unknown key {key!r}{hint}{keys}"
        name = ".".join(map(str, err["loc"][:-1]))
    elif kind == "value_error":
        text = str(ctx.get("error", err["msg"]))
    elif kind == "literal_error":
        text = f"{got!r} is not one of {ctx.get('expected', '')}"
    elif kind in _TYPES:
        text = _TYPES[kind].format(**ctx) + f", got {got!r}"
    else:
        text = f"{err['msg']}, got {got!r}"
    head = ": ".join(p for p in (where, name) if p)
    return f"{head}: {text}" if head else text


def build(cls, values: dict, *, where: str = "", error=OptionError, known=()):
    """``cls(**values)``, or ``error`` with pydantic's refusal as one line."""
    try:
        return cls(**values)
    except ValidationError as exc:
        raise error(message(exc, where, cls, known)) from None
