"""The learners and bounds the comparison sets side by side: their names, labels and colours,
and the options each learner is built with, read from the baselines registry (one record per
learner, :class:`~anmrehab.baselines.base.LearnerRecord`)."""

from __future__ import annotations

from anmrehab.anm import ANMParams
from anmrehab.baselines import REGISTRY, learner_names
from anmrehab.baselines.base import BOUND, LEARNER

__all__ = ["BOUNDS", "COLORS", "LABELS", "LEARNERS", "learner_options"]

#: The learners compared, ANM first (registry order); and the bounds shown beside them.
LEARNERS = tuple(learner_names(LEARNER))
BOUNDS = tuple(learner_names(BOUND))
LABELS = {n: r.label for n, r in REGISTRY.items()}
COLORS = {n: r.colour for n, r in REGISTRY.items() if r.colour}


def learner_options(name: str, params: ANMParams) -> dict:
    """The options each learner is built with (JSON-ready, part of every run's digest)."""
    return REGISTRY[name].settings(params)
