"""Tasks join the learner to the arm, the data and the metrics."""

import warnings

import numpy as np
import pytest

from anmrehab.anm import EQ1, EQ2
from anmrehab.arm.kinematics import forward
from anmrehab.arm.movements import angle_profiles, world_trajectory
from anmrehab.errors import OptionError, ShapeError
from anmrehab.metrics import best_constant_dtw
from anmrehab.tasks import ArmTask, CartesianTask, OutOfRangeWarning, make_task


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
