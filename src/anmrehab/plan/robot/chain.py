"""The robot's side of a plan's learned stages: into the arm's frame, made safe, replayed
(docs/plan.md).

Each learned stage is moved into our arm's frame
(:meth:`~anmrehab.plan.source.frame.BodyFrame.to_arm`) and made ready for the robot
(:func:`~anmrehab.plan.robot.stage.make_robot_stage`: angles within the patient's range,
retimed, checked); an accepted stage is replayed on the MuJoCo arm
(:func:`~anmrehab.plan.robot.replay.replay`) and its last posture starts the next stage's
inverse kinematics. A refused stage does not stop the others.

The stage's shoulder trajectory [default] is interpolated with the same weight as its target
between the patient's shoulder (in the patient's trials) and the matched participant's (in
their normal trials), so a patient's trunk lean is taken out at the first stage and none
remains at the last. Stage timing [default] is interpolated the same way: the patient's mean
repetition duration at the start, the healthy participant's at the goal.
"""

from __future__ import annotations

import time

from anmrehab.plan.model import PlanStage
from anmrehab.plan.request.settings import PlanRequest
from anmrehab.plan.robot.replay import replay
from anmrehab.plan.robot.stage import make_robot_stage
from anmrehab.plan.source.model import PlanSource
from anmrehab.rehab.progressive import StageResult

__all__ = ["robot_stages"]


def robot_stages(
    source: PlanSource, learned: list[StageResult], request: PlanRequest
) -> tuple[list[PlanStage], float, float]:
    """Every learned stage as a :class:`PlanStage`: angles within the range, timed every
    ``request.sample_period`` s, checked, and replayed when accepted and ``request.replay``.
    Also the seconds spent on the robot's side and on the replays."""
    dt0, dt1 = source.patient_movement.dt, source.healthy_normal.dt
    stages = []
    prev_q = None
    robot_s = replay_s = 0.0
    for st in learned:
        w = st.weight
        shoulder = (1 - w) * source.patient_shoulder + w * source.healthy_shoulder
        arm_pts = source.frame.to_arm(st.learned, shoulder)
        dt = (1 - w) * dt0 + w * dt1
        r0 = time.perf_counter()
        rs = make_robot_stage(
            arm_pts,
            dt,
            request.limits,
            q0=prev_q,
            tol=request.ik_tol,
            sample_period=request.sample_period,
        )
        r1 = time.perf_counter()
        go = rs.accepted and request.replay
        rep = replay(rs.retimed, "ideal") if go else None
        grav = replay(rs.retimed, "gravity") if go else None
        robot_s += r1 - r0
        replay_s += time.perf_counter() - r1
        if rs.accepted:
            prev_q = rs.ik.angles[-1, :5]
        target_arm = source.frame.to_arm(st.target, shoulder)
        stages.append(PlanStage(st.name, w, dt, st, shoulder, rs, rep, target_arm, grav))
    return stages, robot_s, replay_s
