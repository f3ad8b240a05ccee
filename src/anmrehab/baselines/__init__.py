"""Honest baselines: what the ANM is up against, on the same tasks, under the same budget.

Every learner has one API, ``learner.run(task, budget, rng, start=None) -> History``
(:mod:`anmrehab.baselines.base`), and sits in :data:`REGISTRY`:

========== ======= =============================================================================
name       kind    what it is
========== ======= =============================================================================
anm        learner the ANM system itself (:mod:`anmrehab.anm`), unchanged
random     learner random ANM subnets, as many as the evaluations allow: what evolution adds
ga         learner the ANM's evaluate–copy–mutate loop on control points, without neurons
cmaes      learner CMA-ES (pycma) on control points of the output sequences
ik         bound   per-point inverse kinematics: the floor of what the arm can reach
identity   bound   the input trajectory as the output
constant   bound   the per-axis median of the target (the best constant)
target     bound   the target itself (DTW 0: a check of the metric)
========== ======= =============================================================================

Budgets are counted in fitness evaluations (calls to ``task.fitness``); wall time is recorded.
Each learner's record (:class:`~anmrehab.baselines.base.LearnerRecord`: its label, colour,
relative cost, options, optional extra, and for the ANM the evaluations a cycle costs) is
read by ``anmrehab compare``, ``anmrehab plan`` and the command line alike: a new learner is
one module and its ``@register`` line. A chain of tasks (a plan's stages) is learned through
``record.start_chain(...)``, one code path for every learner.
"""

# Import order is registry order: the learners, then the bounds.
from anmrehab.baselines import anm_learner, random_search, ga, cmaes, ik, bounds  # noqa: F401, I001
from anmrehab.baselines.anm_learner import ANMLearner
from anmrehab.baselines.base import (
    REGISTRY,
    Budget,
    BudgetExceeded,
    Evaluator,
    History,
    Learner,
    LearnerRecord,
    Leg,
    learner_names,
    learner_record,
    make_learner,
)
from anmrehab.baselines.bounds import Constant, Identity, TargetBound
from anmrehab.baselines.cmaes import CMAES
from anmrehab.baselines.ga import GeneticAlgorithm
from anmrehab.baselines.ik import InverseKinematics
from anmrehab.baselines.random_search import RandomSearch

__all__ = [
    "CMAES",
    "REGISTRY",
    "ANMLearner",
    "Budget",
    "BudgetExceeded",
    "Constant",
    "Evaluator",
    "GeneticAlgorithm",
    "History",
    "Identity",
    "InverseKinematics",
    "Learner",
    "LearnerRecord",
    "Leg",
    "RandomSearch",
    "TargetBound",
    "learner_names",
    "learner_record",
    "make_learner",
]
