"""What the machine has, and checks of a job against it: memory, cores and time.

- :func:`available_memory`: the memory free for new work now (Linux: ``MemAvailable`` of
  ``/proc/meminfo``; elsewhere the physical memory).
- :func:`check_memory`: refuse, before any array is made, a job whose estimated size (from
  its parameters, e.g. :func:`anmrehab.anm.memory.memory_estimate`) does not fit.
- :func:`cap_workers`: no more local worker processes than cores; more would only compete.
- :func:`check_time`: refuse, before it starts, work estimated to take hours, unless the
  user goes ahead (``--yes``).
"""

from __future__ import annotations

import os
import warnings

from anmrehab.errors import OptionError
from anmrehab.schema.limits import LONG_WORK_H

__all__ = [
    "LONG_WORK_S",
    "PROCESS_BYTES",
    "available_cores",
    "available_memory",
    "cap_workers",
    "check_memory",
    "check_time",
    "duration",
]

#: What one Python process of this package takes before its arrays (interpreter, NumPy,
#: numba, MuJoCo), added to every estimate.
PROCESS_BYTES = 300 * 2**20


def available_cores() -> int:
    """Cores this process may run on (its CPU affinity where the OS tells it)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def available_memory() -> int | None:
    """Bytes of memory available for new work (None if the system does not say)."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):  # pragma: no cover
        return None


def gib(n: float) -> str:
    """Bytes as a short human figure: ``47.7 GiB``, ``12 MiB``."""
    for unit, size in (("TiB", 2**40), ("GiB", 2**30), ("MiB", 2**20)):
        if n >= size:
            return f"{n / size:,.1f} {unit}"
    return f"{n / 1024:,.0f} KiB"


def check_memory(parts: dict[str, int], *, what: str, fix: str, processes: int = 1) -> int:
    """Refuse a job of ``processes`` processes, each needing the arrays ``parts`` (bytes per
    part), that would not fit in the memory available; return the total it needs.

    The error names the estimate, its largest part, what the machine has and ``fix``.
    """
    per_process = sum(parts.values()) + PROCESS_BYTES
    need = per_process * max(1, int(processes))
    have = available_memory()
    if have is not None and need > have:
        part, size = max(parts.items(), key=lambda kv: kv[1])
        each = f" ({processes} processes of {gib(per_process)})" if processes > 1 else ""
        raise OptionError(
            f"{what} needs about {gib(need)} of memory{each}, most of it for the {part} "
            f"({gib(size)}), and this machine has {gib(have)} available; {fix}"
        )
    return need


def cap_workers(workers: int, *, option: str = "--workers") -> int:
    """``workers``, at most :func:`available_cores` (with a warning when it is lowered)."""
    cores = available_cores()
    if workers > cores:
        warnings.warn(
            f"{option} {workers}: this machine has {cores} core{'s' if cores > 1 else ''}; "
            f"using {cores} worker process{'es' if cores > 1 else ''} (more would only compete "
            f"for them)",
            stacklevel=2,
        )
        return cores
    return workers


#: Work estimated to take longer than this is refused unless the caller goes ahead (``--yes``).
LONG_WORK_S = LONG_WORK_H * 3600.0


def duration(seconds: float) -> str:
    """A duration as people say it: ``40 s``, ``12 minutes``, ``3.2 hours``, ``7 days``."""
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.0f} minutes"
    if seconds < 2 * 86400:
        return f"{seconds / 3600:.1f} hours"
    if seconds < 730 * 86400:
        return f"{seconds / 86400:,.0f} days"
    years = seconds / (365.25 * 86400)
    return f"{years:,.0f} years" if years < 1e6 else f"{years:.1e} years"


def check_time(seconds: float, *, what: str, basis: str, fix: str, go_ahead: bool) -> None:
    """Refuse work estimated at more than :data:`LONG_WORK_S` unless ``go_ahead`` (``--yes``):
    ``what`` would take about ``seconds`` here (``basis``: how that was estimated)."""
    if seconds > LONG_WORK_S and not go_ahead:
        raise OptionError(
            f"{what} would take about {duration(seconds)} here ({basis}); {fix}, or add --yes "
            f"to go ahead"
        )
