"""The paper's Artificial World experiments (Tables 3–11), one module per experiment.

- :mod:`~anmrehab.experiments.perpetual`: Table 3, every movement learned from scratch.
- :mod:`~anmrehab.experiments.adaptive`: Tables 4–7, chains from 4 to 3, 2 and 1 DOF.
- :mod:`~anmrehab.experiments.transfer`: Table 8, with against without transfer learning.
- :mod:`~anmrehab.experiments.cross_task`: Tables 9–11, switching to a same-DOF movement.

Each module has ``specs(scale, seeds) -> list[RunSpec]`` (the independent runs) and
``tables(records, scale, seeds) -> ExperimentResult`` (data frames and figure data; nothing is
printed or written). :mod:`~anmrehab.experiments.runs` executes a spec purely and stores
records resumably; :mod:`~anmrehab.experiments.reproduce` puts it all together for
``anmrehab reproduce world``. The paper's numbers are in ``paper_values.json``.
"""

from anmrehab.experiments.common import ExperimentResult, paper_values
from anmrehab.experiments.reproduce import EXPERIMENTS, plan, reproduce_world, results
from anmrehab.experiments.runs import RunSpec, RunStore, Stage, execute, run_specs, stable_hash
from anmrehab.experiments.scales import SCALES, Scale, get_scale

__all__ = [
    "EXPERIMENTS",
    "SCALES",
    "ExperimentResult",
    "RunSpec",
    "RunStore",
    "Scale",
    "Stage",
    "execute",
    "get_scale",
    "paper_values",
    "plan",
    "reproduce_world",
    "results",
    "run_specs",
    "stable_hash",
]
