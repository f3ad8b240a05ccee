"""Whether a table reproduces the paper's: a :class:`Verdict` made of :class:`Check` s.

A check is one comparison of comparable quantities (improvement rates, ranks, who wins), said
as a sentence, that passes, fails, or cannot decide (``passed`` None: too few seeds, rows or
cells for any outcome to tell, or an outcome between passing and failing). A verdict claims no
more than its checks: it **reproduces** when every check passes; it **does not reproduce**
when no check passes and one fails; **partly** when some pass and some fail; and it is
**undecided** otherwise: when no check could decide, or when one could not and none failed
(:data:`RULE` says so on the page). The experiment that builds a table decides the checks;
this module only holds them (the report shows them at the top and in ``<stem>_verdict.json``).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["RULE", "STATUSES", "Check", "Verdict", "count_phrase", "status_class"]

#: Every status, best first.
STATUSES = ("reproduces", "partly", "does not reproduce", "undecided")

#: The rule a verdict follows, as a report states it.
RULE = (
    "A table **reproduces** when every check passes, **does not reproduce** when none passes "
    "and one fails, **partly** when some pass and some fail, and is **undecided** when a "
    "check could not decide and none failed: a check cannot decide when too few seeds, rows "
    "or cells let no outcome tell (marked ?), so an undecided check never counts for the paper."
)

#: How many tables have each status, said as a phrase (one, several).
_SAID = {
    "reproduces": ("reproduces", "reproduce"),
    "partly": ("partly", "partly"),
    "does not reproduce": ("does not reproduce", "do not reproduce"),
    "undecided": ("undecided", "undecided"),
}


@dataclass(frozen=True)
class Check:
    """One comparison with the paper: passed, failed or cannot decide (None), and the
    sentence that says what was seen."""

    passed: bool | None
    text: str


@dataclass(frozen=True)
class Verdict:
    """What was compared (``measure``) and the checks made."""

    measure: str
    checks: tuple[Check, ...] = ()

    @property
    def status(self) -> str:
        """The status the checks give (the module docstring)."""
        seen = [c.passed for c in self.checks]
        passed, failed, open_ = True in seen, False in seen, None in seen
        if passed and failed:
            return "partly"
        if failed:
            return "does not reproduce"
        if passed and not open_:
            return "reproduces"
        return "undecided"

    def to_dict(self) -> dict:
        return {
            "status": self.status,
            "measure": self.measure,
            "checks": [{"passed": c.passed, "text": c.text} for c in self.checks],
        }


def status_class(status: str) -> str:
    """A CSS class name for ``status`` (``st-reproduces``, ``st-partly``, …)."""
    return "st-" + status.replace(" ", "-")


def count_phrase(counts: dict[str, int]) -> str:
    """``3 reproduce, 1 partly, 5 do not reproduce`` (statuses with no table left out)."""
    return ", ".join(f"{n} {_SAID[s][n != 1]}" for s, n in counts.items() if n)
