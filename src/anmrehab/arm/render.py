"""Offscreen pictures of the MuJoCo arm: frames for animations, with the path drawn in.

:class:`ArmRenderer` draws the arm of :func:`anmrehab.arm.mjcf.build_mjcf` (the same bodies,
joints and geometry) in a scene with a floor, a sky, a light and a head for orientation. It
renders without a display: on Linux with no ``DISPLAY`` it uses EGL (``MUJOCO_GL=egl``; with
Debian's software Mesa a 400×300 frame takes a few tens of milliseconds), falling back to
OSMesa; ``MUJOCO_GL`` set by the user is respected. :func:`render_frames` returns RGB arrays;
turning them into GIFs is :mod:`anmrehab.plan.views.figures`' job.
"""

from __future__ import annotations

import os
import sys

if sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
    os.environ.setdefault("MUJOCO_GL", "egl")  # must precede the first import of mujoco

import mujoco
import numpy as np

from anmrehab.arm.mjcf import build_mjcf
from anmrehab.errors import AnmRehabError

__all__ = ["CAMERA", "ArmRenderer", "RenderError", "render_model_xml"]

#: The default view: from the front and the arm's side, a little above the shoulder.
CAMERA = {"lookat": (0.15, -0.25, -0.22), "distance": 1.45, "azimuth": 120.0, "elevation": -12.0}
_PATH_RGBA = (0.15, 0.35, 0.85, 0.9)
_TRAIL_RGBA = (0.9, 0.3, 0.1, 1.0)


#: The most beads a fingertip's trail draws (every n-th frame's position, and the current).
MAX_TRAIL = 60


class RenderError(AnmRehabError, RuntimeError):
    """No OpenGL context could be made for offscreen rendering."""


def render_model_xml(width: int, height: int) -> str:
    """The arm's MJCF with a floor, a sky, lights and a head added (geometry only; no body,
    joint or mass changes), and an offscreen buffer of ``width`` × ``height``."""
    xml = build_mjcf()
    extra = (
        f'  <visual><global offwidth="{width}" offheight="{height}"/>'
        '<headlight ambient="0.35 0.35 0.35" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1"/>'
        '<quality shadowsize="1024" offsamples="0"/></visual>\n'
        '  <asset><texture name="sky" type="skybox" builtin="gradient" rgb1="0.96 0.97 0.99" '
        'rgb2="0.78 0.82 0.88" width="32" height="32"/>'
        '<texture name="grid" type="2d" builtin="checker" rgb1="0.88 0.89 0.91" '
        'rgb2="0.8 0.82 0.85" width="128" height="128"/>'
        '<material name="floor" texture="grid" texrepeat="10 10"/></asset>\n'
    )
    world = (
        "  <worldbody>\n"
        '    <light pos="1.2 -1.2 1.6" dir="-0.5 0.5 -0.8" diffuse="0.55 0.55 0.55" '
        'castshadow="false"/>\n'
        '    <geom name="floor" type="plane" pos="0 0 -1.0" size="3 3 0.1" material="floor" '
        'rgba="1 1 1 1"/>\n'
        '    <geom name="head" type="sphere" pos="-0.06 0 0.24" size="0.1" '
        'rgba="0.5 0.5 0.6 0.4"/>\n'
    )
    head, rest = xml.split("  <worldbody>\n", 1)
    return head + extra + world + rest


def _context_class():
    """The GL context class: the one ``mujoco`` loaded (``MUJOCO_GL``), unless that is GLFW on
    a Linux machine with no display (``mujoco`` was imported before ``MUJOCO_GL`` was set):
    then EGL, or OSMesa."""
    cls = getattr(mujoco, "GLContext", None)
    headless = sys.platform.startswith("linux") and not (
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    )
    if cls is not None and not (headless and cls.__module__.startswith("mujoco.glfw")):
        return cls
    # the headless backends are optional platform modules, hence imported only when needed
    try:
        from mujoco.egl import GLContext
    except Exception:  # pragma: no cover - depends on the machine's GL libraries
        from mujoco.osmesa import GLContext
    return GLContext


class ArmRenderer:
    """Renders the arm at given joint angles; ``close()`` (or ``with``) frees the context."""

    def __init__(self, width: int = 400, height: int = 300, camera: dict | None = None):
        self.width, self.height = int(width), int(height)
        try:
            self.model = mujoco.MjModel.from_xml_string(render_model_xml(self.width, self.height))
            self._ctx = _context_class()(self.width, self.height)
            self._ctx.make_current()
            self.data = mujoco.MjData(self.model)
            self.scene = mujoco.MjvScene(self.model, maxgeom=4000)
            self._con = mujoco.MjrContext(self.model, mujoco.mjtFontScale.mjFONTSCALE_100)
            mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._con)
        except Exception as exc:
            raise RenderError(
                f"cannot render offscreen ({type(exc).__name__}: {exc}); on Linux install "
                "EGL or OSMesa (Debian: libegl1 libgl1-mesa-dri, or libosmesa6) or set MUJOCO_GL"
            ) from exc
        self.camera = mujoco.MjvCamera()
        self.camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        for key, value in (camera or CAMERA).items():
            setattr(self.camera, key, value)
        self._opt = mujoco.MjvOption()
        self._rect = mujoco.MjrRect(0, 0, self.width, self.height)
        self._rgb = np.empty((self.height, self.width, 3), dtype=np.uint8)

    def __enter__(self) -> ArmRenderer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        ctx, self._ctx = getattr(self, "_ctx", None), None
        if ctx is not None:
            self._con.free()
            ctx.free()

    def _sphere(self, pos, radius: float, rgba) -> None:
        if self.scene.ngeom >= self.scene.maxgeom:
            return
        g = self.scene.geoms[self.scene.ngeom]
        mujoco.mjv_initGeom(
            g,
            mujoco.mjtGeom.mjGEOM_SPHERE,
            np.array([radius, 0.0, 0.0]),
            np.asarray(pos, dtype=np.float64),
            np.eye(3).ravel(),
            np.asarray(rgba, dtype=np.float32),
        )
        self.scene.ngeom += 1

    def frame(self, q_deg, *, path=None, trail=None) -> np.ndarray:
        """An RGB image (height, width, 3) of the arm at joint angles ``q_deg`` (7,), with
        ``path`` (K, 3) drawn as small blue beads and ``trail`` (K, 3) as orange ones."""
        self._ctx.make_current()
        self.data.qpos[:] = np.deg2rad(np.asarray(q_deg, dtype=np.float64))
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mjv_updateScene(
            self.model,
            self.data,
            self._opt,
            None,
            self.camera,
            mujoco.mjtCatBit.mjCAT_ALL,
            self.scene,
        )
        for p in [] if path is None else path:
            self._sphere(p, 0.009, _PATH_RGBA)
        for p in [] if trail is None else trail:
            self._sphere(p, 0.011, _TRAIL_RGBA)
        mujoco.mjr_render(self._rect, self.scene, self._con)
        mujoco.mjr_readPixels(self._rgb, None, self._rect, self._con)
        return np.flipud(self._rgb).copy()

    def frames(self, angles_deg, *, path=None, fingertip=None) -> list[np.ndarray]:
        """One frame per row of ``angles_deg`` (F, 7); ``fingertip`` (F, 3), if given, leaves
        a trail of where the fingertip has been."""
        out = []
        tips = None if fingertip is None else np.asarray(fingertip)
        step = 1 if tips is None else max(1, tips.shape[0] // MAX_TRAIL)
        for k, q in enumerate(np.asarray(angles_deg)):
            trail = None if tips is None else np.vstack([tips[: k + 1 : step], tips[k]])
            out.append(self.frame(q, path=path, trail=trail))
        return out
