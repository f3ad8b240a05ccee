"""What every experiment returns: one section of a report, its tables and figures."""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["ExperimentResult"]


@dataclass
class ExperimentResult:
    """Tables and figures of one experiment, plus what it measures."""

    name: str  # "perpetual", "adaptive", ...
    title: str
    description: str  # what is measured and how we ran it (Markdown)
    tables: list = field(default_factory=list)  # report.tables.Table
    figures: list = field(default_factory=list)  # report.figures.*Figure
    discussion: list[str] = field(default_factory=list)  # what differs and why (Markdown)
