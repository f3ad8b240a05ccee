"""The environment variables the project reads, or passes to numba and matplotlib.

Each variable has a type, bounds and a documented fallback. A value that does not fit is
never an error and never silently used: it is reported in one line (``anmrehab: warning:
…``, after the command's checks) and the fallback is used instead. The command line runs
:func:`check_environment` before a command's body, and so before numba or matplotlib is
imported: the variables they read are put right (numba would stop with a traceback at
``NUMBA_NUM_THREADS=0``, matplotlib at an unknown ``MPLBACKEND``). The library reads its own
variables through :func:`value`, which warns once (:class:`EnvironmentValueWarning`).
"""

from __future__ import annotations

import os
import warnings
from collections.abc import MutableMapping
from dataclasses import dataclass
from typing import Any

from anmrehab.errors import OptionError
from anmrehab.schema.base import Count, Real, Text, check_value, show, unwrap

__all__ = [
    "MPL_BACKENDS",
    "VARIABLES",
    "EnvironmentValueWarning",
    "Variable",
    "check_environment",
    "value",
]


class EnvironmentValueWarning(UserWarning):
    """An environment variable's value does not fit; its fallback is used."""


#: matplotlib's built-in backends (``matplotlib.backends.registry``), besides ``module://…``.
MPL_BACKENDS = (
    "agg", "cairo", "gtk3agg", "gtk3cairo", "gtk4agg", "gtk4cairo", "macosx", "nbagg",
    "notebook", "pdf", "pgf", "ps", "qt5agg", "qt5cairo", "qtagg", "qtcairo", "svg",
    "template", "tkagg", "tkcairo", "webagg", "wx", "wxagg", "wxcairo",
)  # fmt: skip


@dataclass(frozen=True)
class Variable:
    """One variable: its annotation (bounds), the value used when it is unset or does not fit
    (``None``: left unset, the tool's own default), and what it does."""

    name: str
    annotation: Any
    default: Any
    fallback: str
    meaning: str
    #: Read by numba or matplotlib: a value that does not fit is removed from the environment.
    passed: bool = False


def _backend(text: str) -> str:
    if text.lower() in MPL_BACKENDS or text.startswith("module://"):
        return text
    raise ValueError(f"is not a matplotlib backend ({', '.join(MPL_BACKENDS[:4])}, …)")


VARIABLES: dict[str, Variable] = {
    v.name: v
    for v in (
        Variable(
            "ANMREHAB_MAX_ROWS",
            Count[2, 10**7],
            20_000,
            "20,000",
            "Refuse trajectory files of more rows (`--max-rows` sets it per command).",
        ),
        Variable(
            "ANMREHAB_MAX_FRAMES",
            Count[2, 10**7],
            20_000,
            "20,000",
            "Refuse TRSP trials of more frames (11 minutes at 30 Hz).",
        ),
        Variable(
            "ANMREHAB_PROGRESS_INTERVAL",
            Real[0, 86_400],
            10.0,
            "10",
            "Seconds between two progress lines when stderr is not a terminal.",
        ),
        Variable(
            "ANMREHAB_LOCK_DIR",
            Text[4096],
            None,
            "anmrehab-locks in the temporary folder",
            "Where the output folders' locks are (docs/folders.md); a folder every machine "
            "writing the same network folder shares.",
        ),
        Variable(
            "NUMBA_NUM_THREADS",
            Count[1, 1024],
            None,
            "numba's default (every core)",
            "Threads of numba's parallel kernels.",
            passed=True,
        ),
        Variable(
            "MPLBACKEND",
            str,
            None,
            "matplotlib's default (anmrehab draws to files with Agg)",
            "matplotlib's backend; anmrehab always draws with Agg.",
            passed=True,
        ),
    )
}

#: The variables already reported in this process (by :func:`check_environment` or :func:`value`).
_REPORTED: set[str] = set()


def _parse(var: Variable, raw: str):
    text = raw.strip()
    if var.name == "MPLBACKEND":
        return _backend(text)
    if unwrap(var.annotation)[0] is str:
        try:
            return check_value(var.annotation, text, "")
        except OptionError as exc:
            raise ValueError(str(exc).split(", got ")[0]) from None
    if len(text) > 100:
        raise ValueError("is longer than 100 characters")
    number = text.replace(",", "").replace("_", "")
    try:
        parsed = int(number) if "." not in number and "e" not in number.lower() else float(number)
    except ValueError:
        raise ValueError("is not a number") from None
    try:
        return check_value(var.annotation, parsed, "")
    except OptionError as exc:
        raise ValueError(str(exc).split(", got ")[0]) from None


def _problem(var: Variable, raw: str, why: str) -> str:
    return f"{var.name}={show(raw)} {why}; using {var.fallback} instead"


def value(name: str, env: MutableMapping[str, str] | None = None):
    """The variable's value, or its fallback if it is unset, empty or does not fit (reported
    once, as an :class:`EnvironmentValueWarning`)."""
    env = os.environ if env is None else env
    var = VARIABLES[name]
    raw = env.get(name, "")
    if not raw.strip():
        return var.default
    try:
        return _parse(var, raw)
    except ValueError as exc:
        if name not in _REPORTED:
            _REPORTED.add(name)
            warnings.warn(_problem(var, raw, str(exc)), EnvironmentValueWarning, stacklevel=2)
        return var.default


def check_environment(env: MutableMapping[str, str] | None = None) -> list[str]:
    """Check every variable: one line per value that does not fit, and those of numba and
    matplotlib removed from ``env`` (so that they use their fallbacks). :func:`value` will
    not report these again."""
    env = os.environ if env is None else env
    found = []
    _REPORTED.clear()
    for var in VARIABLES.values():
        raw = env.get(var.name)
        if raw is None:
            continue
        if not raw.strip():
            if var.passed:  # empty means unset, and numba would say it cannot parse it
                del env[var.name]
            continue
        try:
            _parse(var, raw)
        except ValueError as exc:
            found.append(_problem(var, raw, str(exc)))
            _REPORTED.add(var.name)
            if var.passed:
                del env[var.name]
    return found
