"""Whether a table reproduces the paper's: the checks a verdict is made of.

Only comparable quantities are compared (improvement rates, R², who wins, ranks; never raw DTWs,
whose units differ from the paper's). Every check has three outcomes: it passes, fails, or
cannot decide (``passed`` None), and it decides only where some outcome would be unlikely by
chance (5 %, :data:`ALPHA`):

- :func:`within_spread`: does the paper's single run lie inside the range of our seeds? Were
  the paper's run one more seed of ours, it would in a share (n − 1)/(n + 1) of the rows, n
  our seeds. The check **fails** when fewer rows are inside than chance allows (a one-sided
  binomial test at 5 %), **passes** when at least as many are inside as expected (rounded
  down), and cannot decide in between, or when even no row inside would not be unlikely (too
  few seeds or rows). No check with fewer than 2 seeds.
- :func:`ranks_agree`: the rank correlation (Spearman) of our cells with the paper's, over the
  cells both have. It **passes** at 0.5 or more when so strong an agreement is unlikely by
  chance (one-sided test), **fails** below 0.5, and cannot decide otherwise (3 cells or fewer:
  any order of 3 happens 1 time in 6).
- :func:`same_winner`: does the paper's winner (e.g. TL against no TL) win in our median too?
  It **passes** when it does in more rows than chance explains (a one-sided sign test), **fails**
  in at most half of them, and cannot decide otherwise (4 rows or fewer: even 4 of 4 happens
  1 time in 16).

:func:`verdict` gathers the checks that could be made into a
:class:`~anmrehab.report.verdict.Verdict`, whose status claims no more than they do.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy.stats import binom, spearmanr

from anmrehab.report.verdict import Check, Verdict

__all__ = [
    "ALPHA",
    "MIN_CELLS",
    "MIN_RANK",
    "expected_inside",
    "ranks_agree",
    "same_winner",
    "verdict",
    "within_spread",
]

#: The level of every check's test: an outcome rarer than this by chance decides.
ALPHA = 0.05
#: The rank correlation :func:`ranks_agree` asks for.
MIN_RANK = 0.5
#: At most this many cells, :func:`ranks_agree` cannot decide (1 order in 3! = 6).
MIN_CELLS = 3


def expected_inside(n_seeds: int) -> float:
    """The chance that one more draw lies inside the range of ``n_seeds`` draws."""
    return (n_seeds - 1) / (n_seeds + 1) if n_seeds >= 1 else 0.0


def _pct(x: float) -> str:
    return f"{x:.0f} %"


def within_spread(
    summ: pd.DataFrame, ours: str, paper: str, n_seeds: int, what: str, rows: str = "rows"
) -> Check | None:
    """The paper's ``paper`` column against the range ``ours_min``–``ours_max`` of our seeds."""
    need = {f"{ours}_min", f"{ours}_max", paper}
    if n_seeds < 2 or summ.empty or not need <= set(summ.columns):
        return None
    lo = pd.to_numeric(summ[f"{ours}_min"], errors="coerce")
    hi = pd.to_numeric(summ[f"{ours}_max"], errors="coerce")
    pv = pd.to_numeric(summ[paper], errors="coerce")
    ok = lo.notna() & hi.notna() & pv.notna()
    r = int(ok.sum())
    if r == 0:
        return None
    k = int(((pv >= lo) & (pv <= hi))[ok].sum())
    e = expected_inside(n_seeds)
    p = float(binom.cdf(k, r, e))
    said = (
        f"The paper's {what} lies within the range of our {n_seeds} seeds in {k} of {r} "
        f"{rows}; one more of our seeds would in about {e * r:.0f}"
    )
    if binom.cdf(0, r, e) >= ALPHA:
        return Check(None, said + f": with {n_seeds} seeds and {r} {rows}, too few to tell.")
    if p < ALPHA:
        return Check(False, said + f" (so few by chance: p = {p:.3f}).")
    if k >= math.floor(e * r):
        return Check(True, said + ".")
    return Check(
        None, said + f": fewer, though not so few as to rule out chance (p = {p:.2f}); undecided."
    )


def spearman(a, b) -> float:
    """Spearman's rank correlation of two equal-length sequences (NaN pairs dropped)."""
    x = pd.Series(np.asarray(a, float))
    y = pd.Series(np.asarray(b, float))
    ok = x.notna() & y.notna()
    if ok.sum() < 3:
        return math.nan
    return float(x[ok].rank().corr(y[ok].rank()))


def _ranks_p(a, b) -> float:
    """One-sided p-value of a rank correlation at least as strong as ``a`` and ``b``'s."""
    x, y = np.asarray(a, float), np.asarray(b, float)
    ok = np.isfinite(x) & np.isfinite(y)
    return float(spearmanr(x[ok], y[ok], alternative="greater").pvalue)


def ranks_agree(summ: pd.DataFrame, ours: str, paper: str, what: str) -> Check | None:
    """Our cells ranked against the paper's (see the module docstring)."""
    if summ.empty or ours not in summ or paper not in summ:
        return None
    a = pd.to_numeric(summ[ours], errors="coerce")
    b = pd.to_numeric(summ[paper], errors="coerce")
    n = int((a.notna() & b.notna()).sum())
    rho = spearman(a, b)
    if not math.isfinite(rho):
        return None
    said = (
        f"Ranked over the {n} cells both tables fill, our {what} and the paper's agree with a "
        f"rank correlation of {rho:.2f}"
    )
    if n <= MIN_CELLS:
        return Check(None, said + f": {n} cells are too few to tell.")
    if rho < MIN_RANK:
        return Check(False, said + ".")
    p = _ranks_p(a, b)
    if p < ALPHA:
        return Check(True, said + ".")
    return Check(None, said + f", which chance gives too often (p = {p:.2f}); undecided.")


def same_winner(ours, paper, what: str, rows: str = "rows") -> Check | None:
    """Signs: ``ours`` and ``paper`` are per-row margins (> 0: the first side wins)."""
    a, b = np.asarray(ours, float), np.asarray(paper, float)
    ok = np.isfinite(a) & np.isfinite(b) & (b != 0)
    r = int(ok.sum())
    if r == 0:
        return None
    k = int((np.sign(a[ok]) == np.sign(b[ok])).sum())
    said = f"{what[0].upper()}{what[1:]} as in the paper in {k} of {r} {rows}"
    if 0.5**r >= ALPHA:
        return Check(None, said + f": {r} {rows} are too few to tell.")
    if k <= r / 2:
        return Check(False, said + ".")
    p = float(binom.sf(k - 1, r, 0.5))
    if p < ALPHA:
        return Check(True, said + ".")
    return Check(None, said + f", which chance gives too often (p = {p:.2f}); undecided.")


def verdict(measure: str, *checks: Check | None) -> Verdict:
    """The checks that could be made (``None`` ones are dropped)."""
    return Verdict(measure, tuple(c for c in checks if c is not None))
