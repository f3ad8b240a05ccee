"""Honest baselines: the ANM against random search, a plain GA, CMA-ES and the bounds.

Every learner of :mod:`anmrehab.baselines` runs the same tasks under the same budget, counted
in **fitness evaluations** (an ANM cycle is 8 of them with the default parameters: 8 subnets or
8 masks), with wall time recorded. Three comparisons:

- **world** (final DTW, the Table 3 design): each of the 15 Artificial World movements is the
  target; the input is the seed's random movement (:mod:`anmrehab.experiments.world`, as in
  :mod:`~anmrehab.experiments.perpetual`); every learner from scratch.
- **transfer** (warm against cold start, the Table 8 design of
  :mod:`~anmrehab.experiments.transfer`): the 4-DOF movement is the source, learned from
  scratch; its end state starts every other movement. *Cold* is the world run of the target
  read at the target's budget, *cold, equal total* the same run read at source + target
  budget. The source uses the random stream of the learner's world run of the 4-DOF movement,
  so it is that run's beginning, bit for bit (every learner's run of b evaluations is the
  first b evaluations of a longer one).
- **progressive** against direct (the Tables 22–23 design, :mod:`anmrehab.rehab.progressive`):
  K = 2 intermediate trajectories are interpolated between an input and a target; the K + 1
  stages are learned in sequence, each from the previous stage's end state and with the
  previous stage's output as its input (the paper's ``stage_input="previous_output"``), at the
  same total evaluations as one direct stage. Artificial World pairs: the 4-DOF movement
  towards each single movement. Toronto (``suite="toronto"``): each healthy participant's
  lean-forward compensatory movement towards their normal one (Fwr_Bck and Sd2Sd_Bck, left arm),
  which are also the Toronto suite's final-DTW tasks.

Every run is a :class:`~anmrehab.experiments.framework.spec.RunSpec` of the run framework
(the ``"learner"`` engine), executed, stored and resumed by it; the package only declares the
runs and turns the records into tables:

- :mod:`.scales`: the scales and the evaluations per ANM cycle;
- :mod:`.common`: the learners and bounds compared, the context the tables read, helpers;
- :mod:`.data`: the Toronto pairs;
- :mod:`.specs`: the runs of the three designs;
- :mod:`.world_tables`, :mod:`.design_tables`, :mod:`.figures`, :mod:`.sections`: tables and
  figures;
- :mod:`.reproduce`: :func:`plan`, :func:`write_report` and :func:`compare`.
"""

from anmrehab.experiments.compare.common import (
    BOUNDS,
    K_INTERMEDIATE,
    LABELS,
    LEARNERS,
    SOURCE,
    SUITES,
    Comparison,
    leg_at,
    leg_history,
)
from anmrehab.experiments.compare.reproduce import compare, header_lines, plan, run, write_report
from anmrehab.experiments.compare.scales import (
    PAPER_PAIRS,
    SCALES,
    CompareScale,
    evals_per_cycle,
    get_scale,
)
from anmrehab.experiments.compare.sections import results
from anmrehab.experiments.framework.chain import execute

__all__ = [
    "BOUNDS",
    "K_INTERMEDIATE",
    "LABELS",
    "LEARNERS",
    "PAPER_PAIRS",
    "SCALES",
    "SOURCE",
    "SUITES",
    "CompareScale",
    "Comparison",
    "compare",
    "evals_per_cycle",
    "execute",
    "get_scale",
    "header_lines",
    "leg_at",
    "leg_history",
    "plan",
    "results",
    "run",
    "write_report",
]
