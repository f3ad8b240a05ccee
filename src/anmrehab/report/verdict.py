"""Whether a table reproduces the paper's: a :class:`Verdict` made of :class:`Check` s.

A check is one comparison of comparable quantities (improvement rates, ranks, who wins), said
as a sentence, that passes, fails, or cannot tell (``passed`` None: too few seeds or rows for
any outcome to count against the paper). A verdict's status follows from the checks that could
tell: every one passes, "reproduces"; none, "does not reproduce"; some, "partly"; no check
could tell, "undecided". The experiment that builds a table decides the checks; this module
only holds them (the report shows them at the top and in ``<stem>_verdict.json``).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["STATUSES", "Check", "Verdict", "status_class"]

#: Every status, best first.
STATUSES = ("reproduces", "partly", "does not reproduce", "undecided")


@dataclass(frozen=True)
class Check:
    """One comparison with the paper: passed, failed or cannot tell (None), and the sentence
    that says what was seen."""

    passed: bool | None
    text: str


@dataclass(frozen=True)
class Verdict:
    """What was compared (``measure``) and the checks made."""

    measure: str
    checks: tuple[Check, ...] = ()

    @property
    def status(self) -> str:
        told = [c.passed for c in self.checks if c.passed is not None]
        if not told:
            return "undecided"
        if all(told):
            return "reproduces"
        return "partly" if any(told) else "does not reproduce"

    def to_dict(self) -> dict:
        return {
            "status": self.status,
            "measure": self.measure,
            "checks": [{"passed": c.passed, "text": c.text} for c in self.checks],
        }


def status_class(status: str) -> str:
    """A CSS class name for ``status`` (``st-reproduces``, ``st-partly``, …)."""
    return "st-" + status.replace(" ", "-")
