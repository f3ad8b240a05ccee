"""The Toronto reproduction (Tables 12–19, 22–25), one module per idea:

- :mod:`.data`: the dataset (or the synthetic stand-in), the clusters and the trajectories;
- :mod:`.runs`: how the runs are named and declared;
- :mod:`.adaptive` (with :mod:`.adaptive_tables` and :mod:`.adaptive_summary`): adaptive
  learning, Tables 12–19;
- :mod:`.matching`: the clusters and the patients' match, Table 20 and Figs. 12–13;
- :mod:`.progressive` (with :mod:`.progressive_extra` and :mod:`.progressive_reading`):
  progressive against adaptive learning, Tables 22–25;
- :mod:`.reproduce`: the plan, the report and :func:`~.reproduce.reproduce_toronto`
  (``anmrehab reproduce toronto``).

Its scales are in :mod:`anmrehab.experiments.scales`. (This package imports none of its
modules.)
"""
