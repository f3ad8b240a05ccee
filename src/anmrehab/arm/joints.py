"""The joint table of the 7-joint humanoid right arm, the single source of truth
(docs/model.md §11).

The MuJoCo model (:mod:`anmrehab.arm.mjcf`) and the forward kinematics
(:mod:`anmrehab.arm.kinematics`) are both built from :data:`JOINTS`; nothing else types a
length, an axis or a limit.

Frames and conventions
----------------------
- World frame: x forward, y left, z up. The base (world origin) is at the sternum / upper spine.
  The arm is a RIGHT arm, so its shoulder lies at -y.
- Each row is one hinge. ``offset`` is the position of the hinge in the frame of its parent
  (the previous row's moving frame, or the world for row 1), in metres. ``axis`` is the hinge
  axis in that same frame. The moving frame of a row is the parent frame translated by
  ``offset`` and rotated about ``axis`` by the joint angle (right-hand rule). At angle 0 every
  frame is parallel to the world frame: the arm hangs straight down, palm facing the body.
- Angles are in degrees everywhere in this package; MuJoCo's radians stay inside MuJoCo.
- Every motor rests at 0°; only the elbow rests slightly bent (20°). A positive angle is the
  direction of the movement it is named after: shrug up, swing forward / inward across the body,
  side-lift out to the side and up, up-lift forward and up, elbow / wrist / fingers flexion.
- ``lower``/``upper`` are the joint limits, which are also the working range that the ANM's
  output sigmoid is mapped onto (docs/model.md §5, "output range").

Rows sharing a ``link`` move one rigid body: they have a zero offset (they sit at the same
point, like the three shoulder motors) and MuJoCo applies them in order, exactly as nested
hinges would.
"""

from __future__ import annotations

import difflib
import itertools
from dataclasses import dataclass

import numpy as np

from anmrehab.errors import OptionError

__all__ = [
    "AXES",
    "JOINTS",
    "JOINT_NAMES",
    "LIMITS_DEG",
    "LINK_RADII",
    "MOTOR_NAMES",
    "MOTOR_RANGES",
    "MOTOR_REST",
    "N_JOINTS",
    "N_MOTORS",
    "OFFSETS",
    "REST_DEG",
    "TIP_OFFSET",
    "Joint",
    "joint_index",
    "joint_table_markdown",
]


@dataclass(frozen=True)
class Joint:
    """One hinge of the arm: a row of the joint table."""

    name: str
    link: str  # the rigid body this hinge moves
    offset: tuple[float, float, float]  # hinge position in the parent frame, m
    axis: tuple[float, float, float]  # unit hinge axis in the parent frame
    rest: float  # rest angle, deg
    lower: float  # lower limit = start of the working range, deg
    upper: float  # upper limit = end of the working range, deg
    movement: str  # what a positive angle does
    muscle: str  # the muscle it stands for (docs/model.md §11), or "" for joints 5-7


# docs/model.md §11: motors 1-4 move the arm; joints 5-7 are our [default] elbow, wrist and fingers.
# Lengths [default]: shoulder girdle 0.18 m, upper arm 0.30 m, forearm 0.26 m, hand to
# fingertip 0.18 m (palm 0.10 m to the knuckles + fingers 0.08 m).
JOINTS: tuple[Joint, ...] = (
    Joint("shrug", "girdle", (0.0, 0.0, 0.0), (-1.0, 0.0, 0.0), 0.0, -10.0, 40.0,
          "shoulder-girdle elevation: the shoulder rises", "trapezius"),
    Joint("swing", "upper_arm", (0.0, -0.18, 0.0), (0.0, 0.0, 1.0), 0.0, -30.0, 90.0,
          "horizontal swing: the arm turns forward / inward across the body", "pectoralis major"),
    Joint("side-lift", "upper_arm", (0.0, 0.0, 0.0), (-1.0, 0.0, 0.0), 0.0, -10.0, 120.0,
          "abduction: the arm rises out to the side", "middle deltoid"),
    Joint("up-lift", "upper_arm", (0.0, 0.0, 0.0), (0.0, -1.0, 0.0), 0.0, -30.0, 135.0,
          "flexion: the arm rises forward", "anterior deltoid"),
    Joint("elbow", "forearm", (0.0, 0.0, -0.30), (0.0, -1.0, 0.0), 20.0, 0.0, 145.0,
          "elbow flexion: the forearm rises forward", ""),
    Joint("wrist", "hand", (0.0, 0.0, -0.26), (1.0, 0.0, 0.0), 0.0, -70.0, 80.0,
          "wrist flexion: the hand bends toward the palm (medially)", ""),
    Joint("fingers", "fingers", (0.0, 0.0, -0.10), (1.0, 0.0, 0.0), 0.0, 0.0, 90.0,
          "grasp: the fingers curl toward the palm", ""),
)  # fmt: skip


#: Capsule radius of each link in the MuJoCo model, m (geometry only; kinematics ignore it).
LINK_RADII: dict[str, float] = {
    "girdle": 0.030,
    "upper_arm": 0.045,
    "forearm": 0.035,
    "hand": 0.030,
    "fingers": 0.012,
}

N_JOINTS: int = len(JOINTS)
#: Motors 1-4 are the first four joints; the learner drives only these (docs/model.md §5).
N_MOTORS: int = 4

JOINT_NAMES: tuple[str, ...] = tuple(j.name for j in JOINTS)
MOTOR_NAMES: tuple[str, ...] = JOINT_NAMES[:N_MOTORS]


def _frozen(a) -> np.ndarray:
    arr = np.array(a, dtype=np.float64)
    arr.setflags(write=False)
    return arr


#: (7, 3) hinge positions in the parent frame, m.
OFFSETS: np.ndarray = _frozen([j.offset for j in JOINTS])
#: (7, 3) unit hinge axes in the parent frame.
AXES: np.ndarray = _frozen([j.axis for j in JOINTS])
#: (7,) rest angles, deg.
REST_DEG: np.ndarray = _frozen([j.rest for j in JOINTS])
#: (7, 2) joint limits [lower, upper], deg.
LIMITS_DEG: np.ndarray = _frozen([(j.lower, j.upper) for j in JOINTS])
#: (4, 2) working ranges of motors 1-4 [lower, upper], deg.
MOTOR_RANGES: np.ndarray = _frozen(LIMITS_DEG[:N_MOTORS])
#: (4,) rest angles of motors 1-4, deg (all 0).
MOTOR_REST: np.ndarray = _frozen(REST_DEG[:N_MOTORS])
#: (3,) fingertip (the recorded end-point, docs/model.md §11) in the frame of the last joint, m.
TIP_OFFSET: np.ndarray = _frozen([0.0, 0.0, -0.08])


def joint_index(name: str) -> int:
    """The 0-based row of joint ``name``; raises OptionError naming the closest joint."""
    if name in JOINT_NAMES:
        return JOINT_NAMES.index(name)
    close = difflib.get_close_matches(name, JOINT_NAMES, n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    raise OptionError(f"unknown joint {name!r}{hint} (joints: {', '.join(JOINT_NAMES)})")


def joint_table_markdown() -> str:
    """The joint table as a Markdown table (docs/arm.md holds it; a test keeps them equal)."""

    def vec(v) -> str:
        return "(" + ", ".join(f"{x:g}" for x in v) + ")"

    rows = [
        "| # | joint | link | offset in parent (m) | axis | rest (°) | working range (°) "
        "| positive angle | muscle |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for i, j in enumerate(JOINTS, start=1):
        rows.append(
            f"| {i} | {j.name} | {j.link} | {vec(j.offset)} | {vec(j.axis)} | {j.rest:g} "
            f"| {j.lower:g} to {j.upper:g} | {j.movement} | {j.muscle or '-'} |"
        )
    rows.append(f"| tip | fingertip site | fingers | {vec(TIP_OFFSET)} | | | | | |")
    return "\n".join(rows) + "\n"


def _check_table() -> None:
    """Assert the table is self-consistent (run once at import; a bad edit fails loudly)."""
    for j in JOINTS:
        if not np.isclose(np.linalg.norm(j.axis), 1.0, rtol=0, atol=1e-12):
            raise AssertionError(f"joint table: axis of {j.name!r} is not a unit vector")
        if not j.lower <= j.rest <= j.upper:
            raise AssertionError(f"joint table: rest of {j.name!r} is outside its limits")
    for prev, j in itertools.pairwise(JOINTS):
        if j.link == prev.link and any(j.offset):
            raise AssertionError(
                f"joint table: {j.name!r} shares link {j.link!r} with {prev.name!r} "
                f"but has a non-zero offset"
            )
    for j in JOINTS[:N_MOTORS]:
        if j.rest != 0.0:
            raise AssertionError(f"joint table: motor {j.name!r} must rest at 0 deg")


_check_table()
