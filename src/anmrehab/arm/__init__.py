"""The humanoid robot arm that stands in for the paper's V-REP arm (docs/model.md §11).

- :mod:`~anmrehab.arm.joints`: the joint table, the single source of truth.
- :mod:`~anmrehab.arm.kinematics`: forward kinematics (NumPy reference, numba kernels, and the
  checked :func:`forward` that clips and reports), and the fingertip workspace box.
- :mod:`~anmrehab.arm.mjcf`: the MuJoCo model generated from the table.
- :mod:`~anmrehab.arm.servo`: servo mode, MuJoCo position actuators along angle profiles.
- :mod:`~anmrehab.arm.movements`: the Artificial World movements and their 15 combinations.
- :mod:`~anmrehab.arm.plot`: figures (imported on demand; it needs matplotlib).

MuJoCo is imported only by :mod:`~anmrehab.arm.mjcf` and :mod:`~anmrehab.arm.servo`, and only
when a model is built, so the kinematics and movements load without it.
"""

from anmrehab.arm.joints import (
    JOINT_NAMES,
    JOINTS,
    LIMITS_DEG,
    MOTOR_NAMES,
    MOTOR_RANGES,
    REST_DEG,
    Joint,
)
from anmrehab.arm.kinematics import (
    KinematicsResult,
    fingertip_batch,
    fingertip_motors_nb,
    fingertip_reference,
    forward,
    workspace_bounds,
)
from anmrehab.arm.movements import (
    MOVEMENTS,
    angle_profiles,
    combinations,
    parse_combo,
    random_movement,
    world_dataset,
    world_trajectory,
)

__all__ = [
    "JOINTS",
    "JOINT_NAMES",
    "LIMITS_DEG",
    "MOTOR_NAMES",
    "MOTOR_RANGES",
    "MOVEMENTS",
    "REST_DEG",
    "Joint",
    "KinematicsResult",
    "angle_profiles",
    "combinations",
    "fingertip_batch",
    "fingertip_motors_nb",
    "fingertip_reference",
    "forward",
    "parse_combo",
    "random_movement",
    "workspace_bounds",
    "world_dataset",
    "world_trajectory",
]
