"""The MuJoCo model of the arm, generated from the joint table (docs/model.md §11).

:func:`build_mjcf` writes an MJCF document from :data:`~anmrehab.arm.joints.JOINTS`:

- one body per link; the rows that share a link become consecutive hinges of one body, which
  MuJoCo applies in order, like nested hinges at one point;
- each hinge has the row's axis and limits (``compiler angle="degree"``, so the table's degrees
  go in unchanged) and no ``ref``, so MuJoCo's joint angle is the table's angle;
- each link is a capsule from its hinge to the next link's hinge (the last one to the
  fingertip), and a ``site`` named ``fingertip`` marks the end-point;
- a position actuator drives every joint (servo mode, :mod:`anmrehab.arm.servo`), with gains
  set from the arm's inertia so that every joint is at least as fast as ``natural_hz``;
- a keyframe ``rest`` holds the rest pose.

Geometry has no collisions (``contype=conaffinity=0``): the arm never touches anything, and the
Artificial World movements stay clear of the torso.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import mujoco
import numpy as np

from anmrehab.arm.joints import JOINTS, LIMITS_DEG, LINK_RADII, N_JOINTS, REST_DEG, TIP_OFFSET
from anmrehab.errors import OptionError

__all__ = [
    "DEFAULT_SERVO",
    "FINGERTIP_SITE",
    "ServoSettings",
    "build_mjcf",
    "load_model",
    "servo_gains",
]

#: Name of the fingertip site in the model.
FINGERTIP_SITE = "fingertip"
#: Poses sampled (with this seed) to find each joint's largest inertia for the servo gains.
GAIN_SAMPLES = 512
GAIN_SEED = 20240913


@dataclass(frozen=True)
class ServoSettings:
    """Settings of servo mode; the model's actuators and physics are built from them.

    Defaults (all [default], the paper is silent; see docs/arm.md):
    """

    timestep: float = 0.002  # s; 150 steps per 300 ms sample
    natural_hz: float = 5.0  # natural frequency of every joint's servo loop at rest, Hz
    damping_ratio: float = 1.0  # critically damped: no overshoot
    gravity: bool = False  # off: an ideal position servo holds its angle whatever the load
    feedforward: bool = True  # add (kv/kp)·q̇_ref to the command: PD with velocity feedforward
    density: float = 1000.0  # kg/m³ of the capsules (soft tissue is about 1060)

    def __post_init__(self):
        for name in ("timestep", "natural_hz", "damping_ratio", "density"):
            v = getattr(self, name)
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
                raise OptionError(f"ServoSettings.{name} must be a number > 0, got {v!r}")
        if self.timestep * 2 * math.pi * self.natural_hz > 0.5:
            finest = 0.5 / (2 * math.pi * self.natural_hz)
            raise OptionError(
                f"ServoSettings: timestep {self.timestep} s is too coarse for a "
                f"{self.natural_hz} Hz servo; use timestep < {finest:.4g} s"
            )


#: The default servo settings.
DEFAULT_SERVO = ServoSettings()


def _fmt(values) -> str:
    return " ".join(repr(float(v)) for v in np.atleast_1d(values))


def _links() -> list[tuple[str, list[int]]]:
    """The table's rows grouped by link, in chain order: [(link, [row, ...]), ...]."""
    groups: list[tuple[str, list[int]]] = []
    for i, j in enumerate(JOINTS):
        if groups and groups[-1][0] == j.link:
            groups[-1][1].append(i)
        else:
            groups.append((j.link, [i]))
    return groups


def _mjcf(settings: ServoSettings, gains: np.ndarray | None) -> str:
    groups = _links()
    gravity = "0 0 -9.81" if settings.gravity else "0 0 0"
    lines = [
        '<mujoco model="anmrehab_right_arm">',
        '  <compiler angle="degree" autolimits="true"/>',
        f'  <option timestep="{settings.timestep!r}" gravity="{gravity}" '
        'integrator="implicitfast"/>',
        "  <default>",
        f'    <geom type="capsule" contype="0" conaffinity="0" density="{settings.density!r}" '
        'rgba="0.85 0.65 0.5 1"/>',
        '    <joint type="hinge"/>',
        "  </default>",
        "  <worldbody>",
        '    <geom name="torso" fromto="-0.08 0 0.02 -0.08 0 -0.45" size="0.09" '
        'rgba="0.5 0.5 0.6 0.4"/>',
    ]
    indent = "    "
    for g, (link, rows) in enumerate(groups):
        first = JOINTS[rows[0]]
        lines.append(f'{indent}<body name="{link}" pos="{_fmt(first.offset)}">')
        indent += "  "
        for i in rows:
            j = JOINTS[i]
            lines.append(
                f'{indent}<joint name="{j.name}" axis="{_fmt(j.axis)}" '
                f'range="{_fmt((j.lower, j.upper))}"/>'
            )
        end = JOINTS[groups[g + 1][1][0]].offset if g + 1 < len(groups) else TIP_OFFSET
        lines.append(
            f'{indent}<geom name="{link}" fromto="0.0 0.0 0.0 {_fmt(end)}" '
            f'size="{LINK_RADII[link]!r}"/>'
        )
    lines.append(f'{indent}<site name="{FINGERTIP_SITE}" pos="{_fmt(TIP_OFFSET)}" size="0.01"/>')
    for _ in groups:
        indent = indent[:-2]
        lines.append(f"{indent}</body>")
    lines.append("  </worldbody>")
    rest_rad = np.deg2rad(REST_DEG)
    if gains is not None:
        lines.append("  <actuator>")
        for j, (kp, kv) in zip(JOINTS, gains):
            lines.append(
                f'    <position name="{j.name}" joint="{j.name}" kp="{_fmt(kp)}" kv="{_fmt(kv)}"/>'
            )
        lines.append("  </actuator>")
        ctrl = f' ctrl="{_fmt(rest_rad)}"'
    else:
        ctrl = ""
    lines.append(f'  <keyframe><key name="rest" qpos="{_fmt(rest_rad)}"{ctrl}/></keyframe>')
    lines.append("</mujoco>")
    return "\n".join(lines) + "\n"


def servo_gains(settings: ServoSettings = DEFAULT_SERVO) -> np.ndarray:
    """(7, 2) position-servo gains ``[kp, kv]`` per joint (N·m/rad, N·m·s/rad).

    ``kp = I·ω²`` and ``kv = 2ζ·I·ω``, with ``ω = 2π·natural_hz``, ``ζ = damping_ratio`` and
    ``I`` the joint's largest diagonal entry of the mass matrix over the rest pose and
    :data:`GAIN_SAMPLES` poses drawn uniformly inside the joint limits (a fixed seed). Each
    joint alone is then a second-order system at least that fast and that damped in every
    pose (the swing's inertia grows many times over when the arm is lifted).
    """
    model = mujoco.MjModel.from_xml_string(_mjcf(settings, None))
    data = mujoco.MjData(model)
    rng = np.random.default_rng(GAIN_SEED)
    poses = np.vstack(
        [REST_DEG, rng.uniform(LIMITS_DEG[:, 0], LIMITS_DEG[:, 1], (GAIN_SAMPLES, N_JOINTS))]
    )
    full = np.zeros((model.nv, model.nv))
    inertia = np.zeros(model.nv)
    for q in poses:
        data.qpos[:] = np.deg2rad(q)
        mujoco.mj_forward(model, data)
        mujoco.mj_fullM(model, data, full)
        inertia = np.maximum(inertia, np.diag(full))
    omega = 2 * math.pi * settings.natural_hz
    return np.column_stack([inertia * omega**2, 2 * settings.damping_ratio * inertia * omega])


@lru_cache(maxsize=8)
def build_mjcf(settings: ServoSettings = DEFAULT_SERVO) -> str:
    """The MJCF XML document of the arm, built from the joint table and ``settings``."""
    gains = servo_gains(settings)
    assert gains.shape == (N_JOINTS, 2)
    return _mjcf(settings, gains)


def load_model(settings: ServoSettings = DEFAULT_SERVO):
    """A fresh compiled ``mujoco.MjModel`` of the arm (see :func:`build_mjcf`)."""
    return mujoco.MjModel.from_xml_string(build_mjcf(settings))
