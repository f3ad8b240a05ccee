"""The Toronto reproduction (Tables 12–19, 22–25), one module per idea:

- :mod:`.scales`: ``smoke``, ``quick`` and ``paper``;
- :mod:`.data`: the dataset (or the synthetic stand-in), the clusters and the trajectories;
- :mod:`.runs`: how the runs are named and declared;
- :mod:`.adaptive` (and :mod:`.adaptive_summary`): adaptive learning, Tables 12–19;
- :mod:`.progressive` (and :mod:`.progressive_extra`): progressive against adaptive
  learning, Tables 22–25;
- :mod:`.reproduce`: the plan, the report and :func:`reproduce_toronto`.
"""

from anmrehab.experiments.toronto.data import (
    COMPENSATION,
    TaskData,
    TorontoData,
    banner,
    load_or_synthesize,
    prepare,
)
from anmrehab.experiments.toronto.reproduce import (
    EXPERIMENTS,
    plan,
    reproduce_toronto,
    results,
    write_report,
)
from anmrehab.experiments.toronto.scales import SCALES, TorontoScale, get_scale

__all__ = [
    "COMPENSATION",
    "EXPERIMENTS",
    "SCALES",
    "TaskData",
    "TorontoData",
    "TorontoScale",
    "banner",
    "get_scale",
    "load_or_synthesize",
    "plan",
    "prepare",
    "reproduce_toronto",
    "results",
    "write_report",
]
