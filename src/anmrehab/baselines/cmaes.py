"""CMA-ES (pycma) on the same output as the ANM: control points of the output sequences.

The search space is G × ``n_controls`` normalised control points in [0, 1]
(:mod:`anmrehab.baselines.controls`), linearly interpolated to the task's ``n_out`` samples and
mapped onto ``output_bounds``: motor angles on the arm, coordinates on a Cartesian task. pycma
keeps the samples inside [0, 1] with its default boundary handling (``BoundTransform``).

**Randomness.** pycma draws from NumPy's *global* RNG (``np.random.randn``, seeded by
``np.random.seed`` from its ``seed`` option). We never let it: its ``randn`` option is a
Generator of our own, seeded from the ``rng`` passed to :meth:`CMAES.run`, and its ``seed`` is
NaN so it never calls ``np.random.seed``. As a second guard, every call into pycma runs with the
global state swapped for a private one (also seeded from ``rng``) and swapped back afterwards,
so whatever pycma might draw globally is deterministic and the caller's global state is never
changed (a test checks ``np.random.get_state()``).

**Defaults.** x0 = 0.5 (the middle of every range), σ0 = 0.3 (pycma's advice: about a quarter
to a third of the range), pycma's default population (4 + ⌊3 ln n⌋ = 14 for n = 32). The last
generation is cut to the remaining budget (those evaluations are not told to pycma). If pycma
stops early (its own termination criteria), it restarts from the best solution with σ0.

**Warm start.** The carried best solution is the new mean, with σ0 = ``sigma0_warm``; it is
evaluated on the new task first (the carry-over).
"""

from __future__ import annotations

import contextlib
import warnings
from dataclasses import dataclass

import numpy as np

from anmrehab.baselines.base import (
    LEARNER,
    Evaluator,
    History,
    Timer,
    check_run_args,
    finish,
    register,
)
from anmrehab.baselines.controls import (
    DEFAULT_CONTROLS,
    check_controls,
    decode_controls,
    interpolation_matrix,
)
from anmrehab.errors import MissingExtraError, OptionError

__all__ = ["CMAES", "isolated_global_rng", "require_cma"]


def _cma():
    # pycma is a dependency of anmrehab, imported here only because its import takes a second
    try:
        import cma
    except ImportError:
        raise MissingExtraError(
            "the CMA-ES baseline needs pycma, a dependency of anmrehab that is missing here; "
            "install it with pip install cma (or reinstall anmrehab)"
        ) from None
    return cma


def require_cma() -> None:
    """Check, before any work, that pycma can be imported (:class:`MissingExtraError`)."""
    _cma()


class _Randn:
    """pycma's ``randn(*shape)`` from a numpy Generator (picklable, unlike a lambda)."""

    def __init__(self, gen: np.random.Generator):
        self.gen = gen

    def __call__(self, *shape):
        return self.gen.standard_normal(shape)


class _GlobalState:
    def __init__(self, seed: int):
        self.state = np.random.RandomState(seed).get_state()


@contextlib.contextmanager
def isolated_global_rng(holder: _GlobalState):
    """Run the block with NumPy's global RNG swapped for ``holder``'s private state."""
    saved = np.random.get_state()  # noqa: NPY002 (the point: guard the global state)
    np.random.set_state(holder.state)  # noqa: NPY002
    try:
        yield
    finally:
        holder.state = np.random.get_state()  # noqa: NPY002
        np.random.set_state(saved)  # noqa: NPY002


@register("cmaes", label="CMA-ES", colour="#1f77b4", cost_per_eval=0.3, extra="cma")
@dataclass(frozen=True)
class CMAES:
    """CMA-ES on control points (see the module docstring)."""

    n_controls: int = DEFAULT_CONTROLS
    sigma0: float = 0.3
    sigma0_warm: float = 0.1
    x0: float = 0.5
    popsize: int | None = None

    kind = LEARNER
    require = staticmethod(require_cma)  # its extra, checked before any work

    def __post_init__(self):
        check_controls(self.n_controls)
        for name in ("sigma0", "sigma0_warm"):
            if not 0 < getattr(self, name) <= 1:
                raise OptionError(f"cmaes: {name} must be in (0, 1], got {getattr(self, name)!r}")
        if not 0 <= self.x0 <= 1:
            raise OptionError(f"cmaes: x0 must be in [0, 1], got {self.x0!r}")
        if self.popsize is not None and self.popsize < 2:
            raise OptionError(f"cmaes: popsize must be ≥ 2, got {self.popsize!r}")

    def run(self, task, budget, rng, *, start: History | None = None) -> History:
        check_run_args(self, task, budget, rng, start)
        cma = _cma()
        ev = Evaluator(task, budget)
        g, k = int(ev.n_groups), self.n_controls
        bounds = np.asarray(ev.output_bounds, float)
        w = interpolation_matrix(k, int(ev.n_out))
        seed = int(rng.integers(0, 2**32))
        randn = _Randn(np.random.Generator(np.random.PCG64(seed)))
        private = _GlobalState(seed)
        opts = {"bounds": [0.0, 1.0], "verbose": -9, "seed": np.nan, "randn": randn}
        if self.popsize is not None:
            opts["popsize"] = int(self.popsize)

        def decode(x):
            return decode_controls(np.reshape(x, (g, k)), bounds, w)

        def strategy(mean, sigma):
            with isolated_global_rng(private), warnings.catch_warnings():
                warnings.simplefilter("ignore")
                return cma.CMAEvolutionStrategy(np.asarray(mean, float), sigma, dict(opts))

        restarts = 0
        with Timer() as timer:
            if start is None:
                best_x, best_fit = np.full(g * k, self.x0), np.inf
                es = strategy(best_x, self.sigma0)
            else:
                best_x = np.asarray(start.state["best"], float).ravel().copy()
                best_fit = ev.carry(lambda: ev.fitness(decode(best_x)))
                es = strategy(best_x, self.sigma0_warm)
            popsize = int(es.popsize)
            while ev.remaining > 0:
                with isolated_global_rng(private), warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    xs = es.ask()
                n = min(len(xs), ev.remaining)
                fits = [ev.fitness(decode(x)) for x in xs[:n]]
                for x, f in zip(xs[:n], fits):
                    if f < best_fit:
                        best_x, best_fit = np.clip(np.asarray(x, float), 0, 1), f
                if n < len(xs):
                    break
                with isolated_global_rng(private), warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    es.tell(xs, fits)
                    stop = es.stop()
                if stop and ev.remaining > 0:
                    restarts += 1
                    es = strategy(best_x, self.sigma0)
            seqs = decode(best_x)
            output = ev.output(seqs)
        end = {"best": best_x.reshape(g, k).copy(), "fitness": float(best_fit)}
        info = {"cma_seed": seed, "popsize": popsize, "restarts": restarts}
        return finish(self, ev, timer, output, seqs, state=end, info=info)
