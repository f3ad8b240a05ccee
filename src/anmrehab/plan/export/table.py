"""The one table of a plan's exporters (docs/plan.md): adding an export format is one module
and one line here.

An :class:`Exporter` writes files for each stage (``stage(plan, j, stage, out, banner)``, the
stage 1-based) and/or once for the plan (``whole(plan, out, banner)``); each returns the paths
it wrote. :func:`~anmrehab.plan.write.write_plan` runs every stage's exporters, stage by stage,
then the plan's, before the views.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from anmrehab.plan.export import robot_model, ros, tables

__all__ = ["EXPORTERS", "Exporter"]


@dataclass(frozen=True)
class Exporter:
    name: str
    what: str
    stage: Callable | None = None
    whole: Callable | None = None


EXPORTERS: tuple[Exporter, ...] = (
    Exporter("tables", "trajectories, angles (CSV, JSON), stages.csv",
             tables.stage_tables, tables.stages_csv),
    Exporter("ros", "ROS 2 JointTrajectory (JSON, YAML)", ros.stage_trajectories),
    Exporter("urdf", "arm.urdf", whole=robot_model.arm_urdf),
    Exporter("joint_limits", "joint_limits.yaml (ros2_control, MoveIt)",
             whole=robot_model.joint_limits_yaml),
    Exporter("mjcf", "arm_scene.xml (MuJoCo)", whole=robot_model.arm_scene),
)  # fmt: skip
