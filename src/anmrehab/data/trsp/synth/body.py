"""The synthetic person's movement in the body frame (origin SpineBase; X the person's right,
Y up, Z forward): the hand's path, the trunk's compensation, and the 25-joint skeleton, with
the elbow from two-link inverse kinematics. Every number is a :class:`SynthParams` field."""

from __future__ import annotations

import math

import numpy as np

from anmrehab.data.trsp.constants import JOINT_INDEX, LABEL_OF_COMPENSATION, N_JOINTS
from anmrehab.data.trsp.names import TaskName
from anmrehab.data.trsp.synth.params import SynthParams
from anmrehab.data.trsp.synth.people import Person, uniform
from anmrehab.data.trsp.synth.timeline import N_REPS, Timeline

__all__ = ["compensation", "rot_x", "rot_y", "skeleton", "two_link", "unit"]


def unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def rot_x(theta: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Rotate points ``v`` (…, 3) about X by ``theta`` (…): +theta tips +Y toward +Z."""
    c, s = np.cos(theta)[..., None], np.sin(theta)[..., None]
    x, y, z = v[..., 0:1], v[..., 1:2], v[..., 2:3]
    return np.concatenate([x, y * c - z * s, y * s + z * c], axis=-1)


def rot_y(phi: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Rotate points about Y by ``phi``: +phi turns +X toward +Z."""
    c, s = np.cos(phi)[..., None], np.sin(phi)[..., None]
    x, y, z = v[..., 0:1], v[..., 1:2], v[..., 2:3]
    return np.concatenate([x * c - z * s, y, x * s + z * c], axis=-1)


def two_link(shoulder, wrist, l1, l2, pole):
    """Elbow position of a two-link arm reaching from ``shoulder`` to ``wrist``; the wrist is
    pulled in when out of reach (returned too)."""
    d_vec = wrist - shoulder
    d = np.linalg.norm(d_vec, axis=-1, keepdims=True)
    d_ok = np.clip(d, abs(l1 - l2) + 1e-3, (l1 + l2) * 0.999)  # just inside the reachable
    n = d_vec / np.maximum(d, 1e-9)
    wrist = shoulder + n * d_ok
    a = (l1**2 - l2**2 + d_ok**2) / (2 * d_ok)
    h = np.sqrt(np.maximum(l1**2 - a**2, 0.0))
    v = pole - np.sum(pole * n, axis=-1, keepdims=True) * n
    v = unit(v)
    return shoulder + a * n + h * v, wrist


def compensation(person: Person, task: TaskName, affected: bool, rng, p: SynthParams):
    """Which compensation this trial shows and how strongly (peak value in its own unit)."""
    sizes = {"LnFwr": p.lean, "TrRot": p.rotation_deg, "ShElev": p.elevation}
    if task.compensation is not None:  # a healthy participant simulating it
        kind = task.compensation
        amp = uniform(rng, sizes[kind])
    elif affected:  # patients compensate naturally, more when more impaired
        kind = person.comp_kind
        a, b = p.patient_compensation
        frac = a + b * person.severity
        amp = sizes[kind][1] * frac * uniform(rng, p.patient_compensation_jitter)
    else:
        return None, 0.0
    if kind == "TrRot":
        amp = math.radians(amp)
    return kind, amp


def _hand_path(person, task, tl: Timeline, rng, p: SynthParams, *, affected: bool):
    """The moving hand's (frames, 3) path, the compensation's kind, size and course."""
    h = person.size
    st = person.style
    sign = -1.0 if task.side == "L" else 1.0  # the moving arm's side along X
    up = np.array([0.0, 1.0, 0.0])
    if task.movement == "Fwr_Bck":
        lo_hi, (rx, ry, rz) = p.fwr_reach, p.hand_rest_fwr
        reach_dir, bulge_dir = np.array([0.0, 0.0, 1.0]), np.array([sign, 0.0, 0.0])
    else:
        lo_hi, (rx, ry, rz) = p.side_reach, p.hand_rest_side
        reach_dir, bulge_dir = np.array([sign, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
    start = np.array([sign * rx * h, ry * h, rz * h + st.start_depth])
    reach = 0.5 * (lo_hi[0] + lo_hi[1]) + st.reach  # a task distance: not scaled by h
    if person.severity > 0:
        loss = 1.0 - p.affected_reach_loss * person.severity
        reach *= loss if affected else uniform(rng, p.unaffected_reach)
    kind, amp = compensation(person, task, affected, rng, p)
    if task.compensation == "LnFwr":
        reach *= person.ln_reach
    elif task.compensation == "TrRot":
        reach *= uniform(rng, p.rotation_reach)
    elif task.compensation == "ShElev":
        reach *= uniform(rng, p.elevation_reach)

    drift = rng.normal(0, p.rest_drift, (N_REPS + 1, 3)) * np.array(p.rest_drift_axes)
    starts = start + drift
    reach_k = reach * (1 + rng.normal(0, p.rep_reach_sd, N_REPS))
    bulge = st.curvature * (p.affected_bulge_factor if affected else 1.0)
    curv_k = bulge + rng.normal(0, p.rep_bulge_sd, N_REPS)
    amp_k = amp * (1 + rng.normal(0, p.rep_compensation_sd, N_REPS))
    k = np.minimum(tl.rep, N_REPS - 1)
    k_next = np.minimum(tl.rep + 1, N_REPS)
    rest_point = starts[tl.rep] * (1 - tl.blend[:, None]) + starts[k_next] * tl.blend[:, None]
    pr = tl.progress[:, None]
    arc = 4.0 * pr * (1.0 - pr)
    curv = np.where(tl.outward, curv_k[k], curv_k[k] * st.back_ratio)[:, None]
    hand = (
        rest_point + pr * reach_k[k][:, None] * reach_dir + arc * (curv * bulge_dir + st.lift * up)
    )
    comp = amp_k[k] * tl.progress  # compensation grows with the reach, recedes on return
    if kind == "LnFwr":  # the hand dips and drifts medially as the trunk leans
        share = comp / max(amp, 1e-9)
        hand = hand + share[:, None] * (
            -person.ln_drop * up - sign * person.ln_medial * np.array([1.0, 0, 0])
        )
    elif kind == "TrRot":
        hand = hand + arc * (-sign * p.rotation_medial * np.array([1.0, 0, 0]))
    elif kind == "ShElev":
        hand = hand + (p.elevation_hand_share * comp)[:, None] * up
    if affected:  # tremor, a few mm
        f = uniform(rng, p.tremor_hz)
        phase = rng.uniform(0, 2 * np.pi)
        trem = p.tremor * person.severity * np.sin(2 * np.pi * f * tl.t + phase)
        hand = hand + trem[:, None] * unit(np.array(p.tremor_direction))
    return hand, kind, amp, comp


def _point(scaled, fixed, h: float) -> list[float]:
    """A body point: per axis ``scaled × size`` where ``scaled`` is not 0, else ``fixed``."""
    return [s * h if s else f for s, f in zip(scaled, fixed, strict=True)]


def skeleton(person, task, tl: Timeline, rng, p: SynthParams, *, affected: bool):
    """The clean (frames, 25, 3) skeleton in the body frame and the frame labels."""
    h = person.size
    n = tl.t.shape[0]
    up = np.array([0.0, 1.0, 0.0])
    hand, kind, amp, comp = _hand_path(person, task, tl, rng, p, affected=affected)

    # --- trunk: lean (about X through the pelvis), rotation (about Y), shoulder elevation
    lean = np.zeros(n)
    yaw = np.zeros(n)
    elev = np.zeros(n)
    sign = -1.0 if task.side == "L" else 1.0
    if kind == "LnFwr":
        lim = p.max_lean_sine
        lean = np.arcsin(np.clip(comp / (p.trunk_height * h), -lim, lim))
    elif kind == "TrRot":
        yaw = sign * comp
    elif kind == "ShElev":
        elev = comp
    phase = rng.uniform(0, 2 * np.pi)
    sway = p.sway * np.sin(2 * np.pi * p.sway_hz * tl.t + phase)  # breathing
    J = np.zeros((n, N_JOINTS, 3))
    for name, (x, y, z) in p.trunk:
        pts = np.broadcast_to(np.array([x * h, y * h, z]), (n, 3))
        pts = rot_x(lean + sway / (p.sway_lever * h), rot_y(yaw, pts))
        J[:, JOINT_INDEX[name]] = pts
    moving_shoulder = "ShoulderLeft" if task.side == "L" else "ShoulderRight"
    J[:, JOINT_INDEX[moving_shoulder], 1] += elev
    for name, scaled, fixed in p.legs:
        J[:, JOINT_INDEX[name]] = _point(scaled, fixed, h)

    # --- arms: two-link IK to the wrist, hand, hand tip and thumb
    l1, l2, lh = p.upper_arm * h, p.forearm * h, p.hand * h
    rx, ry, rz = p.resting_hand
    px, py, pz = p.elbow_pole
    for side, s in (("Left", -1.0), ("Right", 1.0)):
        sh = J[:, JOINT_INDEX[f"Shoulder{side}"]]
        if side[0] == task.side:
            target = hand
        else:  # the other hand rests on the table
            target = np.broadcast_to(np.array([s * rx * h, ry * h, rz * h]), (n, 3))
        u = target - sh
        u = unit(u * np.array(p.hand_direction_weights))
        wrist, hnd = target - lh * u, target
        pole = np.broadcast_to(np.array([s * px, py, pz]), (n, 3))
        elbow, wrist2 = two_link(sh, wrist, l1, l2, pole)
        hnd = hnd + (wrist2 - wrist)  # keep the hand on the arm when the reach was clipped
        medial = unit(np.cross(u, up)) * s
        J[:, JOINT_INDEX[f"Elbow{side}"]] = elbow
        J[:, JOINT_INDEX[f"Wrist{side}"]] = wrist2
        J[:, JOINT_INDEX[f"Hand{side}"]] = hnd
        J[:, JOINT_INDEX[f"HandTip{side}"]] = hnd + p.hand_tip * h * u
        J[:, JOINT_INDEX[f"Thumb{side}"]] = hnd + p.thumb[0] * h * medial + p.thumb[1] * up

    labels = np.ones(n, dtype=np.int64)
    if kind is not None:
        labels[comp > p.label_threshold * amp] = LABEL_OF_COMPENSATION[kind]
    return J, labels
