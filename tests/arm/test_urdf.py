"""The arm as URDF: made from the joint table, loaded by MuJoCo and two URDF libraries
(yourdfpy, urchin), with the same forward kinematics as ours."""

from xml.etree import ElementTree as ET

import mujoco
import numpy as np
import pytest

from anmrehab.arm import joints
from anmrehab.arm.kinematics import fingertip_batch
from anmrehab.arm.mjcf import load_model
from anmrehab.arm.urdf import BASE_LINK, FINGERTIP_LINK, NOMINAL_MASS, build_urdf, check_urdf

pytest.importorskip("yourdfpy")
urchin = pytest.importorskip("urchin")

ROM = np.array(joints.LIMITS_DEG, float) + np.array([[5.0, -5.0]])  # a range inside the arm's


def _configs(n=200, seed=1):
    rng = np.random.default_rng(seed)
    lim = joints.LIMITS_DEG
    return np.vstack([joints.REST_DEG, rng.uniform(lim[:, 0], lim[:, 1], (n, joints.N_JOINTS))])


@pytest.fixture
def urdf(tmp_path):
    path = tmp_path / "arm.urdf"
    path.write_text(build_urdf())
    return path


def test_yourdfpy_kinematics_match_ours(urdf):
    res = check_urdf(urdf, n=400, seed=1)
    assert res["configurations"] == 401 and res["max_m"] < 1e-12


def test_urchin_kinematics_match_ours(urdf):
    robot = urchin.URDF.load(str(urdf), lazy_load_meshes=True)
    names = [j.name for j in robot.actuated_joints]
    assert names == [n.replace("-", "_") for n in joints.JOINT_NAMES]
    Q = _configs()
    theirs = np.array(
        [robot.link_fk(cfg=dict(zip(names, np.radians(q))), link=FINGERTIP_LINK)[:3, 3] for q in Q]
    )
    assert np.abs(theirs - fingertip_batch(Q)).max() < 1e-12
    # every link that moves has an inertial, and every shape is also a collision shape
    for link in robot.links:
        if link.name not in (BASE_LINK, FINGERTIP_LINK):
            assert link.inertial is not None and link.inertial.mass > 0, link.name
        assert len(link.collisions) == len(link.visuals), link.name


def test_mujoco_loads_the_urdf_and_its_kinematics_match_ours(urdf):
    model = mujoco.MjModel.from_xml_path(str(urdf))  # no massless moving body
    data = mujoco.MjData(model)
    assert model.nq == joints.N_JOINTS
    last = model.nbody - 1  # the hand; the fixed fingertip link is fused into it
    Q = _configs(100)
    d = []
    for q in Q:
        data.qpos[:] = np.radians(q)
        mujoco.mj_kinematics(model, data)
        tip = data.xpos[last] + data.xmat[last].reshape(3, 3) @ joints.TIP_OFFSET
        d.append(tip)
    assert np.abs(np.array(d) - fingertip_batch(Q)).max() < 1e-9


def test_urdf_structure_limits_and_masses():
    root = ET.fromstring(build_urdf(max_speed_deg_s=20.0, limits_deg=ROM))
    revolute = [j for j in root.iter("joint") if j.get("type") == "revolute"]
    assert [j.get("name") for j in revolute] == [n.replace("-", "_") for n in joints.JOINT_NAMES]
    for j, (lo, hi) in zip(revolute, ROM):
        lim = j.find("limit")
        assert float(lim.get("lower")) == pytest.approx(np.radians(lo))
        assert float(lim.get("upper")) == pytest.approx(np.radians(hi))
        assert float(lim.get("velocity")) == pytest.approx(np.radians(20.0))
    masses = [float(m.get("value")) for m in root.iter("mass")]
    model = load_model()
    nominal = sum(m == NOMINAL_MASS for m in masses)
    assert nominal == 2  # the two links between the shoulder motors
    assert sum(masses) - nominal * NOMINAL_MASS == pytest.approx(float(model.body_mass.sum()))
