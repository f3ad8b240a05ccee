"""The ROS 2 JointTrajectory export, in JSON and YAML."""

import json

import numpy as np
import yaml

from anmrehab.plan.export.ros import joint_trajectory, ros_joint_names, to_yaml
from anmrehab.plan.robot.timing import retime


def test_message_fields_units_and_yaml():
    rng = np.random.default_rng(0)
    q = np.cumsum(rng.normal(0, 4, (20, 7)), axis=0)
    r = retime(q, 0.1, 30.0, 60.0, 400.0)
    msg = joint_trajectory(r)
    assert msg["joint_names"] == ros_joint_names() and "side_lift" in msg["joint_names"]
    assert msg["header"]["frame_id"] == "base"
    pts = msg["points"]
    assert len(pts) == r.times.size
    assert set(pts[0]) == {"positions", "velocities", "accelerations", "effort", "time_from_start"}
    k = len(pts) // 2
    assert np.allclose(pts[k]["positions"], np.radians(r.positions[k]), atol=1e-8)
    assert np.allclose(pts[k]["velocities"], np.radians(r.velocities[k]), atol=1e-8)
    t = [p["time_from_start"]["sec"] + 1e-9 * p["time_from_start"]["nanosec"] for p in pts]
    assert np.all(np.diff(t) > 0) and t[-1] == np.float64(r.duration).round(9)
    assert all(0 <= p["time_from_start"]["nanosec"] < 1_000_000_000 for p in pts)
    text = to_yaml(msg, "SYNTHETIC DATA: test")
    assert text.startswith("# SYNTHETIC DATA: test\n")
    assert yaml.safe_load(text) == json.loads(json.dumps(msg))
