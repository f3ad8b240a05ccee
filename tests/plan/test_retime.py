"""Jerk-limited timing: limits hold, the path is kept, every stage starts and ends at rest
with zero acceleration, and its acceleration is continuous."""

import numpy as np
import pytest

from anmrehab.plan.robot.timing import AT_LIMIT, retime

V = np.array([30, 20, 40, 30, 25.0])
A = np.array([60, 50, 80, 60, 40.0])
J = np.array([400, 300, 500, 400, 300.0])


def _jagged(seed, n=30):
    rng = np.random.default_rng(seed)
    return np.cumsum(rng.normal(0, 4.0, size=(n, 5)), axis=0)


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("path", ["spline", "pchip"])
def test_limits_hold_the_path_is_kept_and_it_starts_and_ends_at_rest(seed, path):
    q = _jagged(seed)
    r = retime(q, 0.1, V, A, J, path=path)
    fine = np.linspace(0, r.duration, 4001)
    for order, cap in ((1, V), (2, A), (3, J)):
        x = np.abs(r.at(fine, order))
        assert np.all(x <= cap * (1 + 1e-6)), order
    assert np.all(r.peaks <= r.limits * (1 + 1e-6))
    # at rest, zero acceleration, at both ends
    for t in (0.0, r.duration):
        assert np.allclose(r.at([t], 1), 0, atol=1e-6) and np.allclose(r.at([t], 2), 0, atol=1e-6)
    assert np.allclose(r.positions[0], q[0]) and np.allclose(r.positions[-1], q[-1])
    # the path is kept: every waypoint is passed, in order, never faster than learned
    assert np.all(np.diff(r.waypoint_times) >= 0.1 - 1e-6)
    if path == "spline":
        assert np.allclose(r.at(r.waypoint_times), q, atol=1e-3)
    # acceleration is continuous: no jump larger than the jerk limit allows over 0.5 ms
    acc = r.at(np.linspace(0, r.duration, int(r.duration / 0.0005) + 1), 2)
    assert np.abs(np.diff(acc, axis=0)).max() <= J.max() * 0.0005 * (1 + 1e-3) + 1e-9
    assert r.at_limit.shape == (3,) and np.all((0 <= r.at_limit) & (r.at_limit <= 1))


def test_the_share_of_time_at_a_limit_is_measured():
    q = np.linspace(0, 90, 30)[:, None] * np.ones(5)  # a long straight move: speed-limited
    r = retime(q, 0.02, V, A, J)
    assert r.at_limit[0] > 0.3  # it cruises near its speed limit for much of the stage
    assert r.peaks[0].max() >= AT_LIMIT * 0.97 * V.min()


def test_bad_input():
    with pytest.raises(ValueError, match="N ≥ 2"):
        retime(np.zeros((1, 5)), 0.1, V, A, J)
    with pytest.raises(ValueError, match="> 0"):
        retime(_jagged(0), 0.1, V, A, -J)
