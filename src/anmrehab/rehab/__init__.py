"""Rehabilitation analyses of the Toronto data: clustering healthy participants (Fig. 12,
:mod:`.clustering`), matching patients to healthy compensatory movements (Table 20, Fig. 13,
:mod:`.matching`), progressive stages (:mod:`.progressive`) and the arm frame and inverse
kinematics (:mod:`.arm_ik`). See docs/trsp.md.

The package imports none of its modules: a learning run's worker needs only
:mod:`.progressive`, and clustering and matching bring SciPy's signal, cluster and spatial
modules and matplotlib with them (``benchmarks/bench_reproduce.py``). Import what you use from
its module, e.g. ``from anmrehab.rehab.clustering import cluster_movement``.
"""
