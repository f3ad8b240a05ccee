"""Honest baselines: the ANM against random search, a plain GA, CMA-ES and the bounds.

Every learner of :mod:`anmrehab.baselines` runs the same tasks under the same budget, counted
in **fitness evaluations** (an ANM cycle is 8 of them with the default parameters: 8 subnets or
8 masks), with wall time recorded. Three comparisons:

- **world** (final DTW, the Table 3 design): each of the 15 Artificial World movements is the
  target; the input is the seed's random movement
  (:mod:`anmrehab.experiments.world.movements`, as in
  :mod:`~anmrehab.experiments.world.perpetual`); every learner from scratch.
- **transfer** (warm against cold start, the Table 8 design of
  :mod:`~anmrehab.experiments.world.transfer`): the 4-DOF movement is the source, learned from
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

- :mod:`.learners`: the learners and bounds compared, their labels and colours;
- :mod:`.context`: the suites, the context the tables read, the evaluations per ANM cycle;
- :mod:`.data`: the Toronto pairs;
- :mod:`.specs`: the runs of the three designs;
- :mod:`.legs`: a run's stages read back in evaluations;
- :mod:`.learner_tables`, :mod:`.world_tables`, :mod:`.design_tables`, :mod:`.figures`,
  :mod:`.sections`: tables and figures;
- :mod:`.reproduce`: :func:`~.reproduce.plan`, :func:`~.reproduce.write_report` and
  :func:`~.reproduce.compare` (``anmrehab compare``).

Its scales are in :mod:`anmrehab.experiments.scales`. (This package imports none of its
modules.)
"""
