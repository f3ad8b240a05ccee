"""A value given as text, read by its field's type: ``--set NAME=VALUE``.

The text is read as JSON (``12``, ``0.5``, ``[3, 2, 1]``, ``true``, ``null``) and checked
strictly against the field's annotation, so nothing is rounded or coerced: ``1.9`` is not a
whole number, ``maybe``, ``2`` and ``ture`` are not booleans, ``NaN``, ``1e400`` and nesting
are refused. Conveniences that change no value: a text field takes the word itself
(``decode=time``), a boolean takes ``true``/``false`` in any case and ``1``/``0``, a list may
be written without its brackets (``delays=3,2,1``), a number as ``.5``, and ``none``/``null``
is None where None is allowed.
"""

from __future__ import annotations

import dataclasses
import difflib
import json
import re
import typing
from typing import Any

from pydantic import ValidationError

from anmrehab.errors import OptionError
from anmrehab.schema.base import (
    adapter,
    describe_error,
    field_types,
    near_miss,
    optional,
    show,
    unwrap,
)

__all__ = ["MAX_TEXT", "apply_sets", "parse_text", "split_set"]

#: The longest text a single value may be given as.
MAX_TEXT = 1000
_LEADING_DOT = re.compile(r"(?<![\w.])(-?)\.([0-9])", re.ASCII)
_TRAILING_DOT = re.compile(r"(?<![\w.])(-?[0-9]+)\.(?![0-9])", re.ASCII)


def _kind(annotation) -> str:
    base, _ = unwrap(optional(annotation)[0])
    if typing.get_origin(base) is typing.Literal or base is str:
        return "text"
    if base is bool:
        return "bool"
    if typing.get_origin(base) is tuple:
        return "list"
    return "json"


def parse_text(raw: str, annotation) -> Any:
    """``raw`` read as a value of ``annotation`` (module docstring); else ``ValueError`` whose
    message says what is wrong (``must be a whole number, got 1.9``)."""
    if len(raw) > MAX_TEXT:
        raise ValueError(f"is {len(raw):,} characters long; a value has at most {MAX_TEXT:,}")
    text = raw.strip()
    _, nullable = optional(annotation)
    if nullable and text.lower() in ("none", "null"):
        return None
    kind = _kind(annotation)
    if kind == "text":
        if text.startswith('"'):
            try:
                text = json.loads(text)
            except ValueError:
                pass
        value_json = json.dumps(text)
    elif kind == "bool":
        value_json = {"1": "true", "0": "false"}.get(text, text.lower())
    elif kind == "list" and not text.startswith("["):
        value_json = _decimals(f"[{text}]")
    else:
        value_json = _decimals(text)
    try:
        return adapter(annotation).validate_json(value_json)
    except ValidationError as exc:
        err = exc.errors(include_url=False)[0]
        loc = tuple(err.get("loc") or ())
        item = annotation
        if loc and kind == "list":
            base, _ = unwrap(optional(annotation)[0])
            args = typing.get_args(base)
            if isinstance(loc[0], int) and args:
                item = args[0] if args[-1] is Ellipsis else args[min(loc[0], len(args) - 1)]
        where = "".join(f"[{p}]" for p in loc if isinstance(p, int))
        what = describe_error(err, item)
        if err["type"] == "json_invalid":
            what = _not_a_value(annotation)
        elif err["type"] == "missing" and where:
            n = len(typing.get_args(unwrap(optional(annotation)[0])[0]))
            what, where = f"needs {n} values", ""
        got = show(err["input"]) if "input" in err and err["type"] != "json_invalid" else None
        got = got if got is not None else show(text)
        hint = near_miss(err, item)
        raise ValueError(f"{where} {what}, got {got}{hint}".strip()) from None


def _decimals(text: str) -> str:
    """Numbers written ``.5`` or ``5.`` (the project's number grammar) in JSON's form."""
    text = _LEADING_DOT.sub(r"\g<1>0.\g<2>", text)
    return _TRAILING_DOT.sub(r"\g<1>.0", text)


def _not_a_value(annotation) -> str:
    base, _ = unwrap(optional(annotation)[0])
    if typing.get_origin(base) is tuple:
        return "must be a list of numbers, e.g. [3, 2, 1]"
    if base is int:
        return "must be a whole number"
    if base is float:
        return "must be a number"
    if base is bool:
        return "must be true or false"
    return "is not a valid value"


def split_set(pair: str, names: list[str], example: str = "n_subnets=4") -> tuple[str, str]:
    """``NAME=VALUE`` split, with the name checked against ``names``."""
    key, sep, raw = pair.partition("=")
    key = key.strip()
    if not sep:
        raise OptionError(f"--set {show(pair)}: write NAME=VALUE, e.g. --set {example}")
    if key not in names:
        close = difflib.get_close_matches(key, names, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else f"; known: {', '.join(names)}"
        raise OptionError(f"--set {show(pair)}: no parameter {show(key)}{hint}")
    return key, raw


def apply_sets(pairs, base):
    """``base`` (a validated dataclass) with the ``--set NAME=VALUE`` ``pairs`` applied; each
    value read by its field's type (:func:`parse_text`), the result checked as a whole."""
    if not pairs:
        return base
    types_ = field_types(type(base))
    names = list(types_)
    changes = {}
    for pair in pairs:
        first = names[0]
        key, raw = split_set(pair, names, f"{first}={show(getattr(base, first))}")
        try:
            changes[key] = parse_text(raw, types_[key])
        except ValueError as exc:
            sep = "" if str(exc).startswith("[") else " "
            raise OptionError(f"--set {show(pair)}: {key}{sep}{exc}") from None
    try:
        return dataclasses.replace(base, **changes)
    except OptionError as exc:
        given = ", ".join(f"{k}={show(v)}" for k, v in changes.items())
        raise OptionError(f"--set {given}: {exc}") from None
