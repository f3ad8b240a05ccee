"""The grammar of TRSP subject and task folder names (docs/model.md §13).

Subjects::

    subject  := ("H" | "P") digits          case-insensitive; H1, h1, H01 are all "H01"

Tasks (folder names are split on ``_`` into tokens, each matched whole, case-insensitively)::

    task         := "Rch" movement [compensation] side [repeat]
    movement     := "Fwr" "Bck" | "Sd2Sd" "Bck"
    compensation := "LnFwr" | "TrRot" | "ShElev"
    side         := "L" | "R"
    repeat       := digits                  patients' repeated sessions: _1, _2

so ``Rch_Fwr_Bck_LnFwr_L`` is the left arm with compensation LnFwr. The side is a token of
its own: a substring test for "L" would wrongly match every ``LnFwr`` folder.
"""

from __future__ import annotations

import difflib
import re
from dataclasses import dataclass

from anmrehab.data.trsp.constants import COMPENSATIONS, MOVEMENTS, SIDES
from anmrehab.errors import OptionError

__all__ = [
    "SUBJECT_GRAMMAR",
    "TASK_GRAMMAR",
    "SubjectName",
    "TaskName",
    "normalise_compensation",
    "normalise_movement",
    "normalise_side",
    "normalise_subject",
    "parse_subject",
    "parse_task",
]

SUBJECT_GRAMMAR = "H<number> or P<number> (H1, h1 and H01 are the same subject)"
TASK_GRAMMAR = "Rch_<Fwr_Bck|Sd2Sd_Bck>[_<LnFwr|TrRot|ShElev>]_<L|R>[_<repeat>]"

_SUBJECT_RE = re.compile(r"^\s*([HhPp])0*([1-9][0-9]*)\s*$")
_GROUPS = {"H": "healthy", "P": "patient"}
_MOVEMENT_TOKENS = {("fwr", "bck"): "Fwr_Bck", ("sd2sd", "bck"): "Sd2Sd_Bck"}
_COMPENSATION_TOKENS = {c.lower(): c for c in COMPENSATIONS}
_SIDE_TOKENS = {"l": "L", "r": "R"}


@dataclass(frozen=True, order=True)
class SubjectName:
    """A parsed subject: ``code`` is canonical (``H01``, ``P09``)."""

    letter: str
    number: int

    @property
    def code(self) -> str:
        return f"{self.letter}{self.number:02d}"

    @property
    def group(self) -> str:
        return _GROUPS[self.letter]

    def __str__(self) -> str:
        return self.code


@dataclass(frozen=True)
class TaskName:
    """A parsed task folder name."""

    movement: str
    side: str
    compensation: str | None = None
    repeat: int | None = None

    @property
    def folder(self) -> str:
        """The canonical folder name, e.g. ``Rch_Fwr_Bck_LnFwr_L`` or ``Rch_Fwr_Bck_L_1``."""
        return "Rch_" + self.label

    @property
    def label(self) -> str:
        """The folder name without ``Rch_``: ``Fwr_Bck_LnFwr_L``, ``Sd2Sd_Bck_R_2``."""
        parts = [self.movement]
        if self.compensation is not None:
            parts.append(self.compensation)
        parts.append(self.side)
        if self.repeat is not None:
            parts.append(str(self.repeat))
        return "_".join(parts)

    def __str__(self) -> str:
        return self.folder


def parse_subject(name: str) -> SubjectName | None:
    """Parse a subject folder name; ``None`` when it does not follow :data:`SUBJECT_GRAMMAR`."""
    m = _SUBJECT_RE.match(name)
    if m is None:
        return None
    return SubjectName(m.group(1).upper(), int(m.group(2)))


def parse_task(name: str) -> TaskName | None:
    """Parse a task folder name; ``None`` when it does not follow :data:`TASK_GRAMMAR`."""
    tokens = [t.lower() for t in name.strip().split("_")]
    if len(tokens) < 4 or tokens[0] != "rch":
        return None
    movement = _MOVEMENT_TOKENS.get((tokens[1], tokens[2]))
    if movement is None:
        return None
    rest = tokens[3:]
    compensation = None
    if rest and rest[0] in _COMPENSATION_TOKENS:
        compensation = _COMPENSATION_TOKENS[rest[0]]
        rest = rest[1:]
    if not rest or rest[0] not in _SIDE_TOKENS:
        return None
    side = _SIDE_TOKENS[rest[0]]
    rest = rest[1:]
    repeat = None
    if rest:
        if len(rest) != 1 or not re.fullmatch(r"[1-9][0-9]*", rest[0]):
            return None
        repeat = int(rest[0])
    return TaskName(movement, side, compensation, repeat)


def _suggest(value: str, choices) -> str:
    close = difflib.get_close_matches(value, list(choices), n=1, cutoff=0.4)
    return f"; did you mean {close[0]!r}?" if close else ""


def normalise_subject(name: str) -> str:
    """The canonical code of a subject given by a user (``h4`` → ``H04``), or OptionError."""
    parsed = parse_subject(str(name))
    if parsed is None:
        raise OptionError(f"subject {name!r} is not a subject name; expected {SUBJECT_GRAMMAR}")
    return parsed.code


def normalise_movement(name: str) -> str:
    """``fwr_bck``, ``Rch_Fwr_Bck`` → ``Fwr_Bck``; an unknown movement raises OptionError."""
    s = str(name).strip()
    key = s.lower().removeprefix("rch_")
    for m in MOVEMENTS:
        if m.lower() == key:
            return m
    raise OptionError(
        f"unknown movement {name!r}; choose one of {', '.join(MOVEMENTS)}{_suggest(s, MOVEMENTS)}"
    )


def normalise_side(name: str) -> str:
    """``l``/``left`` → ``L``, ``r``/``right`` → ``R``; anything else raises OptionError."""
    key = str(name).strip().lower()
    if key in ("l", "left"):
        return "L"
    if key in ("r", "right"):
        return "R"
    raise OptionError(f"unknown side {name!r}; choose one of {', '.join(SIDES)}")


def normalise_compensation(name: str | None) -> str | None:
    """``None``/``none`` → ``None``; ``lnfwr`` → ``LnFwr``; unknown raises OptionError."""
    if name is None:
        return None
    key = str(name).strip().lower()
    if key in ("", "none", "normal"):
        return None
    if key in _COMPENSATION_TOKENS:
        return _COMPENSATION_TOKENS[key]
    raise OptionError(
        f"unknown compensation {name!r}; choose one of {', '.join(COMPENSATIONS)} or none"
        f"{_suggest(str(name), COMPENSATIONS)}"
    )
