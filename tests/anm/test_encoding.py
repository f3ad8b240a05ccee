"""Encoding (streaming input) and decoding (Eq. 1, Eq. 2, resampling by index)."""

import numpy as np
import pytest

from anmrehab.anm import EQ1, EQ2, ANMParams
from anmrehab.anm.encoding import Decoder, decode_reference, encode_input
from anmrehab.errors import ShapeError


def test_eq1_and_eq2_ranges():
    t = np.linspace(0, 1, 101)
    assert EQ1(0.0) == pytest.approx(-88.14, abs=0.01)
    assert EQ1(1.0) == pytest.approx(138.14, abs=0.01)
    assert np.all(np.diff(EQ1(t)) > 0)  # longer intervals, larger angles
    assert -2 < EQ2(0.0) < EQ2(1.0) < 0.7


def test_encode_levels_and_lines():
    bounds = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 4.0]])
    pts = np.array([[0.0, 0.0, 0.0], [0.999, 1.999, 3.999], [0.5, 1.0, 2.0], [-5, 9, 2.01]])
    lines = encode_input(pts, bounds, 8)
    assert lines.tolist() == [[0, 8, 16], [7, 15, 23], [4, 12, 20], [0, 15, 20]]
    with pytest.raises(ShapeError):
        encode_input(np.zeros((5, 2)), bounds, 8)
    with pytest.raises(ShapeError):
        encode_input(pts, np.array([[0, 0, 0], [0, 1, 1.0]]), 8)


def _raster(spikes_per_neuron, t_steps=80):
    r = np.zeros((len(spikes_per_neuron), t_steps), np.uint8)
    for n, sp in enumerate(spikes_per_neuron):
        r[n, sp] = 1
    return r


BOUNDS = np.array([[-10.0, 40.0], [-30.0, 120.0]])


def test_decode_intervals_merge_and_resample():
    p = ANMParams(delta_max=24, silent="top")
    # group 0 = neurons 0, 1; group 1 = neurons 2, 3
    raster = _raster([[0, 12], [24], [5], []])
    mask = np.ones(4, bool)
    out = decode_reference(raster, mask, 5, p, EQ1, BOUNDS, np.zeros(2))
    # group 0: spikes 0, 12, 24 -> intervals 12, 12 -> t = 0.5 -> the middle of the range
    assert out[0] == pytest.approx(np.full(5, 15.0))
    # group 1: one spike only -> silent -> the top of its range (t = 1)
    assert out[1] == pytest.approx(np.full(5, 120.0))
    fast = Decoder(p, EQ1, BOUNDS, np.zeros(2), 5)(raster, mask)
    assert np.array_equal(out, fast)


def test_decode_silent_rest_and_masks():
    p = ANMParams(silent="rest")
    raster = _raster([[0, 30], [], [1, 2], []])
    rest = np.array([3.0, 7.0])
    mask = np.array([False, True, True, True])  # neuron 0 disabled: group 0 falls silent
    out = Decoder(p, EQ1, BOUNDS, rest, 4)(raster, mask)
    assert out[0] == pytest.approx(np.full(4, 3.0))
    # group 1: interval 1 step -> t = 1/24: near the bottom of the range
    lo = -30 + 150 * (EQ1(1 / 24) - EQ1(0)) / (EQ1(1) - EQ1(0))
    assert out[1] == pytest.approx(np.full(4, lo))


def test_decode_coincident_spikes_give_zero_interval():
    p = ANMParams()
    raster = _raster([[10], [10], [], []])
    out = Decoder(p, EQ1, BOUNDS, np.zeros(2), 3)(raster, np.ones(4, bool))
    assert out[0] == pytest.approx(np.full(3, -10.0))  # t = 0: the bottom of the range


def test_paper_output_range_uses_printed_constants():
    p = ANMParams(output_range="paper")
    raster = _raster([[0, 24], [], [], []])
    out = Decoder(p, EQ2, BOUNDS, np.zeros(2), 3)(raster, np.ones(4, bool))
    assert out[0] == pytest.approx(np.full(3, EQ2(1.0)))


def test_decoder_matches_reference_on_random_rasters():
    rng = np.random.default_rng(7)
    p = ANMParams()
    bounds = np.array([[-1.0, 1.0], [0.0, 2.0], [-3.0, 0.5]])
    for _ in range(200):
        raster = (rng.random((9, 60)) < rng.uniform(0, 0.15)).astype(np.uint8)
        mask = rng.random(9) < 0.7
        n_out = int(rng.integers(2, 40))
        ref = decode_reference(raster, mask, n_out, p, EQ2, bounds, np.zeros(3))
        fast = Decoder(p, EQ2, bounds, np.zeros(3), n_out)(raster, mask)
        np.testing.assert_allclose(fast, ref, rtol=0, atol=1e-12)
