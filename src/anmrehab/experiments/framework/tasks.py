"""Task factories: how a spec's trajectory names become the task a stage learns.

A spec names its factory in ``RunSpec.task``. A trajectory name is resolved in this order:
:data:`~anmrehab.experiments.framework.spec.PREVIOUS` (the previous stage's learned output),
the spec's own ``trajectories``, then the factory's named trajectories (for ``"arm"``: the
Artificial World movements of :func:`anmrehab.experiments.world.movements.points`, which
depend on the seed through ``"random"``).

- ``"arm"``: :class:`~anmrehab.tasks.ArmTask`, motor angles through the arm's kinematics;
- ``"cartesian"``: :class:`~anmrehab.tasks.CartesianTask` with the spec's fixed ``bounds``.

A new kind of task is one more :class:`TaskFactory` in :data:`FACTORIES`.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from anmrehab.errors import OptionError
from anmrehab.experiments.framework.spec import PREVIOUS, RunSpec
from anmrehab.experiments.world import movements as world
from anmrehab.tasks import ArmTask, CartesianTask, OutputRange

__all__ = ["FACTORIES", "TaskFactory", "make_task", "resolve"]


@dataclass(frozen=True)
class TaskFactory:
    """``build(spec, input, target, name) -> Task``; ``named(name, seed)`` gives the
    factory's own trajectories (None: it has none)."""

    build: Callable
    named: Callable[[str, int], np.ndarray] | None = None


def _arm(spec: RunSpec, inp, tgt, name: str):
    return ArmTask(inp, tgt, name=name)


def _cartesian(spec: RunSpec, inp, tgt, name: str):
    if spec.bounds is None:
        raise OptionError(f"run {spec.name}: a cartesian task needs the spec's bounds")
    return CartesianTask(
        inp,
        tgt,
        np.array(spec.bounds, dtype=np.float64),
        name=name,
        output_range=run_range(spec, inp, tgt),
    )


def run_range(spec: RunSpec, inp, tgt) -> OutputRange:
    """The run's output range, the same for each of its stages: ``spec.output_range``
    resolved over every trajectory of the spec that a stage names (the stage's own input and
    target besides, for a factory's trajectories)."""
    named = {n for st in spec.stages for n in (st.input, st.target)} - {PREVIOUS}
    trajs = [p for n in sorted(named) if (p := spec.trajectory(n)) is not None]
    return OutputRange.parse(spec.output_range).resolve([*trajs, inp, tgt])


#: Task factories by name (``RunSpec.task``).
FACTORIES: dict[str, TaskFactory] = {
    "arm": TaskFactory(_arm, lambda name, seed: world.points(name, seed=seed)),
    "cartesian": TaskFactory(_cartesian),
}


def factory(spec: RunSpec) -> TaskFactory:
    try:
        return FACTORIES[spec.task]
    except KeyError:
        close = difflib.get_close_matches(spec.task, list(FACTORIES), n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise OptionError(f"run {spec.name}: unknown task factory {spec.task!r}{hint}") from None


def resolve(spec: RunSpec, name: str, previous_output: np.ndarray | None) -> np.ndarray:
    """The (N, 3) points a stage's ``input`` or ``target`` names (a fresh array)."""
    if name == PREVIOUS:
        return np.array(previous_output, dtype=np.float64)
    own = spec.trajectory(name)
    if own is not None:
        return own
    named = factory(spec).named
    if named is None:
        raise OptionError(f"run {spec.name}: no trajectory called {name!r}")
    return np.array(named(name, int(spec.seed)))


def make_task(spec: RunSpec, inp: np.ndarray, tgt: np.ndarray, name: str):
    """The task of one stage: learn ``tgt`` from the input ``inp``."""
    return factory(spec).build(spec, inp, tgt, name)
