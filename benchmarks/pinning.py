"""Pinning a benchmark process to one core (shared by the benchmarks that time one core).

Imports nothing of anmrehab, so that ``bench_speedup.py``'s children can run it against any
revision's sources."""

from __future__ import annotations

import os


def pin_one_core() -> str:
    """Pin this process to its first allowed core; say whether that worked."""
    try:
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
        return "pinned to one core"
    except (AttributeError, OSError):
        return "not pinned"
