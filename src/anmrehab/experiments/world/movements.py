"""The Artificial World as the experiments see it: movements by name, and the tasks they make.

A movement name is a combination (``"shrug+up-lift"``, movements in canonical order joined by
``+``; its preset trajectory, :func:`anmrehab.arm.movements.world_trajectory`) or ``"random"``:
one random movement per seed [paper, Table 2: "randomly changing movement trajectories"],
drawn by :func:`anmrehab.arm.movements.random_movement` from the generator
``SeedSequence([seed, stable_hash("world/random-input")])``. Every run of a seed that uses
``"random"`` sees the same input, so a transfer and its from-scratch baseline differ only in
their starting state.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from anmrehab.arm import movements
from anmrehab.experiments.framework.spec import stable_hash
from anmrehab.tasks import ArmTask

__all__ = [
    "ALL4",
    "N_POINTS",
    "RANDOM",
    "by_dof",
    "combos",
    "dof",
    "is_subset",
    "label",
    "points",
    "task",
]

RANDOM = "random"
#: Points of every trajectory (its DTW over them is the DTW per point).
N_POINTS = movements.N_POINTS
#: The four movements together (the 4-DOF movement).
ALL4 = movements.combination_name(movements.MOVEMENTS)
_SHORT = {"shrug": "Shrug", "swing": "Swing", "side-lift": "Side-lift", "up-lift": "Up-lift"}


def combos() -> list[str]:
    """All 15 combinations in the paper's order: 4-DOF, triples, pairs, singles (Table 3)."""
    names = [movements.combination_name(c) for c in movements.combinations()]
    return sorted(names, key=lambda n: -dof(n))  # stable: keeps canonical order within a DOF


def dof(name: str) -> int:
    """Degrees of freedom (number of movements) of a combination."""
    return len(movements.parse_combo(name))


def by_dof(k: int, allowed: set[str] | None = None) -> list[str]:
    """The combinations with ``k`` movements (restricted to ``allowed`` if given)."""
    return [c for c in combos() if dof(c) == k and (allowed is None or c in allowed)]


def is_subset(small: str, big: str) -> bool:
    """Whether every movement of ``small`` is one of ``big``'s."""
    return set(movements.parse_combo(small)) <= set(movements.parse_combo(big))


def label(name: str) -> str:
    """The paper's way of writing a combination: 'Shrug, Swing, Up-lift'."""
    if name == RANDOM:
        return "random movement"
    return ", ".join(_SHORT[m] for m in movements.parse_combo(name))


@lru_cache(maxsize=64)
def _preset(name: str) -> np.ndarray:
    pts = movements.world_trajectory(name).points
    pts.setflags(write=False)
    return pts


@lru_cache(maxsize=64)
def _random(seed: int) -> np.ndarray:
    ss = np.random.SeedSequence([int(seed), stable_hash("world/random-input")])
    _, _, traj = movements.random_movement(np.random.Generator(np.random.PCG64(ss)))
    pts = np.array(traj.points)
    pts.setflags(write=False)
    return pts


def points(name: str, *, seed: int = 0) -> np.ndarray:
    """The (50, 3) fingertip trajectory of movement ``name`` (read-only)."""
    if name == RANDOM:
        return _random(int(seed))
    return _preset(movements.combination_name(movements.parse_combo(name)))


def task(input_name: str, target_name: str, *, seed: int = 0) -> ArmTask:
    """The arm task: learn motor angles that take the fingertip along ``target_name``'s path
    when ``input_name``'s path is the input."""
    return ArmTask(
        np.array(points(input_name, seed=seed)),
        np.array(points(target_name, seed=seed)),
        name=f"{input_name}->{target_name}",
    )
