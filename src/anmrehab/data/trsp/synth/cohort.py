"""Who is in the synthetic stand-in and which trials they have: the real data's cohort and
gaps (docs/trsp.md), fixed by the profile, not by the seed."""

from __future__ import annotations

from anmrehab.data.trsp.constants import MOVEMENTS, SIDES
from anmrehab.data.trsp.names import TaskName
from anmrehab.errors import OptionError

__all__ = ["FULL_HEALTHY", "FULL_PATIENTS", "PROFILES", "check_profile", "plan"]

PROFILES = ("tiny", "full")
FULL_HEALTHY = [f"H{i:02d}" for i in range(1, 11)]
FULL_PATIENTS = [f"P{i:02d}" for i in range(1, 10)]
#: Gaps like the real data's: H02 has no right-arm normal movements; some patient trials are
#: missing; some are recorded twice (``_1``/``_2``).
_HEALTHY_MISSING = {("H02", "Fwr_Bck", "R"), ("H02", "Sd2Sd_Bck", "R")}
_PATIENT_MISSING = {
    ("P01", "Sd2Sd_Bck", "L"),
    ("P02", "Sd2Sd_Bck", "R"),
    ("P05", "Fwr_Bck", "L"),
    ("P06", "Sd2Sd_Bck", "R"),
    ("P09", "Sd2Sd_Bck", "L"),
}
_PATIENT_REPEATED = {("P01", "Fwr_Bck", "R"), ("P03", "Fwr_Bck", "L"), ("P07", "Sd2Sd_Bck", "R")}
#: Extra compensations (the paper's §3.3.2 VI): TrRot and ShElev for some participants.
_TRROT = {"H01", "H03", "H05", "H07", "H09"}  # Fwr_Bck, both arms
_SHELEV = {"H02", "H04", "H06", "H08", "H10"}  # Sd2Sd_Bck, both arms


def check_profile(profile: str) -> str:
    if profile not in PROFILES:
        raise OptionError(f"unknown profile {profile!r}; choose one of {', '.join(PROFILES)}")
    return profile


def plan(profile: str = "full") -> list[tuple[str, TaskName]]:
    """The (subject, task) folders a profile writes, in order."""
    check_profile(profile)
    tiny = profile == "tiny"
    healthy = FULL_HEALTHY[:4] if tiny else FULL_HEALTHY
    patients = ["P01", "P04"] if tiny else FULL_PATIENTS
    out: list[tuple[str, TaskName]] = []
    for s in healthy:
        for m in MOVEMENTS:
            for side in SIDES:
                if (s, m, side) not in _HEALTHY_MISSING:
                    out.append((s, TaskName(m, side)))
        for m in MOVEMENTS:
            for side in SIDES:
                out.append((s, TaskName(m, side, "LnFwr")))
                if tiny:
                    continue
                if m == "Fwr_Bck" and s in _TRROT:
                    out.append((s, TaskName(m, side, "TrRot")))
                if m == "Sd2Sd_Bck" and s in _SHELEV:
                    out.append((s, TaskName(m, side, "ShElev")))
    for s in patients:
        for m in MOVEMENTS:
            for side in SIDES:
                if (s, m, side) in _PATIENT_MISSING:
                    continue
                if (s, m, side) in _PATIENT_REPEATED:
                    out.extend([(s, TaskName(m, side, None, 1)), (s, TaskName(m, side, None, 2))])
                else:
                    out.append((s, TaskName(m, side)))
    return out
