import numpy as np
import pytest

from anmrehab.arm.joints import LIMITS_DEG, MOTOR_RANGES


@pytest.fixture
def rng():
    return np.random.default_rng(20240913)


def uniform_joints(rng, n):
    """n configurations (n, 7) drawn uniformly inside the joint limits, deg."""
    return rng.uniform(LIMITS_DEG[:, 0], LIMITS_DEG[:, 1], size=(n, LIMITS_DEG.shape[0]))


def uniform_motors(rng, n):
    """n motor configurations (n, 4) drawn uniformly inside the working ranges, deg."""
    return rng.uniform(MOTOR_RANGES[:, 0], MOTOR_RANGES[:, 1], size=(n, MOTOR_RANGES.shape[0]))
