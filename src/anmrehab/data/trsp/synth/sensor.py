"""How the Kinect sees the synthetic person: the camera transform and the sensor's noise."""

from __future__ import annotations

import math

import numpy as np
from scipy.signal import lfilter

from anmrehab.data.trsp.constants import JOINT_INDEX, N_JOINTS
from anmrehab.data.trsp.synth.body import rot_y
from anmrehab.data.trsp.synth.params import SynthParams
from anmrehab.data.trsp.synth.people import Camera, Person

__all__ = ["HAND_JOINTS", "kinect_noise", "to_camera"]

#: The joints whose tracking jitters more (``SynthParams.hand_jitter``).
HAND_JOINTS = ("HandLeft", "HandRight", "HandTipLeft", "HandTipRight", "ThumbLeft", "ThumbRight")


def to_camera(J: np.ndarray, person: Person, cam: Camera) -> np.ndarray:
    """Body frame → Kinect camera space: x = the person's right (the sensor's left), y up,
    z = depth away from the sensor; the person faces the sensor."""
    lateral, depth, yaw = person.seat
    P = rot_y(np.full(J.shape[:2], yaw), J)
    cam_pts = np.stack([P[..., 0], P[..., 1], -P[..., 2]], axis=-1)
    cam_pts = cam_pts + np.array([lateral, -cam.height, cam.distance + depth])
    # the sensor is tilted down by `pitch`: express points in its tilted frame
    c, s = math.cos(cam.pitch), math.sin(cam.pitch)
    y, z = cam_pts[..., 1].copy(), cam_pts[..., 2].copy()
    cam_pts[..., 1] = c * y + s * z
    cam_pts[..., 2] = -s * y + c * z
    return cam_pts


def kinect_noise(rng, shape, sigma: float, p: SynthParams) -> np.ndarray:
    """AR(1) jitter of s.d. ``sigma`` per joint and axis, plus rare short spikes."""
    n = shape[0]
    e = rng.normal(0.0, sigma, shape)
    scale = np.ones(N_JOINTS)
    for j in HAND_JOINTS:
        scale[JOINT_INDEX[j]] = p.hand_jitter
    e *= scale[None, :, None]
    rho = p.jitter_corr
    w = math.sqrt(1 - rho**2)
    e[0] /= w  # so that out[0] = e[0]; then out[i] = rho·out[i-1] + w·e[i]
    out = lfilter([w], [1.0, -rho], e, axis=0)
    hits = np.argwhere(rng.random((n, N_JOINTS)) < p.spike_rate)
    for f, j in hits:
        length = int(rng.integers(*p.spike_frames))
        out[f : f + length, j] += rng.normal(0.0, p.spike_size, 3)
    return out
