"""anmrehab: the artificial neuromolecular (ANM) system for robot-assisted rehabilitation.

An open implementation of Chen & Cheng, "Application of Artificial Neuromolecular System in
Robotic Arm Control to Assist Progressive Rehabilitation for Upper Extremity Stroke Patients",
*Actuators* 2024, 13(9), 362.
"""

from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from anmrehab.caches import ensure_writable_caches

ensure_writable_caches(Path(__file__).parent)  # before any module imports numba or matplotlib

try:
    __version__ = version("anmrehab")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+unknown"

__all__ = ["__version__"]
