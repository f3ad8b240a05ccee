"""Two-level evolution: elitism, schedule, determinism, spike cache, task switching."""

import itertools
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from anmrehab.anm import ANM, ANMParams
from anmrehab.anm.evolution import level_of
from anmrehab.errors import OptionError

from .conftest import ToyTask, reach


def test_best_fitness_never_rises(toy_task, small_params):
    anm = ANM(toy_task, small_params, seed=3)
    hist = anm.run(40)
    assert len(hist) == 40
    assert all(b <= a for a, b in itertools.pairwise(hist))
    assert hist[-1] < hist[0]  # and it learns something even at this size


def test_elite_fitness_is_the_elites_real_fitness(toy_task, small_params):
    anm = ANM(toy_task, small_params, seed=5)
    anm.run(20)
    assert anm.task.fitness(anm.best_sequences()) == anm.state.elite_fitness


def test_block_schedule(toy_task, small_params):
    anm = ANM(toy_task, small_params, seed=0)
    anm.run(12)
    b = small_params.block
    assert anm.state.history_level == [level_of(c, b) for c in range(12)]
    assert anm.state.history_level[:4] == ["cytoskeletal"] * 4
    assert anm.state.history_level[4:8] == ["reference"] * 4


def test_reference_cycles_change_only_masks(toy_task, small_params):
    anm = ANM(toy_task, small_params, seed=0)
    anm.run(small_params.block)  # a whole cytoskeletal block
    genome = anm.state.genome.copy()
    elite = anm.state.elite.copy()
    anm.run(small_params.block)  # a whole reference block
    assert anm.state.genome.equal(genome) and anm.state.elite.equal(elite)


def test_same_seed_same_history_different_seed_differs(toy_task, small_params):
    a = ANM(toy_task, small_params, seed=11).run(30)
    b = ANM(toy_task, small_params, seed=11).run(30)
    c = ANM(toy_task, small_params, seed=12).run(30)
    assert a == b
    assert a != c


def test_same_seed_same_history_in_a_new_process(toy_task, small_params):
    here = ANM(toy_task, small_params, seed=21).run(25)
    code = textwrap.dedent("""
        import json, sys
        sys.path.insert(0, {tests!r})
        from anm.conftest import ToyTask, reach
        from anmrehab.anm import ANM, ANMParams
        p = ANMParams(n_subnets=4, neurons_per_subnet=6, n_high_level=4, block=4)
        print(json.dumps(ANM(ToyTask(reach()), p, seed=21).run(25)))
    """).format(tests=str(__import__("pathlib").Path(__file__).parents[1]))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    import json

    assert json.loads(out.stdout) == here


def test_spike_cache_changes_nothing(toy_task, small_params):
    cached = ANM(toy_task, small_params, seed=4).run(40)
    uncached = ANM(toy_task, small_params, seed=4, use_cache=False).run(40)
    assert cached == uncached


def test_parallel_kernel_changes_nothing(toy_task, small_params):
    serial = ANM(toy_task, small_params, seed=8).run(20)
    parallel = ANM(toy_task, small_params, seed=8, parallel=True).run(20)
    assert serial == parallel


def test_global_rng_untouched(toy_task, small_params):
    np.random.seed(99)  # noqa: NPY002 - the legacy global RNG is what must stay untouched
    before = np.random.get_state()  # noqa: NPY002
    ANM(toy_task, small_params, seed=1).run(10)
    after = np.random.get_state()  # noqa: NPY002
    assert before[0] == after[0] and np.array_equal(before[1], after[1])
    assert before[2:] == after[2:]  # position, Gaussian cache


def test_switching_task_re_evaluates_the_elite(small_params):
    src = ToyTask(reach())
    dst = ToyTask(reach(amp=0.1, phase=0.5), inp=reach())
    anm = ANM(src, small_params, seed=2)
    anm.run(20)
    carry = anm.set_task(dst)
    assert carry == dst.fitness(anm.best_sequences())
    assert anm.state.carry_over == [(20, carry)]
    anm.run(4)
    assert anm.state.cycle == 24  # the counter carries on
    assert anm.state.history_fitness[-1] <= carry


def test_switching_input_re_simulates(small_params):
    src = ToyTask(reach())
    anm = ANM(src, small_params, seed=2)
    anm.run(8)
    moved = ToyTask(reach(), inp=reach()[::-1].copy())
    anm.set_task(moved)
    fresh = anm.state.raster.copy()
    anm._simulate(np.ones(fresh.shape[:2], bool))
    assert np.array_equal(fresh, anm.state.raster)  # the cache fits the new input


def test_bad_arguments(toy_task):
    with pytest.raises(OptionError, match="Generator"):
        ANM(toy_task, ANMParams(neurons_per_subnet=6))
    with pytest.raises(OptionError, match="equal groups"):
        ANM(toy_task, ANMParams(neurons_per_subnet=32), seed=0)
    with pytest.raises(OptionError, match="seed"):
        ANM(toy_task, ANMParams(neurons_per_subnet=6), seed=-1)
    with pytest.raises(OptionError, match="did you mean"):
        ANMParams(silent="rests")


def test_reference_block_sets_the_share_of_reference_cycles():
    assert [level_of(c, 3, 1) for c in range(8)] == ["cytoskeletal"] * 3 + ["reference"] + [
        "cytoskeletal"
    ] * 3 + ["reference"]
    assert {level_of(c, 4, 0) for c in range(50)} == {"cytoskeletal"}
    assert [level_of(c, 2) for c in range(5)] == [level_of(c, 2, 2) for c in range(5)]


class _Counting:
    """A task seen through a counter of fitness calls."""

    def __init__(self, task):
        self._task, self.calls = task, 0

    def __getattr__(self, name):
        return getattr(self._task, name)

    def fitness(self, seqs):
        self.calls += 1
        return self._task.fitness(seqs)


def test_skip_repeats_saves_evaluations_and_changes_no_cycle(toy_task, small_params):
    runs = {}
    for skip in (False, True):
        task = _Counting(toy_task)
        p = small_params.replace(skip_repeats=skip, decode="time", n_controls=4)
        anm = ANM(task, p, seed=3)
        anm.run(24)
        runs[skip] = (anm.state.history_fitness, task.calls)
    assert runs[True][0] == runs[False][0]  # the same best DTW after every cycle
    per_cycle = small_params.n_subnets  # = n_high_level in small_params
    assert runs[False][1] == 24 * per_cycle
    # at least the unmutated copy of the elite is not scored again after the first cycle
    assert runs[True][1] <= 24 * per_cycle - 23
