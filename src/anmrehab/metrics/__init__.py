"""Metrics of §3: DTW (Eq. 3, exact by default, FastDTW as an approximate option), the
improvement rate (Eq. 4), R², and the best-constant baseline.

See docs/metrics.md.
"""

from anmrehab.metrics.dtw import (
    check_dtw_range,
    dtw,
    dtw3,
    dtw_axis,
    dtw_axis_reference,
    dtw_many,
)
from anmrehab.metrics.fast import fastdtw_build, fastdtw_distance
from anmrehab.metrics.scores import best_constant, best_constant_dtw, improvement_rate, r2_score

__all__ = [
    "best_constant",
    "best_constant_dtw",
    "check_dtw_range",
    "dtw",
    "dtw3",
    "dtw_axis",
    "dtw_axis_reference",
    "dtw_many",
    "fastdtw_build",
    "fastdtw_distance",
    "improvement_rate",
    "r2_score",
]
