"""The line that says a result was made from synthetic data: :func:`banner`.

A module of its own (the standard library only), so that every report that may be made from
the synthetic TRSP stand-in (the Toronto reproduction, the comparison, a plan) can say so
without importing the dataset's readers.
"""

from __future__ import annotations

__all__ = ["banner"]


def banner(info: dict) -> str | None:
    """The one line that says the data is synthetic (None for real data); ``info`` holds
    ``synthetic`` and ``synthetic_info`` (the stand-in's ``SYNTHETIC.json``: seed, profile,
    generator version)."""
    if not info.get("synthetic"):
        return None
    si = info.get("synthetic_info") or {}
    bits = ", ".join(f"{k} {si[k]}" for k in ("seed", "profile", "generator_version") if k in si)
    return (
        f"SYNTHETIC DATA: a synthetic stand-in for the TRSP recordings ({bits}); these "
        f"results say nothing about real people"
    )
