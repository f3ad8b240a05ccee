"""The artificial neuromolecular (ANM) learner. It knows nothing of arms or patients.

It imports only the standard library, numpy and numba (and the package's ``errors`` and
``atomic``); it learns against the task interface of :mod:`anmrehab.anm.task`. A test holds
these imports to that allowlist.
"""

from anmrehab.anm.checkpoint import FORMAT_VERSION, load_checkpoint, save_checkpoint
from anmrehab.anm.evolution import ANM, make_rng
from anmrehab.anm.params import ANMParams
from anmrehab.anm.state import LEVELS, ANMState
from anmrehab.anm.task import EQ1, EQ2, Sigmoid, Task

__all__ = [
    "ANM",
    "EQ1",
    "EQ2",
    "FORMAT_VERSION",
    "LEVELS",
    "ANMParams",
    "ANMState",
    "Sigmoid",
    "Task",
    "load_checkpoint",
    "make_rng",
    "save_checkpoint",
]
