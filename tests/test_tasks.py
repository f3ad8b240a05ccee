"""Tasks join the learner to the arm, the data and the metrics."""

import warnings

import numpy as np
import pytest

from anmrehab.anm import EQ1, EQ2, ANMParams
from anmrehab.arm.kinematics import forward
from anmrehab.arm.movements import angle_profiles, world_trajectory
from anmrehab.errors import OptionError, ShapeError
from anmrehab.metrics import best_constant_dtw, dtw3
from anmrehab.tasks import (
    ArmTask,
    CartesianTask,
    OutOfRangeWarning,
    OutputRange,
    make_task,
    resample,
)


def test_arm_task_scores_the_true_angles_as_zero():
    combo = ("swing", "up-lift")
    tr = world_trajectory(combo)
    task = ArmTask(tr, tr)
    seqs = np.ascontiguousarray(angle_profiles(combo).T)
    assert task.n_groups == 4 and task.sigmoid == EQ1 and task.n_out == 50
    assert task.fitness(seqs) == pytest.approx(0.0, abs=1e-9)
    np.testing.assert_allclose(task.output(seqs), forward(angle_profiles(combo)).points, atol=1e-12)
    assert task.fitness(np.zeros((4, 50))) > 0
    assert task.best_constant_dtw() == best_constant_dtw(tr.points)


def test_cartesian_task_outputs_are_the_coordinates():
    t = np.linspace(0, 1, 20)
    tgt = np.stack([t, t**2, np.sin(t)], axis=1)
    task = make_task("cartesian", tgt, tgt)
    assert isinstance(task, CartesianTask) and task.sigmoid == EQ2
    assert task.fitness(np.ascontiguousarray(tgt.T)) == 0.0
    assert np.all(task.output_bounds[:, 0] < tgt.min(axis=0))


def test_out_of_range_target_warns_with_the_range():
    tgt = np.zeros((10, 3))
    tgt[:, 0] = np.linspace(0, 3.0, 10)
    with pytest.warns(OutOfRangeWarning, match="outside what the decoder can produce"):
        make_task("arm", tgt, tgt)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        make_task("cartesian", tgt, tgt)  # default bounds enclose the data


def test_bad_tasks():
    with pytest.raises(OptionError, match="arm"):
        make_task("robot", np.zeros((3, 3)), np.zeros((3, 3)))
    with pytest.raises(ShapeError):
        make_task("arm", np.zeros((3, 2)), np.zeros((3, 3)))
    with pytest.raises(ShapeError):
        CartesianTask(np.zeros((3, 3)), np.zeros((3, 3)), bounds=np.zeros((2, 3)))


# ----------------------------------------------------------------------------- output ranges
def _pair(n=20):
    t = np.linspace(0, 1, n)
    inp = np.stack([0.2 * t, 0.1 * np.sin(np.pi * t), 0.05 * t], axis=1)
    tgt = inp + np.array([0.03, -0.02, 0.01])
    return inp, tgt


DATASET = np.array([[-1.0, -1.0, -1.0], [1.0, 1.0, 1.0]])


def test_output_range_short_forms_round_trip():
    for text in (
        "bounds",
        "box:-0.1,-0.2,-0.3,0.1,0.2,0.3",
        "around:0.25",
        "residual:0.1",
        "residual:0.1,0.2,0.05",
        "around:0.2+in",
        "box:-0.1,-0.2,-0.3,0.1,0.2,0.3+in",
    ):
        r = OutputRange.parse(text)
        assert str(r) == text
        assert OutputRange.from_dict(r.to_dict()) == r
    exact = OutputRange("around").resolve([np.random.default_rng(1).random((5, 3)) / 3])
    assert OutputRange.parse(str(exact)) == exact  # every digit kept
    assert OutputRange.parse("around") == OutputRange("around", margin=0.1)
    assert OutputRange.parse(None) == OutputRange()
    assert OutputRange.parse("residual:0.1,0.2,0.05").radius == (0.1, 0.2, 0.05)


@pytest.mark.parametrize(
    "text, match",
    [
        ("boxed", "did you mean 'box'"),
        ("box:1,2,3", "box:LX,LY,LZ,HX,HY,HZ"),
        ("box:0,0,0,1,1,-1", "hi > lo"),
        ("residual", "residual:R"),
        ("residual:0", "> 0 m"),
        ("residual:a", "residual:R"),
        ("around:-1", "margin must be ≥ 0"),
        ("bounds:3", "write it as bounds"),
        ("residual:0.1+in", "only a box or an around"),
        ("bounds+in", "only a box or an around"),
    ],
)
def test_bad_output_ranges_say_what_to_write(text, match):
    with pytest.raises((OptionError, ShapeError), match=match):
        OutputRange.parse(text)


def test_a_box_spans_the_outputs_but_not_the_input():
    inp, tgt = _pair()
    box = ((-0.1, -0.2, -0.3), (0.4, 0.2, 0.3))
    task = CartesianTask(inp, tgt, DATASET, output_range=OutputRange("box", box=box))
    np.testing.assert_array_equal(task.output_bounds, np.array(box).T)
    np.testing.assert_array_equal(task.input_bounds, DATASET)
    assert task.fitness(np.ascontiguousarray(tgt.T)) == 0.0
    np.testing.assert_array_equal(task.output(tgt.T), tgt)
    # the rest value is the input's start, inside the box
    outside = CartesianTask(inp + 1.5, tgt, 3 * DATASET, output_range=OutputRange("box", box=box))
    assert np.all(outside.rest <= np.array(box[1]))


def test_around_is_a_box_around_input_and_target_and_a_chain_shares_one():
    inp, tgt = _pair()
    task = make_task("cartesian", inp, tgt, bounds=DATASET, output_range="around:0.1")
    both = np.vstack([inp, tgt])
    lo, hi = both.min(0), both.max(0)
    span = hi - lo
    np.testing.assert_allclose(task.output_bounds[:, 0], lo - 0.1 * span)
    np.testing.assert_allclose(task.output_bounds[:, 1], hi + 0.1 * span)
    assert task.output_range.kind == "box"
    # a chain: resolve once over every trajectory, and every task gets the same box
    far = tgt + 0.3
    shared = OutputRange("around").resolve([inp, tgt, far])
    a = CartesianTask(inp, tgt, DATASET, output_range=shared)
    b = CartesianTask(tgt, far, DATASET, output_range=shared)
    np.testing.assert_array_equal(a.output_bounds, b.output_bounds)
    assert a.out_of_range() is None and b.out_of_range() is None
    # an axis that does not move still gets min_span
    flat = np.zeros((5, 3))
    box = np.array(OutputRange("around", margin=0.0, min_span=0.02).resolve([flat]).box)
    np.testing.assert_allclose(box[1] - box[0], 0.02)


def test_residual_adds_a_bounded_residual_to_the_input():
    inp, tgt = _pair(20)
    task = make_task("cartesian", inp, tgt, bounds=DATASET, output_range="residual:0.05")
    np.testing.assert_array_equal(task.output_bounds, [[-0.05, 0.05]] * 3)
    np.testing.assert_array_equal(task.rest, 0.0)  # a silent group follows the input
    zero = np.zeros((3, 20))
    assert task.fitness(zero) == pytest.approx(float(dtw3(inp, tgt)))
    np.testing.assert_allclose(task.output(zero), inp)
    exact = np.ascontiguousarray((tgt - inp).T)
    assert task.fitness(exact) == pytest.approx(0.0, abs=1e-12)
    assert task.out_of_range() is None
    with pytest.warns(OutOfRangeWarning):
        make_task("cartesian", inp, tgt + 0.1, bounds=DATASET, output_range="residual:0.05")


def test_residual_resamples_an_input_of_another_length():
    inp, tgt = _pair(20)
    fine = resample(inp, 39)
    np.testing.assert_allclose(fine[::2], inp, atol=1e-12)
    task = CartesianTask(fine, tgt, DATASET, output_range=OutputRange("residual", radius=0.1))
    np.testing.assert_allclose(task.base, inp, atol=1e-12)


def test_every_learner_gets_the_same_range():
    from anmrehab.baselines import make_learner

    inp, tgt = _pair(20)
    task = make_task("cartesian", inp, tgt, bounds=DATASET, output_range="residual:0.05")
    ident = make_learner("identity").run(task, 1, np.random.default_rng(0))
    assert ident.final == pytest.approx(float(dtw3(inp, tgt)))  # the input, not twice it
    ik = make_learner("ik").run(task, 1, np.random.default_rng(0))
    assert ik.final == pytest.approx(0.0, abs=1e-12)
    small = ANMParams(n_subnets=4, neurons_per_subnet=6, n_high_level=4)
    for name in ("ga", "cmaes", "anm", "random"):
        kw = {"params": small} if name in ("anm", "random") else {}
        h = make_learner(name, **kw).run(task, 24, np.random.default_rng(0))
        assert np.all(np.abs(h.output - inp) <= 0.05 + 1e-12), name
        assert h.final == pytest.approx(float(dtw3(h.output, tgt))), name


def test_an_arm_task_takes_no_other_range():
    tr = world_trajectory(("swing",))
    with pytest.raises(OptionError, match="Cartesian tasks only"):
        make_task("arm", tr, tr, output_range="around")


def test_plus_in_normalises_the_input_with_the_output_box():
    inp, tgt = _pair()
    task = make_task("cartesian", inp, tgt, bounds=DATASET, output_range="around+in")
    np.testing.assert_array_equal(task.input_bounds, task.output_bounds.T)
    assert task.output_range.input_box and task.output_range.kind == "box"
    plain = make_task("cartesian", inp, tgt, bounds=DATASET, output_range="around")
    np.testing.assert_array_equal(plain.input_bounds, DATASET)
    np.testing.assert_array_equal(plain.output_bounds, task.output_bounds)
