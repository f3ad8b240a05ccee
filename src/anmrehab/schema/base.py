"""The validated frozen dataclass, the bound types its fields are declared with, and the
one-line messages of a refusal.

A settings class is declared once, its bounds beside each field::

    @validated
    class Settings:
        grid: Count[2, 32] = 8           # a whole number in [2, 32]
        p_map: Real[0, 1] = 0.2          # a finite number in [0, 1] (Above, Under: open ends)
        decode: Literal["a", "b"] = "a"  # one of these
        delays: tuple[Count[1, 64], Count[1, 64]] = (2, 1)

:func:`validated` makes the class a frozen dataclass whose every instance is checked by
pydantic in strict mode when it is made (``dataclasses.replace`` included): nothing is
rounded or coerced (``1.9`` is not a whole number, ``"maybe"`` not a boolean, NaN and
infinity are not numbers), and a refusal is an :class:`~anmrehab.errors.OptionError` of one
line, ``Settings.grid must be in [2, 32], got 100000``. Cross-field rules go in the class's
own ``__post_init__``, which runs after the fields are checked. Lists given for tuples become
tuples and NumPy scalars Python ones (neither changes a value).

This module is a ground helper: it imports the standard library, numpy, pydantic and
:mod:`anmrehab.errors` only, so that :mod:`anmrehab.anm` may use it.
"""

from __future__ import annotations

import dataclasses
import difflib
import json
import types
import typing
from typing import Annotated, Any, Literal, Union

import annotated_types as at
import numpy as np
from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    InstanceOf,
    TypeAdapter,
    ValidationError,
    create_model,
)

from anmrehab.errors import OptionError

__all__ = [
    "STRICT",
    "Above",
    "Count",
    "Real",
    "Text",
    "Under",
    "adapter",
    "allowed",
    "bounds_of",
    "check_value",
    "choices_of",
    "describe_error",
    "field_types",
    "is_validated",
    "message",
    "near_miss",
    "option",
    "optional",
    "show",
    "unwrap",
    "validated",
]

#: pydantic's settings for every value: strict types, no unknown fields, finite numbers only.
STRICT = ConfigDict(strict=True, extra="forbid", allow_inf_nan=False)


def _python_scalar(v):
    """A NumPy scalar as the Python one of the same value (np.int64(3) → 3)."""
    return v.item() if isinstance(v, np.generic) else v


_SCALAR = BeforeValidator(_python_scalar)


class Count:
    """``Count[lo, hi]``: a whole number in ``[lo, hi]`` (a bool or ``2.0`` is refused)."""

    def __class_getitem__(cls, bounds):
        lo, hi = bounds
        return Annotated[int, _SCALAR, Field(ge=lo, le=hi)]


def _real(lo, hi, ends: str):
    kw = {}
    if lo is not None:
        kw["gt" if ends[0] == "(" else "ge"] = lo
    if hi is not None:
        kw["lt" if ends[1] == ")" else "le"] = hi
    return Annotated[float, _SCALAR, Field(**kw)]


class Real:
    """``Real[lo, hi]``: a finite number in ``[lo, hi]`` (None: no bound on that side). A whole
    number is taken as the same number."""

    def __class_getitem__(cls, bounds):
        return _real(*bounds, "[]")


class Above:
    """``Above[lo, hi]``: a finite number in ``(lo, hi]``."""

    def __class_getitem__(cls, bounds):
        return _real(*bounds, "(]")


class Under:
    """``Under[lo, hi]``: a finite number in ``[lo, hi)``."""

    def __class_getitem__(cls, bounds):
        return _real(*bounds, "[)")


class Text:
    """``Text[n]``: a string of at most ``n`` characters."""

    def __class_getitem__(cls, n):
        return Annotated[str, Field(max_length=n)]


# ----------------------------------------------------------------------------- the dataclass
def is_validated(cls) -> bool:
    """Whether ``cls`` is a class made by :func:`validated`."""
    return isinstance(cls, type) and "__schema_label__" in cls.__dict__


def field_types(cls) -> dict[str, Any]:
    """``{field: annotation}`` of a dataclass, with its ``Annotated`` bounds."""
    hints = typing.get_type_hints(cls, include_extras=True)
    return {f.name: hints[f.name] for f in dataclasses.fields(cls) if f.init}


def _model(cls):
    """The pydantic model checking ``cls``'s fields (built on first use, then kept)."""
    model = cls.__dict__.get("__schema_model__")
    if model is None:
        fields = {}
        for name, tp in field_types(cls).items():
            if is_validated(tp):  # a nested settings object, itself checked when made
                tp = InstanceOf[tp]
            fields[name] = (tp, ...)
        model = create_model(f"{cls.__name__}Schema", __config__=STRICT, **fields)
        cls.__schema_model__ = model
    return model


def _plain(v):
    if isinstance(v, list):
        return tuple(v)
    return _python_scalar(v)


def _check_fields(self) -> None:
    cls = type(self)
    values = {f.name: _plain(getattr(self, f.name)) for f in dataclasses.fields(self) if f.init}
    try:
        checked = _model(cls).model_validate(values)
    except ValidationError as exc:
        titles = {f.name: f.metadata.get("title") for f in dataclasses.fields(cls)}
        raise OptionError(
            message(exc, cls.__schema_label__, field_types(cls), titles=titles)
        ) from None
    for name in values:
        object.__setattr__(self, name, getattr(checked, name))


def validated(cls=None, *, label: str | None = None, eq: bool = True):
    """Class decorator: a frozen dataclass checked by its annotations (module docstring).

    ``label`` names the class in messages (default: its name, e.g. ``ANMParams``).
    """

    def wrap(cls):
        rule = cls.__dict__.get("__post_init__")

        def __post_init__(self):
            _check_fields(self)
            if rule is not None:
                rule(self)

        cls.__post_init__ = __post_init__
        cls = dataclasses.dataclass(frozen=True, eq=eq)(cls)
        cls.__schema_label__ = label or cls.__name__
        return cls

    return wrap if cls is None else wrap(cls)


def option(default=dataclasses.MISSING, doc: str = "", *, factory=None, **meta):
    """A field of a validated dataclass with its meaning (``doc``, for the generated docs);
    ``factory`` makes a default per instance (``dataclasses.field(default_factory=…)``)."""
    metadata = {"doc": doc, **meta}
    if factory is not None:
        return dataclasses.field(default_factory=factory, metadata=metadata)
    return dataclasses.field(default=default, metadata=metadata)


# ----------------------------------------------------------------------------- single values
_ADAPTERS: dict[Any, TypeAdapter] = {}


def adapter(annotation) -> TypeAdapter:
    """pydantic's strict adapter of one annotation (kept for reuse)."""
    key = repr(annotation)
    if key not in _ADAPTERS:
        _ADAPTERS[key] = TypeAdapter(annotation, config=STRICT)
    return _ADAPTERS[key]


def check_value(annotation, value, name: str):
    """``value`` checked against ``annotation`` (strict); else :class:`OptionError`
    ``name must be …, got …``."""
    try:
        return adapter(annotation).validate_python(value)
    except ValidationError as exc:
        raise OptionError(message(exc, name, {"": annotation}, root="")) from None


# ----------------------------------------------------------------------------- annotations
def unwrap(annotation):
    """``(base type, [metadata])`` of a possibly ``Annotated`` annotation."""
    meta = []
    while typing.get_origin(annotation) is Annotated:
        annotation, *more = typing.get_args(annotation)
        meta.extend(more)
    return annotation, meta


def optional(annotation):
    """``(inner, True)`` for ``X | None``, else ``(annotation, False)``."""
    if typing.get_origin(annotation) in (Union, types.UnionType):
        args = [a for a in typing.get_args(annotation) if a is not type(None)]
        if len(args) == 1 and len(typing.get_args(annotation)) == 2:
            return args[0], True
    return annotation, False


def bounds_of(annotation) -> tuple[Any, Any, str]:
    """``(lo, hi, ends)`` of a number's annotation (None: unbounded; ends e.g. ``"[]"``)."""
    _, meta = unwrap(optional(annotation)[0])
    lo = hi = None
    ends = ["[", "]"]
    for m in meta:
        for c in getattr(m, "metadata", [m]):
            if isinstance(c, at.Ge):
                lo = c.ge
            elif isinstance(c, at.Gt):
                lo, ends[0] = c.gt, "("
            elif isinstance(c, at.Le):
                hi = c.le
            elif isinstance(c, at.Lt):
                hi, ends[1] = c.lt, ")"
    return lo, hi, "".join(ends)


def choices_of(annotation) -> tuple | None:
    """The values of a ``Literal`` annotation, else None."""
    base, _ = unwrap(optional(annotation)[0])
    return typing.get_args(base) if typing.get_origin(base) is Literal else None


def _num(v) -> str:
    """A bound as people read it: 10^6, 2^63 - 1, 20000, 0.5."""
    if isinstance(v, int) and not isinstance(v, bool) and abs(v) >= 10**5:
        k = len(str(v)) - 1
        if v == 10**k:
            return f"10^{k}"
        if (v + 1) & v == 0:
            return f"2^{(v + 1).bit_length() - 1} - 1"
    return f"{v:g}" if isinstance(v, float) else str(v)


def _range(lo, hi, ends: str, whole: bool) -> str:
    if lo is not None and hi is not None:
        return f"in {ends[0]}{_num(lo)}, {_num(hi)}{ends[1]}"
    if lo is not None:
        return f"{'>' if ends[0] == '(' else '≥'} {_num(lo)}"
    if hi is not None:
        return f"{'<' if ends[1] == ')' else '≤'} {_num(hi)}"
    return ""


def _lengths(meta) -> tuple:
    lo = hi = None
    for m in meta:
        for c in getattr(m, "metadata", [m]):
            if isinstance(c, at.MinLen):
                lo = c.min_length
            elif isinstance(c, at.MaxLen):
                hi = c.max_length
    return lo, hi


def _count_words(lo, hi) -> str:
    if lo is not None and hi is not None:
        return f"{_num(lo)} to {_num(hi)} values" if lo != hi else f"{_num(lo)} values"
    if hi is not None:
        return f"at most {_num(hi)} values"
    if lo is not None:
        return f"at least {_num(lo)} values"
    return "values"


def allowed(annotation) -> str:
    """The values ``annotation`` allows, in words (for ``docs/parameters.md``)."""
    inner, nullable = optional(annotation)
    base, meta = unwrap(inner)
    prefix = "None, or " if nullable else ""
    origin, args = typing.get_origin(base), typing.get_args(base)
    if origin in (Union, types.UnionType):
        return prefix + " or ".join(allowed(a) for a in args if a is not type(None))
    if origin is Literal:
        return prefix + ", ".join(repr(c) for c in args)
    if base is bool:
        return prefix + "true or false"
    if base in (int, float):
        lo, hi, ends = bounds_of(inner)
        kind = "whole number" if base is int else "number"
        bound = _range(lo, hi, ends, base is int)
        return f"{prefix}{'a ' if not prefix else ''}{kind}{' ' + bound if bound else ''}"
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            return f"{prefix}{_count_words(*_lengths(meta))}, each {allowed(args[0])}"
        if len(set(map(repr, args))) == 1:
            return f"{prefix}{len(args)} values, each {allowed(args[0])}"
        return prefix + "(" + "; ".join(allowed(a) for a in args) + ")"
    if origin is list:
        return f"{prefix}a list of {_count_words(*_lengths(meta))}, each {allowed(args[0])}"
    if origin is dict:
        value = args[1] if len(args) == 2 else Any
        of = "" if value is Any else f" of {allowed(value)}"
        _, hi = _lengths(meta)
        return f"{prefix}a JSON object{of}" + (f" (at most {_num(hi)} keys)" if hi else "")
    if base is str:
        _, n = _lengths(meta)
        return prefix + (f"text of at most {_num(n)} characters" if n else "text")
    if base is Any:
        return prefix + "any JSON value"
    if isinstance(base, type) and issubclass(base, BaseModel):
        return prefix + "an object (" + ", ".join(base.model_fields) + ")"
    return prefix + getattr(base, "__name__", str(base))


# ----------------------------------------------------------------------------- messages
def show(v, width: int = 48) -> str:
    """A value as a message quotes it: short, on one line."""
    if isinstance(v, bool) or v is None:
        return {True: "true", False: "false", None: "null"}[v]
    if isinstance(v, int):
        digits = len(str(abs(v))) if abs(v) < 10**4000 else None
        if digits is None or digits > 24:
            return (
                "an integer of more than 4,000 digits"
                if digits is None
                else (f"an integer of {digits:,} digits")
            )
        return str(v)
    if isinstance(v, float):
        return repr(v)
    text = repr(v) if isinstance(v, str) else _json_like(v)
    text = " ".join(text.split())
    return text if len(text) <= width else text[: width - 1] + "…"


def _json_like(v) -> str:
    try:
        return json.dumps(v, default=str)[:200]
    except (TypeError, ValueError, RecursionError):
        return type(v).__name__


def _loc(loc) -> str:
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def _annotation_at(annotations: dict, loc):
    """The annotation at ``loc`` (a field, or an item of a tuple), if known."""
    if not loc:
        return annotations.get("")
    tp = annotations.get(loc[0]) if loc[0] in annotations else annotations.get("")
    rest = loc[1:] if loc[0] in annotations else loc
    for part in rest:
        if tp is None:
            return None
        base, _ = unwrap(optional(tp)[0])
        args = typing.get_args(base)
        if typing.get_origin(base) is tuple and isinstance(part, int):
            tp = (
                args[0]
                if len(args) == 2 and args[1] is Ellipsis
                else (args[part] if part < len(args) else None)
            )
        else:
            return None
    return tp


def describe_error(err: dict, annotation=None, names=()) -> str:
    """What one pydantic error means, in words: ``must be in [2, 32]``."""
    t, ctx = err["type"], err.get("ctx") or {}
    if t in ("greater_than_equal", "less_than_equal", "greater_than", "less_than"):
        lo, hi, ends = bounds_of(annotation) if annotation is not None else (None, None, "[]")
        if lo is None and hi is None:
            lo = ctx.get("ge", ctx.get("gt"))
            hi = ctx.get("le", ctx.get("lt"))
            ends = ("(" if "gt" in ctx else "[") + (")" if "lt" in ctx else "]")
        whole = isinstance(lo if lo is not None else hi, int)
        return "must be " + _range(lo, hi, ends, whole)
    if t in ("int_type", "int_parsing", "int_from_float"):
        return "must be a whole number"
    if t in ("float_type", "float_parsing"):
        return "must be a number"
    if t == "finite_number":
        return "must be a finite number (not NaN or infinity)"
    if t in ("bool_type", "bool_parsing"):
        return "must be true or false"
    if t in ("string_type", "string_unicode"):
        return "must be text"
    if t == "string_too_long":
        return f"must be at most {ctx.get('max_length', '?'):,} characters"
    if t == "literal_error":
        choices = choices_of(annotation) if annotation is not None else None
        listed = ", ".join(repr(c) for c in choices) if choices else ctx.get("expected", "")
        return f"must be one of {listed}"
    if t in ("tuple_type", "list_type"):
        return "must be a list"
    if t in ("too_short", "too_long"):
        need = ctx.get("min_length") if t == "too_short" else ctx.get("max_length")
        if annotation is not None:
            args = typing.get_args(unwrap(optional(annotation)[0])[0])
            if args and Ellipsis not in args:
                return f"needs {len(args)} values"
        side = "at least" if t == "too_short" else "at most"
        return f"needs {side} {need} value(s)"
    if t == "missing":
        return "is missing"
    if t in ("extra_forbidden", "unexpected_keyword_argument"):
        return "is not a known field"
    if t in ("dict_type", "model_type", "model_attributes_type", "dataclass_type"):
        return "must be a JSON object"
    if t == "none_required":
        return "must be null"
    if t == "is_instance_of":
        return f"must be of type {ctx.get('class', 'its type')}"
    if t == "json_invalid":
        return f"is not valid JSON ({ctx.get('error', 'malformed')})"
    if t == "recursion_loop":
        return "nests too deeply"
    if t == "value_error":  # a rule between fields: its own words
        return str(ctx.get("error", err.get("msg", ""))).removeprefix("Value error, ")
    msg = err.get("msg", t)
    return msg[:1].lower() + msg[1:]


def near_miss(err: dict, annotation, names=()) -> str:
    """``; did you mean 'time'?`` for a near miss of a choice or a field name."""
    if err["type"] == "literal_error":
        pool = [str(c) for c in (choices_of(annotation) or ())]
        word = err.get("input")
    elif err["type"] in ("extra_forbidden", "unexpected_keyword_argument"):
        pool, word = list(names), err["loc"][-1] if err.get("loc") else None
    else:
        return ""
    if not isinstance(word, str):
        return ""
    close = difflib.get_close_matches(word, pool, n=1)
    return f"; did you mean {close[0]!r}?" if close else ""


def message(
    exc: ValidationError,
    label: str,
    annotations: dict,
    *,
    root: str | None = None,
    titles: dict | None = None,
    names=None,
) -> str:
    """One line for a pydantic error: ``label.field must be …, got …``.

    ``annotations`` maps field names to annotations (``""``: the value's own annotation);
    ``titles`` maps a field to what users type for it (``"--stages"``), which then names it
    alone; ``names`` are the known keys a near miss is matched against (default: the
    annotations'). Only the first problem is named, with how many more there are.
    """
    errors = exc.errors(include_url=False)
    err = dict(errors[0])
    err["loc"] = tuple(x for x in err.get("loc") or () if x != "[key]")
    loc = err["loc"]
    if err["type"] == "missing" and loc and isinstance(loc[-1], int):
        # an item short of a fixed-length list: name the list, as given
        parent = _annotation_at(annotations, loc[:-1])
        n = len(typing.get_args(unwrap(optional(parent)[0])[0])) if parent else "more"
        err = {"type": "_short", "input": err.get("input"), "loc": loc[:-1], "n": n}
        loc = loc[:-1]
    where = _loc(loc)
    name = label if not where else (f"{label}.{where}" if label else where)
    if root is not None and not where:
        name = label
    title = (titles or {}).get(loc[0]) if loc else None
    if title:
        rest = _loc(loc[1:])
        name = title + ("." + rest if rest and not rest.startswith("[") else rest)
    annotation = _annotation_at(annotations, loc)
    names = [n for n in annotations if n] if names is None else list(names)
    if err["type"] == "_short":
        what = f"needs {err['n']} values"
    else:
        what = describe_error(err, annotation, names)
    got = ""
    if err["type"] not in ("missing", "json_invalid", "value_error") and "input" in err:
        got = f", got {show(err['input'])}"
    more = f" (and {len(errors) - 1} more problem(s))" if len(errors) > 1 else ""
    sep = ": " if err["type"] == "value_error" and name else " "  # a rule's own sentence
    return f"{name}{sep}{what}{got}{near_miss(err, annotation, names)}{more}".strip()
