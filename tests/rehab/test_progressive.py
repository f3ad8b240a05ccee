"""Progressive learning: stage interpolation, budgets, the stopping rule, and staged learning
on one ANM (carry-over at every stage start, stage inputs, the cycle counter carrying on)."""

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from anmrehab.anm import ANM, ANMParams
from anmrehab.errors import OptionError, ShapeError
from anmrehab.rehab.progressive import (
    STAGE_INPUTS,
    StopRule,
    interpolate_stages,
    run_progressive,
    split_budget,
    stage_names,
    stage_weights,
)
from anmrehab.tasks import CARTESIAN_RANGE, CartesianTask, OutputRange

SMALL = ANMParams(n_subnets=4, neurons_per_subnet=9, n_high_level=4, block=4)


def reach(n=30, depth=0.3, lean=0.0):
    """A forward reach out and back, optionally with a dip (a compensatory movement)."""
    s = np.sin(np.linspace(0, np.pi, n))
    return np.stack([0.1 * s, -0.05 * lean * s, -0.5 + depth * s], axis=1)


COMP, NORMAL = reach(depth=0.2, lean=1.0), reach(depth=0.3)
BOUNDS = np.array([[-0.1, -0.2, -0.6], [0.3, 0.1, -0.1]])


def test_weights_and_names():
    assert np.allclose(stage_weights(2), [1 / 3, 2 / 3, 1])
    assert stage_names(2) == ["path1", "path2", "normal"]
    assert stage_weights(0).tolist() == [1.0] and stage_names(0) == ["normal"]
    with pytest.raises(OptionError):
        stage_weights(-1)


@pytest.mark.parametrize("k", [0, 1, 2, 5])
def test_interpolation_endpoints_and_linearity(k):
    stages = interpolate_stages(COMP, NORMAL, k)
    assert len(stages) == k + 1
    assert np.array_equal(stages[-1], NORMAL)  # the last target is the normal movement exactly
    w = stage_weights(k)
    for j, path in enumerate(stages):
        assert np.allclose(path, COMP + w[j] * (NORMAL - COMP), atol=1e-15)
    # equally spaced: consecutive stages differ by the same step
    steps = [b - a for a, b in zip([COMP, *stages[:-1]], stages)]
    assert all(np.allclose(s, steps[0]) for s in steps)


def test_interpolation_needs_equal_lengths():
    with pytest.raises(ShapeError, match="same length"):
        interpolate_stages(COMP, NORMAL[:20], 2)


def test_split_budget():
    assert split_budget(10, 3) == [3, 3, 4]
    assert split_budget(9, 3) == [3, 3, 3]
    assert sum(split_budget(800, 3)) == 800
    with pytest.raises(OptionError, match="at least 3"):
        split_budget(2, 3)


def test_stop_rule_example_and_validation():
    rule = StopRule(patience=3, min_improvement=0.1, max_cycles=20)
    h = [10, 9, 5, 5, 4.8, 4.7, 4.6, 4.6]
    # cycle 6: 4.7 vs 5 three cycles before, a 6 % gain ≤ 10 %: stop
    assert rule.length(h) == (6, "no_improvement")
    assert not rule.should_stop(h[:5]) and rule.should_stop(h[:6])
    assert StopRule(3, 0.0, 5).length([5, 4, 3, 2, 1, 0.5]) == (5, "max_cycles")
    assert StopRule(3, 0.0, 50).length([5, 4, 3]) == (3, "history_end")
    for bad in ({"patience": 0}, {"min_improvement": 1.0}, {"patience": 10, "max_cycles": 10}):
        with pytest.raises(OptionError):
            StopRule(**bad)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(0, 1), min_size=1, max_size=60), st.integers(1, 8),
       st.floats(0, 0.5), st.integers(2, 70))  # fmt: skip
def test_stop_rule_online_equals_post_hoc(drops, patience, tol, cap):
    if cap <= patience:
        cap = patience + 1
    h = list(np.cumsum(-np.asarray(drops) * 0.1) + 10.0)  # a best-so-far history
    rule = StopRule(patience, tol, cap)
    online = next((c for c in range(1, len(h) + 1) if rule.should_stop(h[:c])), None)
    length, why = rule.length(h)
    if online is None:
        assert why == "history_end" and length == len(h)
    else:
        assert length == online and why == rule.reason(h[:online])


def _run(stage_input, **kw):
    kw.setdefault("cycles", 12)
    return run_progressive(COMP, NORMAL, bounds=BOUNDS, k=2, stage_input=stage_input,
                           params=SMALL, seed=3, **kw)  # fmt: skip


@pytest.mark.parametrize("stage_input", STAGE_INPUTS)
def test_staged_learning_records_carry_over_and_inputs(stage_input):
    res = _run(stage_input)
    s = res.stages
    assert [x.name for x in s] == ["path1", "path2", "normal"]
    assert [x.cycles for x in s] == [4, 4, 4] and res.total_cycles == 12
    # the cycle counter carries on over stages, and a carry-over is recorded at every switch
    assert [x.start_cycle for x in s] == [0, 4, 8]
    assert s[0].carry_over is None
    assert [c for c, _ in res.anm.state.carry_over] == [4, 8]
    assert [x.carry_over for x in s[1:]] == [v for _, v in res.anm.state.carry_over]
    assert len(res.anm.state.history_fitness) == 12
    assert np.array_equal(s[0].input, COMP) and np.array_equal(s[-1].target, NORMAL)
    for prev, cur in itertools.pairwise(s):
        expected = {"previous_output": prev.learned, "compensatory": COMP,
                    "previous_target": prev.target}[stage_input]  # fmt: skip
        assert np.array_equal(cur.input, expected)
        # the carry-over is the previous elite's DTW on the new stage before any cycle, so
        # the first cycle can only improve on it
        assert cur.first <= cur.carry_over
    assert res.final_dtw == s[-1].final and np.all(np.diff(s[-1].history) <= 0)


def test_carry_over_equals_the_elite_on_the_new_task():
    res = _run("compensatory")
    # replay: the same learner after stage 1, switched by hand, gives the same carry-over;
    # every stage has the run's one range, the default resolved over both movements
    rng_ = OutputRange.parse(CARTESIAN_RANGE).resolve([COMP, NORMAL])
    stages = interpolate_stages(COMP, NORMAL, 2)
    anm = ANM(CartesianTask(COMP, stages[0], BOUNDS, output_range=rng_), SMALL, seed=3)
    anm.run(4)
    carry = anm.set_task(CartesianTask(COMP, stages[1], BOUNDS, output_range=rng_))
    assert carry == res.stages[1].carry_over


def test_deterministic_and_warm_start():
    a, b = _run("previous_output"), _run("previous_output")
    assert [x.final for x in a.stages] == [x.final for x in b.stages]
    warm = ANM(CartesianTask(COMP, NORMAL, BOUNDS), SMALL, seed=1)
    warm.run(5)
    res = run_progressive(COMP, NORMAL, bounds=BOUNDS, k=1, cycles=[3, 3], anm=warm)
    assert res.stages[0].carry_over is not None and res.stages[0].start_cycle == 5
    assert len(res.anm.state.carry_over) == 2


def test_until_no_improvement_stops_each_stage_by_the_rule():
    rule = StopRule(patience=3, min_improvement=0.01, max_cycles=10)
    res = _run("previous_output", cycles=None, stop=rule)
    for s in res.stages:
        assert s.stopped in ("no_improvement", "max_cycles") and 4 <= s.cycles <= 10
        assert rule.length(s.history) == (s.cycles, s.stopped)  # online = post hoc


def test_bad_arguments():
    with pytest.raises(OptionError, match="did you mean 'compensatory'"):
        _run("compensatry")
    with pytest.raises(OptionError, match="either cycles"):
        _run("previous_output", stop=StopRule())
    with pytest.raises(OptionError, match="give 3 stage cycle counts"):
        _run("previous_output", cycles=[1, 2])
    with pytest.raises(OptionError, match="integer ≥ 0"):
        run_progressive(COMP, NORMAL, bounds=BOUNDS, k=-1, cycles=3, params=SMALL, seed=0)
