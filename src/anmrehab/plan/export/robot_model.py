"""The robot's model beside a plan, in the forms ROS 2 and MuJoCo load as they are
(docs/plan.md):

- ``arm.urdf``: the arm (:mod:`anmrehab.arm.urdf`) with the patient's range of motion less
  its margin as each joint's limits and the plan's speed limits; inertials on every moving
  link, collision geometry on every shape.
- ``joint_limits.yaml``: the same range and the speed, acceleration and jerk limits in the
  ``joint_limits`` form that ros2_control's joint limiters and MoveIt read
  (``has_position_limits``, ``min_position``, ``max_position``, ``has_velocity_limits``,
  ``max_velocity``, ``has_acceleration_limits``, ``max_acceleration``, ``has_jerk_limits``,
  ``max_jerk``, ``has_effort_limits``; SI units: rad, rad/s, rad/s², rad/s³).
- ``arm_scene.xml``: an MJCF scene of the arm built with ``mujoco.MjSpec`` from the
  project's own model (:func:`anmrehab.arm.mjcf.build_mjcf`): joints named as in the
  trajectories (``side_lift``), limited to the same range, position servos clamped to it, a
  floor and a light; ``stage<j>_<name>_trajectory.json``'s positions can be fed to its
  actuators as they are.
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np

from anmrehab.arm.mjcf import build_mjcf
from anmrehab.arm.urdf import build_urdf
from anmrehab.atomic import atomic_write_text
from anmrehab.plan.export.ros import ros_joint_names, to_yaml

__all__ = ["arm_scene", "arm_urdf", "joint_limits", "joint_limits_yaml"]


def arm_urdf(plan, out: Path, banner) -> list[Path]:
    """``arm.urdf``, limited to the range the plan keeps."""
    lim = plan.limits
    text = build_urdf(lim.max_speed, limits_deg=lim.inner_rom_deg)
    return [atomic_write_text(out / "arm.urdf", text)]


def joint_limits(limits) -> dict:
    """The ``joint_limits`` document of ``limits`` (module doc)."""
    rad = math.pi / 180
    rom = limits.inner_rom_deg
    out = {}
    for i, name in enumerate(ros_joint_names()):
        out[name] = {
            "has_position_limits": True,
            "min_position": round(float(rom[i, 0] * rad), 9),
            "max_position": round(float(rom[i, 1] * rad), 9),
            "has_velocity_limits": True,
            "max_velocity": round(float(limits.max_speed[i] * rad), 9),
            "has_acceleration_limits": True,
            "max_acceleration": round(float(limits.max_acceleration[i] * rad), 9),
            "has_jerk_limits": True,
            "max_jerk": round(float(limits.max_jerk[i] * rad), 9),
            "has_effort_limits": False,
            "max_effort": 0.0,
        }
    return {"joint_limits": out}


def joint_limits_yaml(plan, out: Path, banner) -> list[Path]:
    note = (
        "the patient's range of motion less its margin, and the plan's speed, acceleration "
        "and jerk limits (rad, rad/s, rad/s^2, rad/s^3)"
    )
    text = to_yaml(joint_limits(plan.limits), f"{banner + '; ' if banner else ''}{note}")
    return [atomic_write_text(out / "joint_limits.yaml", text)]


def scene_spec(limits) -> mujoco.MjSpec:
    """The MJCF scene (module doc) as a ``mujoco.MjSpec``."""
    spec = mujoco.MjSpec.from_string(build_mjcf())
    spec.modelname = "anmrehab_arm_scene"
    rom = limits.inner_rom_deg  # the model's compiler counts degrees
    names = dict(zip([j.name for j in spec.joints], ros_joint_names()))
    for i, j in enumerate(spec.joints):
        j.name = names[j.name]
        j.range = rom[i].tolist()
        j.limited = mujoco.mjtLimited.mjLIMITED_TRUE
    for i, a in enumerate(spec.actuators):
        a.name = names.get(a.name, a.name)
        a.target = names.get(a.target, a.target)
        a.ctrlrange = np.radians(rom[i]).tolist()
        a.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
    spec.worldbody.add_geom(
        name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[1.5, 1.5, 0.05],
        pos=[0.0, 0.0, -0.9], rgba=[0.85, 0.87, 0.9, 1.0],
    )  # fmt: skip
    spec.worldbody.add_light(name="light", pos=[0.6, -0.6, 1.5], dir=[-0.4, 0.4, -1.0])
    return spec


def arm_scene(plan, out: Path, banner) -> list[Path]:
    spec = scene_spec(plan.limits)
    spec.compile()
    return [atomic_write_text(out / "arm_scene.xml", spec.to_xml())]
