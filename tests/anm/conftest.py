import numpy as np
import pytest

from anmrehab.anm.task import EQ2


class ToyTask:
    """A tiny Cartesian task: DTW (sum of per-axis |a-b| DTW) of the outputs to a target.

    Written here, against the protocol only, so the learner's tests need neither the arm nor
    the metrics package.
    """

    sigmoid = EQ2
    n_groups = 3

    def __init__(self, target, inp=None, name="toy"):
        self.name = name
        self.target = np.asarray(target, float)
        self.input_points = self.target.copy() if inp is None else np.asarray(inp, float)
        both = np.vstack([self.target, self.input_points])
        lo, hi = both.min(0) - 0.1, both.max(0) + 0.1
        self.input_bounds = np.stack([lo, hi])
        self.n_out = self.target.shape[0]
        self.output_bounds = np.stack([lo, hi], axis=1)
        self.rest = self.input_points[0].copy()

    def output(self, seqs):
        return np.asarray(seqs).T.copy()

    def fitness(self, seqs):
        total = 0.0
        for k in range(3):
            a, b = seqs[k], self.target[:, k]
            d = np.full((a.size + 1, b.size + 1), np.inf)
            d[0, 0] = 0.0
            for i in range(1, a.size + 1):
                for j in range(1, b.size + 1):
                    d[i, j] = abs(a[i - 1] - b[j - 1]) + min(
                        d[i - 1, j], d[i, j - 1], d[i - 1, j - 1]
                    )
            total += d[-1, -1]
        return float(total)


def reach(n=12, amp=0.3, phase=0.0):
    t = np.linspace(0, 1, n)
    return np.stack([amp * np.sin(np.pi * t + phase), 0.1 * t, 0.05 * np.cos(3 * t)], axis=1)


@pytest.fixture
def toy_task():
    return ToyTask(reach())


@pytest.fixture
def small_params():
    from anmrehab.anm import ANMParams

    return ANMParams(n_subnets=4, neurons_per_subnet=6, n_high_level=4, block=4)
