"""The MuJoCo model says what the joint table says."""

import math
import xml.etree.ElementTree as ET

import mujoco
import numpy as np
import pytest

from anmrehab.arm import joints
from anmrehab.arm.mjcf import FINGERTIP_SITE, ServoSettings, build_mjcf, load_model, servo_gains
from anmrehab.errors import OptionError


@pytest.fixture(scope="module")
def model():
    return load_model()


def test_joint_names_and_order_match_the_table(model):
    names = tuple(model.joint(i).name for i in range(model.njnt))
    assert names == joints.JOINT_NAMES
    assert all(model.jnt_type[i] == mujoco.mjtJoint.mjJNT_HINGE for i in range(model.njnt))
    assert model.nq == model.nv == joints.N_JOINTS


def test_limits_axes_and_references_match_the_table(model):
    np.testing.assert_allclose(np.rad2deg(model.jnt_range), joints.LIMITS_DEG, rtol=0, atol=1e-12)
    assert model.jnt_limited.all()
    np.testing.assert_array_equal(model.jnt_axis, joints.AXES)
    np.testing.assert_array_equal(model.qpos0, 0.0)  # no ref: MuJoCo's angle is the table's


def test_bodies_sit_at_the_table_offsets(model):
    for j in joints.JOINTS:
        jid = model.joint(j.name).id
        body = model.jnt_bodyid[jid]
        assert model.body(body).name == j.link
        np.testing.assert_array_equal(model.jnt_pos[jid], 0.0)
    firsts = {}
    for j in joints.JOINTS:
        firsts.setdefault(j.link, j)
    for link, j in firsts.items():
        np.testing.assert_array_equal(model.body(link).pos, j.offset)


def test_fingertip_site_and_rest_keyframe(model):
    site = model.site(FINGERTIP_SITE)
    assert model.body(site.bodyid[0]).name == joints.JOINTS[-1].link
    np.testing.assert_array_equal(site.pos, joints.TIP_OFFSET)
    key = model.key("rest")
    np.testing.assert_allclose(np.rad2deg(key.qpos), joints.REST_DEG, atol=1e-12)
    np.testing.assert_allclose(np.rad2deg(key.ctrl), joints.REST_DEG, atol=1e-12)


def test_one_position_actuator_per_joint_with_the_computed_gains(model):
    assert model.nu == joints.N_JOINTS
    gains = servo_gains()
    for i, j in enumerate(joints.JOINTS):
        act = model.actuator(j.name)
        assert model.joint(act.trnid[0]).name == j.name
        kp, kv = gains[i]
        assert act.gainprm[0] == pytest.approx(kp, rel=1e-12)
        np.testing.assert_allclose(act.biasprm[:3], [0.0, -kp, -kv], rtol=1e-12)


def test_gains_give_the_asked_natural_frequency_at_the_largest_inertia():
    s = ServoSettings(natural_hz=4.0, damping_ratio=0.8)
    kp, kv = servo_gains(s).T
    inertia = kp / (2 * math.pi * 4.0) ** 2
    np.testing.assert_allclose(kv, 2 * 0.8 * inertia * 2 * math.pi * 4.0, rtol=1e-12)
    assert (inertia > 0).all()
    # the shoulder motors carry the whole arm; the fingers almost nothing
    assert inertia[:4].min() > 100 * inertia[6]


def test_capsules_run_from_hinge_to_hinge_without_collisions(model):
    for i in range(model.ngeom):
        assert model.geom_contype[i] == 0 and model.geom_conaffinity[i] == 0
    root = ET.fromstring(build_mjcf())
    lengths = {}
    for geom in root.find("worldbody").iter("geom"):
        if geom.get("name") == "torso":
            continue
        a = np.array(geom.get("fromto").split(), float)
        lengths[geom.get("name")] = np.linalg.norm(a[3:] - a[:3])
    assert lengths == pytest.approx(
        {"girdle": 0.18, "upper_arm": 0.30, "forearm": 0.26, "hand": 0.10, "fingers": 0.08}
    )


def test_physics_settings_follow_the_servo_settings():
    m = load_model(ServoSettings(gravity=True, timestep=0.001))
    assert m.opt.timestep == 0.001
    np.testing.assert_allclose(m.opt.gravity, [0, 0, -9.81])
    np.testing.assert_array_equal(load_model().opt.gravity, 0.0)
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST


def test_the_document_is_deterministic():
    assert build_mjcf() == build_mjcf(ServoSettings())


@pytest.mark.parametrize(
    "kwargs",
    [{"timestep": 0.0}, {"natural_hz": -1.0}, {"timestep": 0.05}, {"density": float("nan")}],
)
def test_bad_servo_settings_are_named(kwargs):
    with pytest.raises(OptionError, match="ServoSettings"):
        ServoSettings(**kwargs)
