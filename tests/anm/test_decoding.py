"""The three decodings (index, controls, time), by hand and against the readable reference."""

import numpy as np
import pytest

from anmrehab.anm import EQ1, EQ2, ANMParams
from anmrehab.anm.decoder import Decoder
from anmrehab.anm.decoding import (
    decode_reference,
    interpolation_matrix,
    spline_matrix,
)
from anmrehab.errors import OptionError

BOUNDS = np.array([[-10.0, 40.0], [-30.0, 120.0]])
REST = np.zeros(2)


def _raster(spikes_per_neuron, t_steps):
    r = np.zeros((len(spikes_per_neuron), t_steps), np.uint8)
    for n, sp in enumerate(spikes_per_neuron):
        r[n, sp] = 1
    return r


def value(t, lo=-10.0, hi=40.0):
    """The decoded value of normalised interval t on [lo, hi] (output_range='task')."""
    return lo + (hi - lo) * (EQ1(t) - EQ1(0.0)) / (EQ1(1.0) - EQ1(0.0))


def both(raster, n_out, **kw):
    """Reference and kernel decodings; asserts they agree and returns the reference."""
    p = ANMParams(**kw)
    mask = np.ones(raster.shape[0], bool)
    ref = decode_reference(raster, mask, n_out, p, EQ1, BOUNDS, REST)
    fast = Decoder(p, EQ1, BOUNDS, REST, n_out)(raster, mask)
    np.testing.assert_allclose(fast, ref, rtol=0, atol=1e-12)
    return ref


def test_time_decoding_places_intervals_at_their_midpoints():
    # group 0 (neurons 0, 1): spikes 0, 12, 80, 99 in a 100-step window; K = 2 knots at
    # steps 0 and 99. Intervals: 12 (midpoint 6 → knot 0, t = 0.5 → value 15),
    # 68 (midpoint 46 → 46/99 = 0.46 → knot 0, t = 1 → value 40),
    # 19 (midpoint 89.5 → knot 1, t = 19/24).
    raster = _raster([[0, 12], [80, 99], [], []], 100)
    out = both(raster, 5, decode="time", decode_cells="nearest", n_controls=2, silent="rest")
    c0, c1 = (15.0 + 40.0) / 2, value(19 / 24)
    assert out[0] == pytest.approx(c0 + (c1 - c0) * np.linspace(0, 1, 5))
    assert out[1] == pytest.approx(np.zeros(5))  # group 1 is silent: its rest value


def test_time_decoding_holds_the_end_cells():
    # K = 5 knots at steps 0, 25, 50, 75, 100 of a 101-step window. Spikes 20, 30, 70, 80:
    # intervals 10 (midpoint 25 → knot 1), 40 (midpoint 50 → knot 2, t = 1 → 40) and
    # 10 (midpoint 75 → knot 3). No midpoint is nearest knot 0 or 4: those cells are empty
    # and hold their neighbour's value.
    raster = _raster([[20, 30], [70, 80], [], []], 101)
    out = both(raster, 9, decode="time", decode_cells="nearest", n_controls=5)
    v = value(10 / 24)
    ctrl = np.array([v, v, 40.0, v, v])
    assert out[0] == pytest.approx(np.interp(np.linspace(0, 1, 9), np.linspace(0, 1, 5), ctrl))


def test_time_decoding_interpolates_empty_interior_cells():
    # Spikes 0, 2, 98, 100 in a 101-step window: intervals 2 (midpoint 1), 96 (midpoint 50,
    # t = 1 → 40) and 2 (midpoint 99). With K = 3 knots (0, 50, 100) every cell is full.
    raster = _raster([[0, 2], [98, 100], [], []], 101)
    v = value(2 / 24)
    out = both(raster, 3, decode="time", decode_cells="nearest", n_controls=3)
    assert out[0] == pytest.approx([v, 40.0, v])
    # With K = 5 (knots 0, 25, 50, 75, 100) cells 1 and 3 are empty and take the linear
    # interpolation of their neighbours.
    out = both(raster, 5, decode="time", decode_cells="nearest", n_controls=5)
    assert out[0] == pytest.approx([v, (v + 40) / 2, 40.0, (v + 40) / 2, v])


def test_controls_decoding_averages_the_index_resampled_values():
    # one interval of 12 steps and one of 24: m = 2 values v0, v1 spread over 5 samples by
    # index: v0 + (v1 - v0) · j/4. K = 3 knots at 0, 0.5, 1; sample j belongs to its nearest
    # knot, a tie to the later one: j = 0 → 0; j = 1 (0.25, a tie), 2 → 1; j = 3, 4 → 2.
    raster = _raster([[0, 12, 36], [], [], []], 60)
    out = both(raster, 5, decode="controls", n_controls=3)
    v0, v1 = value(0.5), value(1.0)
    d = v1 - v0
    c = np.array([v0, v0 + d * 3 / 8, v0 + d * 7 / 8])
    assert out[0] == pytest.approx([c[0], (c[0] + c[1]) / 2, c[1], (c[1] + c[2]) / 2, c[2]])


def test_index_decoding_is_unchanged_by_n_controls():
    raster = _raster([[0, 5, 17, 40], [9], [3, 50], [51]], 60)
    a = both(raster, 7, decode="index", n_controls=4)
    b = both(raster, 7, decode="index", n_controls=16)
    assert np.array_equal(a, b)


def test_smooth_spline_passes_through_knots_and_keeps_lines_straight():
    w = spline_matrix(5, 9)  # samples 0, 2, 4, 6, 8 sit on the knots
    ctrl = np.array([0.3, -1.0, 2.0, 0.5, 0.0])
    assert (ctrl @ w)[::2] == pytest.approx(ctrl)
    line = np.linspace(-2.0, 3.0, 5)
    assert line @ w == pytest.approx(np.linspace(-2.0, 3.0, 9))
    # natural: zero curvature at the ends, so a spline through (0, 1, 0) is not a parabola
    bump = np.array([0.0, 1.0, 0.0]) @ spline_matrix(3, 201)
    assert bump.max() == pytest.approx(1.0)
    assert bump[50] == pytest.approx(0.6875)  # S(1/4) of the natural spline: 11/16


def test_smooth_output_is_clipped_to_the_range():
    # alternate very short and very long intervals: the spline overshoots between them
    spikes = [0, 1, 30, 31, 60, 61, 90, 91, 120]
    raster = _raster([spikes, [], [], []], 121)
    out = both(raster, 50, decode="time", n_controls=9, control_interp="smooth")
    assert out[0].min() >= -10.0 - 1e-12
    assert out[0].max() <= 40.0 + 1e-12
    linear = both(raster, 50, decode="time", n_controls=9)
    assert not np.allclose(out[0], linear[0])


def test_interpolation_matrix_reproduces_np_interp():
    ctrl = np.array([1.0, -2.0, 0.5, 4.0])
    for n in (2, 3, 7, 50):
        got = ctrl @ interpolation_matrix(4, n)
        assert got == pytest.approx(np.interp(np.linspace(0, 1, n), np.linspace(0, 1, 4), ctrl))


@pytest.mark.parametrize("decode", ["index", "controls", "time"])
@pytest.mark.parametrize("interp", ["linear", "smooth"])
def test_kernel_matches_reference_on_random_rasters(decode, interp):
    rng = np.random.default_rng(11)
    bounds = np.array([[-1.0, 1.0], [0.0, 2.0], [-3.0, 0.5]])
    for trial in range(150):
        k = int(rng.choice([2, 3, 4, 6, 8, 12, 16]))
        p = ANMParams(
            decode=decode,
            n_controls=k,
            control_interp=interp,
            silent=("rest", "top")[trial % 2],
            output_range=("task", "paper")[(trial // 2) % 2],
        )
        raster = (rng.random((9, int(rng.integers(1, 90)))) < rng.uniform(0, 0.2)).astype(np.uint8)
        mask = rng.random(9) < 0.7
        n_out = int(rng.integers(2, 40))
        ref = decode_reference(raster, mask, n_out, p, EQ2, bounds, np.zeros(3))
        fast = Decoder(p, EQ2, bounds, np.zeros(3), n_out)(raster, mask)
        np.testing.assert_allclose(fast, ref, rtol=0, atol=1e-12)


def test_decoding_parameters_are_checked():
    with pytest.raises(OptionError, match="n_controls"):
        ANMParams(n_controls=1)
    with pytest.raises(OptionError, match="did you mean 'time'"):
        ANMParams(decode="tme")


def test_stored_params_without_decoding_fields_mean_index():
    d = ANMParams(decode="time", n_controls=6).to_dict()
    for name in ("decode", "n_controls", "control_interp"):
        del d[name]
    old = ANMParams.from_dict(d)
    assert old.decode == "index"
    assert ANMParams.from_dict(ANMParams(decode="time").to_dict()).decode == "time"
