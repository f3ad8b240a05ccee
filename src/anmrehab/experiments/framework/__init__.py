"""The run framework every experiment is declared against, one module per idea:

- :mod:`.spec`: :class:`~.spec.Stage` and :class:`~.spec.RunSpec`; a run is a pure, picklable
  spec that names its task factory and its engine;
- :mod:`.tasks`: the task factories (how trajectory names become a task);
- :mod:`.chain`: :func:`~.chain.execute`, the one chain executor, spec → JSON-ready record;
- :mod:`.history`: best-so-far histories in records, read back at a cycle;
- :mod:`.store`: :class:`~.store.RunStore` and :func:`~.store.run_specs`, finished runs on disk,
  resumable, through any executor of :mod:`anmrehab.parallel`;
- :mod:`.plan`: :class:`~.plan.RunPlan`, a reproduction's settings and runs;
- :mod:`.folder`: the run folder's manifest (open, check, resume, finish) and the machine;
- :mod:`.scale`: :class:`~.scale.Scale` and :class:`~.scale.ScaleRegistry`, named scales;
- :mod:`.run`: :func:`~.run.run_plan`, plan → folder → runs → tables → report.

An experiment module declares its specs and its table builders; nothing else. (This package
imports none of its modules, so that importing one of them imports only what it needs.)
"""
