"""A digest of whole learning runs: what must not change when the learner only gets faster.

Each run below is learned from a fixed seed and hashed whole: the best DTW after every cycle
and its level, the carry-over DTWs, the elite (genome, spike trains, fitness), the best mask and
the masks, every subnet's genome and spike cache, the generator's state and the learned output
(floats by their exact bits). The runs cover the paper's configuration on arm tasks under the
three decodings, a Cartesian task, other sizes and rule settings (grids of 5 and 12, no
refractory periods, other delays and thresholds), the spike cache off, the parallel kernel,
a task switch with a new input, a checkpoint saved, loaded and resumed, and the ANM behind the
learners' API with a budget and a warm start.

    python scripts/run_digest.py                 # print every run's digest and the total
    python scripts/run_digest.py --check FILE    # compare with a JSON written by --json
    python scripts/run_digest.py --json FILE     # write them

``tests/test_run_digest.py`` holds the digests recorded in ``tests/run_digests.json`` (made
with this script before the learner's kernels were rewritten for speed). Floating-point
results are exact on one machine; another CPU or libm could, in principle, round an ``exp``
differently, which would show here first.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

from anmrehab.anm import ANM, ANMParams
from anmrehab.anm.genome import FIELDS
from anmrehab.anm.params import EARLIER
from anmrehab.arm.movements import world_trajectory
from anmrehab.baselines import make_learner
from anmrehab.tasks import ArmTask, CartesianTask

__all__ = ["RUNS", "digest_state", "run_all"]


# ----------------------------------------------------------------------------- hashing
def _update(h, name: str, value) -> None:
    h.update(name.encode())
    if isinstance(value, np.ndarray):
        a = np.ascontiguousarray(value)
        h.update(f"{a.dtype}{a.shape}".encode())
        h.update(a.tobytes())
    elif isinstance(value, float):
        h.update(float(value).hex().encode())
    else:
        h.update(json.dumps(value, sort_keys=True, default=str).encode())


def digest_state(anm: ANM) -> str:
    """SHA-256 (first 20 hex digits) of everything a run is and learned."""
    st = anm.state
    h = hashlib.sha256()
    for f in FIELDS:
        _update(h, f"genome.{f}", getattr(st.genome, f))
        _update(h, f"elite.{f}", getattr(st.elite, f))
    _update(h, "raster", st.raster)
    _update(h, "elite_raster", st.elite_raster)
    _update(h, "elite_fitness", float(st.elite_fitness))
    _update(h, "masks", st.masks)
    _update(h, "mask", st.mask)
    _update(h, "cycle", int(st.cycle))
    _update(h, "input_lines", st.input_lines)
    _update(h, "history", [float(x).hex() for x in st.history_fitness])
    _update(h, "levels", list(st.history_level))
    _update(h, "carry_over", [[int(c), float(v).hex()] for c, v in st.carry_over])
    _update(h, "rng", st.rng.bit_generator.state)
    if anm.params.shift_steps > 0:  # (hashed only where they can differ from 0)
        _update(h, "offset", st.offset)
        _update(h, "elite_offset", st.elite_offset)
    _update(h, "output", np.asarray(anm.best_output(), np.float64))
    return h.hexdigest()[:20]


def _digest_history(hist) -> str:
    h = hashlib.sha256()
    _update(h, "best", [float(x).hex() for x in hist.best])
    _update(h, "output", np.asarray(hist.output, np.float64))
    _update(h, "carry_over", None if hist.carry_over is None else float(hist.carry_over).hex())
    _update(h, "n_evals", int(hist.n_evals))
    _update(h, "info", {k: v for k, v in hist.info.items() if k != "unreachable"})
    if hist.state is not None:
        st = hist.state
        _update(h, "state.history", [float(x).hex() for x in st.history_fitness])
        _update(h, "state.elite", st.elite.ctype)
        _update(h, "state.raster", st.raster)
    return h.hexdigest()[:20]


# ----------------------------------------------------------------------------- tasks
def arm(combo: str, target: str | None = None) -> ArmTask:
    inp = world_trajectory(combo)
    tgt = world_trajectory(target or combo)
    return ArmTask(inp.points, tgt.points, name=f"{combo}->{target or combo}")


def cartesian(n: int = 40, phase: float = 0.0) -> CartesianTask:
    t = np.linspace(0.0, 1.0, n)
    inp = np.stack([0.3 * np.sin(np.pi * t), 0.1 * t, 0.05 * np.cos(3 * t)], axis=1)
    tgt = np.stack(
        [0.25 * np.sin(np.pi * t + phase), 0.15 * t**2, 0.05 * np.cos(2 * t + phase)], axis=1
    )
    bounds = np.array([[-0.5, -0.3, -0.3], [0.5, 0.5, 0.3]])
    return CartesianTask(inp, tgt, bounds, name=f"curve{n}")


# ----------------------------------------------------------------------------- runs
#: The runs were recorded before the sample-and-hold decoding and the timing class: they keep
#: those off (the earlier defaults), and ``new/...`` runs the defaults of today.
P = ANMParams(**EARLIER)
NEW = ANMParams()


def _plain(task, params, seed, cycles, **kw):
    anm = ANM(task, params, seed=seed, **kw)
    anm.run(cycles)
    return digest_state(anm)


def _switch(seed):
    anm = ANM(arm("shrug+up-lift"), P, seed=seed)
    anm.run(120)
    anm.set_task(arm("swing+side-lift", "side-lift"))
    anm.run(120)
    anm.set_task(arm("swing+side-lift", "swing"))  # same input: no re-simulation
    anm.run(60)
    return digest_state(anm)


def _resume(seed, params=P):
    task = arm("swing+up-lift")
    with tempfile.TemporaryDirectory() as tmp:
        first = ANM(task, params, seed=seed)
        first.run(150)
        path = Path(tmp) / "c.npz"
        first.save(path)
        resumed = ANM.load(path, task, params)
        resumed.run(150)
        return digest_state(resumed)


def _learner(seed, kind):
    rng = np.random.default_rng(seed)
    task = arm("side-lift") if kind == "arm" else cartesian(30)
    anm = make_learner("anm", params=P)
    first = anm.run(task, 800, rng)
    second_task = arm("up-lift") if kind == "arm" else cartesian(30, phase=0.4)
    second = anm.run(second_task, 400, np.random.default_rng(seed + 1), start=first)
    return _digest_history(first) + "+" + _digest_history(second)


def _grid(g):
    return P.replace(grid=g, n_readin=min(8, g * g // 3), n_readout=min(4, g * g // 4))


#: name → a function of no argument returning the run's digest.
RUNS = {
    **{
        f"arm/{combo}/{decode}": (
            lambda combo=combo, decode=decode: _plain(arm(combo), P.replace(decode=decode), 3, 300)
        )
        for combo in ("shrug", "shrug+swing+side-lift+up-lift", "side-lift+up-lift")
        for decode in ("time", "index", "controls")
    },
    "arm/smooth-top-random-mask": lambda: _plain(
        arm("swing"),
        P.replace(control_interp="smooth", silent="top", initial_mask="random"),
        4,
        300,
    ),
    "cartesian/33": lambda: _plain(cartesian(), P.replace(neurons_per_subnet=33), 5, 300),
    "cartesian/100-points": lambda: _plain(
        cartesian(100), P.replace(neurons_per_subnet=33), 6, 150
    ),
    "rules/no-refractory": lambda: _plain(
        arm("swing"), P.replace(refractory_site=0, refractory_neuron=0), 7, 200
    ),
    "rules/long-refractory": lambda: _plain(
        arm("swing"), P.replace(refractory_site=20, refractory_neuron=9), 7, 200
    ),
    "rules/delays-thresholds": lambda: _plain(
        arm("up-lift"),
        P.replace(delays=(1, 4, 2), energies=(1, 3, 2), thresholds=(2, 3, 1), delta_in=3),
        8,
        200,
    ),
    "rules/zero-energy-dense-maps": lambda: _plain(
        arm("up-lift"), P.replace(energies=(0, 2, 0), p_map=0.6, p_empty=0.3), 8, 200
    ),
    "size/grid5": lambda: _plain(arm("shrug"), _grid(5), 9, 200),
    "size/grid12": lambda: _plain(arm("shrug"), _grid(12), 9, 120),
    "size/2x16": lambda: _plain(
        arm("shrug+swing"), P.replace(n_subnets=2, neurons_per_subnet=16, n_high_level=3), 10, 200
    ),
    "size/16x64": lambda: _plain(
        arm("shrug+swing"), P.replace(n_subnets=16, neurons_per_subnet=64), 10, 100
    ),
    "evolution/variants": lambda: _plain(
        arm("side-lift"),
        P.replace(p_neuron_mutation=1.0, reference_block=None, skip_repeats=False, block=5),
        11,
        200,
    ),
    "evolution/rare-mutation": lambda: _plain(
        arm("side-lift"), P.replace(p_neuron_mutation=0.05, p_mask_flip=0.2), 11, 200
    ),
    "cache-off": lambda: _plain(arm("shrug+up-lift"), P, 12, 100, use_cache=False),
    "parallel": lambda: _plain(arm("shrug+up-lift"), P, 12, 100, parallel=True),
    "switch": lambda: _switch(13),
    "resume": lambda: _resume(14),
    "learner/arm": lambda: _learner(15, "arm"),
    "learner/cartesian": lambda: _learner(16, "cartesian"),
    "new/arm": lambda: _plain(arm("shrug+swing+side-lift+up-lift"), NEW, 17, 300),
    "new/cartesian": lambda: _plain(cartesian(), NEW.replace(neurons_per_subnet=33), 18, 300),
    "new/cache-off": lambda: _plain(arm("shrug+up-lift"), NEW, 19, 150, use_cache=False),
    "new/resume": lambda: _resume(20, NEW),
}


def run_all(names=None) -> dict[str, str]:
    """``{run name: digest}`` for ``names`` (default every run), and ``"total"``."""
    out = {name: RUNS[name]() for name in (names or RUNS)}
    total = hashlib.sha256(json.dumps(out, sort_keys=True).encode()).hexdigest()[:20]
    return {**out, "total": total}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", help="write the digests to this file")
    ap.add_argument("--check", help="compare with the digests in this file")
    args = ap.parse_args()
    got = run_all()
    for k, v in got.items():
        print(f"{v}  {k}")
    if args.json:
        Path(args.json).write_text(json.dumps(got, indent=2) + "\n")
    if args.check:
        want = json.loads(Path(args.check).read_text())
        bad = [k for k in want if got.get(k) != want[k]]
        if bad:
            print(f"DIFFERENT: {', '.join(bad)}")
            return 1
        print(f"all {len(want)} digests identical")
    return 0


if __name__ == "__main__":
    sys.exit(main())
