"""The paper's experiments, one package per suite, declared against one run framework.

- :mod:`.framework`: run specs, the chain executor, the run store, the run folder and its
  manifest, the plan → folder → runs → tables → report sequence (:func:`~.framework.run.run_plan`).
- :mod:`.scales`: every suite's named scales (``smoke``, ``quick``, ``paper``) in one registry.
- :mod:`.world`: the Artificial World (Tables 3–11), one module per experiment.
- :mod:`.toronto`: the Toronto Rehab Stroke Pose data (Tables 12–20, 22–25).
- :mod:`.compare`: the ANM against the baselines at equal evaluations.

Shared by the suites, each one idea: :mod:`.paper` (the paper's numbers, ``paper_values.json``),
:mod:`.statistics` (spread across seeds, summary frames, Eq. 4), :mod:`.curves` (learning
curves as figure data), :mod:`.transfer_effect` (with against without transfer: cells and
sentences), :mod:`.verdicts` (the checks a table's verdict is made of).

An experiment module has ``specs(...) -> list[RunSpec]`` (the independent runs) and
``tables(records, ...) -> ExperimentResult`` (data frames and figure data; nothing is printed
or written); each suite's ``reproduce`` module puts them together. A new table is its
experiment module, its paper values and its golden test. (This package imports none of its
modules, so that importing one of them imports only what it needs.)
"""
