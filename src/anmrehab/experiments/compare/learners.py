"""The learners and bounds the comparison sets side by side: their names, labels and colours,
and the options each learner is built with."""

from __future__ import annotations

from anmrehab.anm import ANMParams

__all__ = ["BOUNDS", "COLORS", "LABELS", "LEARNERS", "learner_options"]

#: The learners compared, ANM first; and the bounds shown beside them.
LEARNERS = ("anm", "random", "ga", "cmaes")
BOUNDS = ("ik", "identity", "constant", "target")
LABELS = {
    "anm": "ANM",
    "random": "random search",
    "ga": "plain GA",
    "cmaes": "CMA-ES",
    "ik": "inverse kinematics",
    "identity": "identity (input)",
    "constant": "best constant",
    "target": "target (check)",
}
COLORS = {"anm": "#d62728", "random": "#7f7f7f", "ga": "#2ca02c", "cmaes": "#1f77b4"}


def learner_options(name: str, params: ANMParams) -> dict:
    """The options each learner is built with (JSON-ready, part of every run's digest)."""
    if name in ("anm", "random", "ga"):
        return {"params": params.to_dict()}
    return {}
