"""The arm as URDF: made from the joint table, loaded by a URDF library, same kinematics."""

from xml.etree import ElementTree as ET

import numpy as np
import pytest

from anmrehab.arm import joints
from anmrehab.arm.mjcf import load_model
from anmrehab.arm.urdf import build_urdf, check_urdf

pytest.importorskip("yourdfpy")


def test_urdf_kinematics_match_ours(tmp_path):
    path = tmp_path / "arm.urdf"
    path.write_text(build_urdf())
    res = check_urdf(path, n=400, seed=1)
    assert res["configurations"] == 401 and res["max_m"] < 1e-12


def test_urdf_structure_limits_and_masses():
    root = ET.fromstring(build_urdf(max_speed_deg_s=20.0))
    revolute = [j for j in root.iter("joint") if j.get("type") == "revolute"]
    assert [j.get("name") for j in revolute] == [n.replace("-", "_") for n in joints.JOINT_NAMES]
    for j, row in zip(revolute, joints.JOINTS):
        lim = j.find("limit")
        assert float(lim.get("lower")) == pytest.approx(np.radians(row.lower))
        assert float(lim.get("upper")) == pytest.approx(np.radians(row.upper))
        assert float(lim.get("velocity")) == pytest.approx(np.radians(20.0))
    mass = sum(float(m.get("value")) for m in root.iter("mass"))
    model = load_model()
    assert mass == pytest.approx(float(model.body_mass.sum()), rel=1e-9)
