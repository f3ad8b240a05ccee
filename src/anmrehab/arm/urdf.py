"""The arm as URDF, generated from the joint table that makes the MJCF and the kinematics.

:func:`build_urdf` writes one ``revolute`` joint per row of :data:`~anmrehab.arm.joints.JOINTS`
(origin = the row's offset, axis = its axis, limits = its working range in radians). URDF has
one joint per link, so the rows that share a rigid body in the joint table (the three shoulder
motors on ``upper_arm``) get intermediate links (``upper_arm__swing``, ``upper_arm__side_lift``)
and the last of them moves the real link, as MuJoCo applies hinges of one body in order. Every
moving link has an inertial: an intermediate link a nominal 1 g and 10⁻⁷ kg·m² (loaders such
as MuJoCo refuse a moving link without mass; its effect on the dynamics is nil), every real
link its capsule's mass and inertia. Every link with a shape has it as visual and as
collision geometry. A fixed joint puts the ``fingertip`` link at the recorded end-point.

Every link's frame is parallel to its parent's at zero angles, as in the joint table, so the
URDF's forward kinematics are ours; :func:`check_urdf` loads the file with ``yourdfpy`` and
measures the difference over random configurations (the test suite runs it).

Masses and inertias come from the compiled MuJoCo model (capsules of the stated density), so the
URDF's dynamics match the servo-mode arm; the visuals are cylinders (URDF has no capsule). Joint
names are the table's with ``-`` written ``_`` (:func:`anmrehab.plan.export.ros.ros_joint_names`
gives the same list). ``velocity`` is the plan's speed limit when one is given; ``effort`` is a
nominal value (MuJoCo's servos are not force-limited).
"""

from __future__ import annotations

import math
from xml.etree import ElementTree as ET

import mujoco
import numpy as np

from anmrehab.arm.joints import JOINTS, LIMITS_DEG, LINK_RADII, N_JOINTS, REST_DEG, TIP_OFFSET
from anmrehab.arm.kinematics import fingertip_batch
from anmrehab.arm.mjcf import load_model
from anmrehab.errors import MissingExtraError

__all__ = ["BASE_LINK", "FINGERTIP_LINK", "build_urdf", "check_urdf", "urdf_joint_name"]

BASE_LINK = "base"
FINGERTIP_LINK = "fingertip"
#: Nominal joint effort written into the URDF, N·m (not modelled).
NOMINAL_EFFORT = 50.0
#: The nominal mass (kg) and inertia (kg·m²) of a link that only joins two motors.
NOMINAL_MASS = 0.001
NOMINAL_INERTIA = 1e-7
#: Nominal joint speed when no limit is given, rad/s (the default plan limit, 30 °/s).
NOMINAL_VELOCITY = math.radians(30.0)
_TORSO = ((-0.08, 0.0, 0.02), (-0.08, 0.0, -0.45), 0.09)  # as in the MJCF (anmrehab.arm.mjcf)


def urdf_joint_name(name: str) -> str:
    return name.replace("-", "_")


def _f(v) -> str:
    return " ".join(f"{float(x):.12g}" for x in np.atleast_1d(v))


def _rpy(R: np.ndarray) -> tuple[float, float, float]:
    """URDF roll-pitch-yaw (fixed axes x, y, z) of the rotation matrix ``R``."""
    pitch = math.asin(max(-1.0, min(1.0, -R[2, 0])))
    if abs(math.cos(pitch)) > 1e-9:
        roll = math.atan2(R[2, 1], R[2, 2])
        yaw = math.atan2(R[1, 0], R[0, 0])
    else:
        roll, yaw = math.atan2(-R[1, 2], R[1, 1]), 0.0
    return roll, pitch, yaw


def _z_to(d: np.ndarray) -> np.ndarray:
    """A rotation taking +z onto the unit vector ``d``."""
    z = np.array([0.0, 0.0, 1.0])
    v, c = np.cross(z, d), float(z @ d)
    if np.linalg.norm(v) < 1e-12:
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    k = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + k + k @ k * (1.0 / (1.0 + c))


def _cylinder(link: ET.Element, start, end, radius: float, name: str) -> None:
    """A cylinder from ``start`` to ``end``, as the link's visual and its collision shape."""
    a, b = np.asarray(start, float), np.asarray(end, float)
    length = float(np.linalg.norm(b - a))
    if length < 1e-9:
        return
    for kind in ("visual", "collision"):
        el = ET.SubElement(link, kind, name=name)
        ET.SubElement(el, "origin", xyz=_f((a + b) / 2), rpy=_f(_rpy(_z_to((b - a) / length))))
        geo = ET.SubElement(el, "geometry")
        ET.SubElement(geo, "cylinder", radius=f"{radius:.6g}", length=f"{length:.12g}")


def _nominal_inertial(link: ET.Element) -> None:
    """The nominal inertial of a link that only joins two motors (module doc)."""
    el = ET.SubElement(link, "inertial")
    ET.SubElement(el, "origin", xyz="0 0 0", rpy="0 0 0")
    ET.SubElement(el, "mass", value=f"{NOMINAL_MASS:g}")
    i = f"{NOMINAL_INERTIA:g}"
    ET.SubElement(el, "inertia", ixx=i, iyy=i, izz=i, ixy="0", ixz="0", iyz="0")


def _inertial(link: ET.Element, model, body: str) -> None:
    b = model.body(body).id
    el = ET.SubElement(link, "inertial")
    R = np.empty(9)
    mujoco.mju_quat2Mat(R, model.body_iquat[b])
    ET.SubElement(el, "origin", xyz=_f(model.body_ipos[b]), rpy=_f(_rpy(R.reshape(3, 3))))
    ET.SubElement(el, "mass", value=f"{float(model.body_mass[b]):.12g}")
    i = model.body_inertia[b]
    ET.SubElement(
        el,
        "inertia",
        ixx=f"{i[0]:.12g}",
        iyy=f"{i[1]:.12g}",
        izz=f"{i[2]:.12g}",
        ixy="0",
        ixz="0",
        iyz="0",
    )


def build_urdf(max_speed_deg_s=None, *, limits_deg=None, name: str = "anmrehab_right_arm") -> str:
    """The URDF document of the arm (module doc). ``max_speed_deg_s`` (7,) or a number sets
    each joint's ``velocity`` limit (converted to rad/s); ``limits_deg`` (7, 2) its
    ``lower``/``upper`` (a patient's range of motion; default: the arm's joint limits)."""
    rng = np.asarray(LIMITS_DEG if limits_deg is None else limits_deg, dtype=np.float64)
    if max_speed_deg_s is None:
        vel = np.full(N_JOINTS, NOMINAL_VELOCITY)
    else:
        vel = np.radians(np.broadcast_to(np.asarray(max_speed_deg_s, float), (N_JOINTS,)))
    model = load_model()
    robot = ET.Element("robot", name=name)
    base = ET.SubElement(robot, "link", name=BASE_LINK)
    _cylinder(base, _TORSO[0], _TORSO[1], _TORSO[2], "torso")
    links = {BASE_LINK: base}
    parent = BASE_LINK
    for i, j in enumerate(JOINTS):
        last_of_link = i + 1 == N_JOINTS or JOINTS[i + 1].link != j.link
        child = j.link if last_of_link else f"{j.link}__{urdf_joint_name(j.name)}"
        links[child] = ET.SubElement(robot, "link", name=child)
        joint = ET.SubElement(robot, "joint", name=urdf_joint_name(j.name), type="revolute")
        ET.SubElement(joint, "parent", link=parent)
        ET.SubElement(joint, "child", link=child)
        ET.SubElement(joint, "origin", xyz=_f(j.offset), rpy="0 0 0")
        ET.SubElement(joint, "axis", xyz=_f(j.axis))
        ET.SubElement(
            joint,
            "limit",
            lower=f"{math.radians(rng[i, 0]):.12g}",
            upper=f"{math.radians(rng[i, 1]):.12g}",
            effort=f"{NOMINAL_EFFORT:g}",
            velocity=f"{vel[i]:.12g}",
        )
        if last_of_link:
            nxt = next((k for k in JOINTS[i + 1 :] if k.link != j.link), None)
            end = nxt.offset if nxt is not None else TIP_OFFSET
            _cylinder(links[child], (0, 0, 0), end, LINK_RADII[j.link], j.link)
            _inertial(links[child], model, j.link)
        else:
            _nominal_inertial(links[child])
        parent = child
    ET.SubElement(robot, "link", name=FINGERTIP_LINK)
    tipj = ET.SubElement(robot, "joint", name="fingertip_site", type="fixed")
    ET.SubElement(tipj, "parent", link=parent)
    ET.SubElement(tipj, "child", link=FINGERTIP_LINK)
    ET.SubElement(tipj, "origin", xyz=_f(TIP_OFFSET), rpy="0 0 0")
    ET.indent(robot, space="  ")
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding="unicode") + "\n"


def check_urdf(path, n: int = 2000, seed: int = 0) -> dict:
    """Load the URDF at ``path`` with ``yourdfpy`` and compare its fingertip with ours over
    ``n`` random configurations inside the joint limits (and the rest pose). Returns the
    largest and the mean distance, m. Needs ``yourdfpy`` (the ``test`` extra)."""
    try:
        import yourdfpy  # optional: the test extra
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise MissingExtraError('check_urdf needs yourdfpy: pip install "anmrehab[test]"') from exc

    urdf = yourdfpy.URDF.load(str(path), load_meshes=False, build_collision_scene_graph=False)
    names = [urdf_joint_name(j.name) for j in JOINTS]
    if list(urdf.actuated_joint_names) != names:
        raise AssertionError(f"URDF joints {urdf.actuated_joint_names} are not {names}")
    rng = np.random.default_rng(seed)
    Q = np.vstack([REST_DEG, rng.uniform(LIMITS_DEG[:, 0], LIMITS_DEG[:, 1], (n, N_JOINTS))])
    ours = fingertip_batch(Q)
    theirs = np.empty_like(ours)
    for k, q in enumerate(Q):
        urdf.update_cfg(np.radians(q))
        theirs[k] = urdf.get_transform(FINGERTIP_LINK, BASE_LINK)[:3, 3]
    d = np.linalg.norm(ours - theirs, axis=1)
    return {"configurations": int(Q.shape[0]), "max_m": float(d.max()), "mean_m": float(d.mean())}
