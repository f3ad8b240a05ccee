"""A retimed stage as a ROS 2 ``trajectory_msgs/msg/JointTrajectory`` (JSON and YAML).

The message's fields, in SI units as ROS uses them (REP 103: radians, rad/s, rad/s²)::

    header:       {stamp: {sec: 0, nanosec: 0}, frame_id: "base"}
    joint_names:  [shrug, swing, side_lift, up_lift, elbow, wrist, fingers]
    points:       - positions: [...]         # rad
                    velocities: [...]        # rad/s
                    accelerations: [...]     # rad/s²
                    effort: []
                    time_from_start: {sec: 0, nanosec: 0}

Joint names are the joint table's with ``-`` written ``_`` (:func:`ros_joint_names`), the
same names as the URDF's (:mod:`anmrehab.arm.urdf`). A stamp of zero means "start now" to a
``joint_trajectory_controller``. The YAML is the message as ``ros2 topic pub`` and
``ros2 action send_goal`` read it.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import yaml

from anmrehab.arm import joints
from anmrehab.atomic import atomic_write_json, atomic_write_text
from anmrehab.plan.robot.timing import Retimed

__all__ = ["joint_trajectory", "ros_joint_names", "stage_trajectories", "to_yaml"]

#: The frame the URDF's root link defines.
BASE_FRAME = "base"


def ros_joint_names() -> list[str]:
    """The joint table's names as ROS and URDF names (``side-lift`` → ``side_lift``)."""
    return [n.replace("-", "_") for n in joints.JOINT_NAMES]


def _duration(t: float) -> dict:
    ns = round(float(t) * 1e9)
    return {"sec": int(ns // 1_000_000_000), "nanosec": int(ns % 1_000_000_000)}


def joint_trajectory(retimed: Retimed) -> dict:
    """The ``JointTrajectory`` message of ``retimed``, as plain lists (JSON/YAML-ready)."""
    rad = math.pi / 180.0
    pts = []
    for k, t in enumerate(retimed.times):
        pts.append(
            {
                "positions": [float(x) for x in np.round(retimed.positions[k] * rad, 9)],
                "velocities": [float(x) for x in np.round(retimed.velocities[k] * rad, 9)],
                "accelerations": [float(x) for x in np.round(retimed.accelerations[k] * rad, 9)],
                "effort": [],
                "time_from_start": _duration(t),
            }
        )
    return {
        "header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": BASE_FRAME},
        "joint_names": ros_joint_names(),
        "points": pts,
    }


def to_yaml(message: dict, comment: str | None = None) -> str:
    """The message as YAML (block style, keys in message order), with an optional ``#`` line."""
    head = f"# {comment}\n" if comment else ""
    dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)  # libyaml when PyYAML has it
    text = yaml.dump(message, Dumper=dumper, sort_keys=False, default_flow_style=None, width=100)
    return head + text


def stage_trajectories(plan, j: int, ps, out: Path, banner) -> list[Path]:
    """An accepted stage's ``JointTrajectory`` as JSON and YAML."""
    if not ps.accepted:
        return []
    s = f"stage{j}_{ps.name}"
    msg = joint_trajectory(ps.robot.retimed)
    return [
        atomic_write_json(out / f"{s}_trajectory.json", msg),
        atomic_write_text(out / f"{s}_trajectory.yaml", to_yaml(msg, banner)),
    ]
