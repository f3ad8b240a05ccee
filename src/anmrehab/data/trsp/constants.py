"""Fixed facts about the Toronto Rehab Stroke Pose (TRSP) dataset (docs/model.md §13).

Kept in one place so that the loader, the synthetic generator and the preprocessing agree.
"""

from __future__ import annotations

__all__ = [
    "AFFECTED_SIDE",
    "COMPENSATIONS",
    "DT",
    "FRAME_RATE",
    "JOINTS",
    "JOINT_INDEX",
    "LABELS",
    "LABEL_OF_COMPENSATION",
    "MOVEMENTS",
    "N_JOINTS",
    "SIDES",
    "TRSPWarning",
]


class TRSPWarning(UserWarning):
    """Something in a TRSP folder was odd but usable: skipped, trimmed or guessed."""


#: Kinect v2 joint order, one row per joint per frame in ``Joint_Positions.csv``
#: (docs/model.md §13).
JOINTS: tuple[str, ...] = (
    "SpineBase",
    "SpineMid",
    "Neck",
    "Head",
    "ShoulderLeft",
    "ElbowLeft",
    "WristLeft",
    "HandLeft",
    "ShoulderRight",
    "ElbowRight",
    "WristRight",
    "HandRight",
    "HipLeft",
    "KneeLeft",
    "AnkleLeft",
    "FootLeft",
    "HipRight",
    "KneeRight",
    "AnkleRight",
    "FootRight",
    "SpineShoulder",
    "HandTipLeft",
    "ThumbLeft",
    "HandTipRight",
    "ThumbRight",
)
N_JOINTS = len(JOINTS)
JOINT_INDEX: dict[str, int] = {name: i for i, name in enumerate(JOINTS)}

#: Kinect v2 records at 30 Hz; the files hold no timestamps (docs/model.md §13).
FRAME_RATE = 30.0
DT = 1.0 / FRAME_RATE

#: ``Labels.csv`` codes, one per frame (docs/model.md §13).
LABELS: dict[int, str] = {
    1: "none",
    2: "shoulder elevation",
    3: "trunk rotation",
    4: "lean forward",
}
#: Frame label of each simulated compensation.
LABEL_OF_COMPENSATION: dict[str, int] = {"ShElev": 2, "TrRot": 3, "LnFwr": 4}

#: Scripted movements (paper Table 1): reach forward–backward and reach side-to-side.
MOVEMENTS: tuple[str, ...] = ("Fwr_Bck", "Sd2Sd_Bck")
#: Compensations simulated by the healthy participants (paper §3.3.2, VI).
COMPENSATIONS: tuple[str, ...] = ("LnFwr", "TrRot", "ShElev")
SIDES: tuple[str, ...] = ("L", "R")

#: Affected side of each patient (docs/model.md §13).
AFFECTED_SIDE: dict[str, str] = {
    "P01": "R",
    "P02": "L",
    "P03": "L",
    "P04": "L",
    "P05": "L",
    "P06": "R",
    "P07": "R",
    "P08": "L",
    "P09": "L",
}
