"""The paper's experiments, declared against one run framework (:mod:`.framework`).

Artificial World (Tables 3–11), one module per experiment:

- :mod:`~anmrehab.experiments.perpetual`: Table 3, every movement learned from scratch.
- :mod:`~anmrehab.experiments.adaptive`: Tables 4–7, chains from 4 to 3, 2 and 1 DOF.
- :mod:`~anmrehab.experiments.transfer`: Table 8, with against without transfer learning.
- :mod:`~anmrehab.experiments.cross_task`: Tables 9–11, switching to a same-DOF movement.

Each has ``specs(scale, seeds) -> list[RunSpec]`` (the independent runs) and
``tables(records, scale, seeds) -> ExperimentResult`` (data frames and figure data; nothing is
printed or written); :mod:`~anmrehab.experiments.reproduce` puts them together for
``anmrehab reproduce world``. :mod:`~anmrehab.experiments.toronto` (Tables 12–19, 22–25) and
:mod:`~anmrehab.experiments.compare` (the baselines) are packages of the same kind. The
paper's numbers are in ``paper_values.json``.
"""

from anmrehab.experiments.common import ExperimentResult, paper_values
from anmrehab.experiments.framework.chain import execute
from anmrehab.experiments.framework.scale import Scale, ScaleRegistry
from anmrehab.experiments.framework.spec import RunSpec, Stage, stable_hash
from anmrehab.experiments.framework.store import RunStore, run_specs
from anmrehab.experiments.reproduce import EXPERIMENTS, plan, reproduce_world, results
from anmrehab.experiments.scales import SCALES, WorldScale, get_scale

__all__ = [
    "EXPERIMENTS",
    "SCALES",
    "ExperimentResult",
    "RunSpec",
    "RunStore",
    "Scale",
    "ScaleRegistry",
    "Stage",
    "WorldScale",
    "execute",
    "get_scale",
    "paper_values",
    "plan",
    "reproduce_world",
    "results",
    "run_specs",
    "stable_hash",
]
