"""The sample-and-hold decoding (``decode_cells="cover"``) and the timing class
(``shift_steps``): by hand, kernels against their references, the decoded-group reuse, the
learner and its checkpoints."""

import hashlib
import io
import itertools
import json

import numpy as np
import pytest

from anmrehab.anm import ANM, EQ1, EQ2, ANMParams
from anmrehab.anm import checkpoint as ck
from anmrehab.anm.decoder import Decoder
from anmrehab.anm.decoding import decode_reference
from anmrehab.anm.mutation import (
    TIMING,
    UNIFORMS_PER_NEURON,
    mutate_population,
    n_classes,
    shift_offsets,
)
from anmrehab.anm.mutation_reference import shift_offsets_reference
from anmrehab.anm.params import ADDED_LATER, EARLIER
from anmrehab.errors import CheckpointError, OptionError

from .test_decoding import BOUNDS, REST, _raster, value


def test_cover_holds_each_interval_over_its_steps():
    # K = 5 knots at steps 0, 25, 50, 75, 100 of a 101-step window; knot i's region is
    # [(i - 1/2) 25, (i + 1/2) 25), the first and last open-ended. Spikes 10, 40, 100 (Δmax 100):
    # A holds value(0.3) over [10, 41), B value(0.6) over [40, 101).
    raster = _raster([[10, 40], [100], [], []], 101)
    p = ANMParams(decode="time", decode_cells="cover", n_controls=5, delta_max=100)
    mask = np.ones(4, bool)
    ref = decode_reference(raster, mask, 5, p, EQ1, BOUNDS, REST)
    va, vb = value(0.3), value(0.6)
    mixed = (3.5 * va + 22.5 * vb) / 26.0  # region 2: A over [37.5, 41), B over [40, 62.5)
    assert ref[0] == pytest.approx([va, va, mixed, vb, vb])
    fast = Decoder(p, EQ1, BOUNDS, REST, 5)(raster, mask)
    np.testing.assert_allclose(fast, ref, rtol=0, atol=1e-12)
    # nearest-knot cells leave the last cell empty here (no midpoint beyond step 87.5)
    near = decode_reference(raster, mask, 5, p.replace(decode_cells="nearest"), EQ1, BOUNDS, REST)
    assert near[0, 4] == near[0, 3]


def test_offsets_move_trains_and_lose_what_leaves_the_window():
    raster = _raster([[3, 9, 20], [5, 28], [1, 4, 30], [7, 12]], 32)
    p = ANMParams(decode="time", n_controls=4)
    mask = np.ones(4, bool)
    offsets = np.array([2, -3, 4, 0])
    moved = np.zeros_like(raster)
    for n, d in enumerate(offsets):
        for t in np.flatnonzero(raster[n]):
            if 0 <= t + d < raster.shape[1]:
                moved[n, t + d] = 1
    for cells in ("nearest", "cover"):
        q = p.replace(decode_cells=cells)
        want = decode_reference(moved, mask, 9, q, EQ1, BOUNDS, REST)
        got = decode_reference(raster, mask, 9, q, EQ1, BOUNDS, REST, offsets)
        fast = Decoder(q, EQ1, BOUNDS, REST, 9)(raster, mask, offsets=offsets)
        np.testing.assert_array_equal(got, want)
        np.testing.assert_allclose(fast, want, rtol=0, atol=1e-12)


@pytest.mark.parametrize("decode", ["index", "controls", "time"])
@pytest.mark.parametrize("cells", ["nearest", "cover"])
def test_kernel_matches_reference_with_offsets(decode, cells):
    rng = np.random.default_rng(23)
    bounds = np.array([[-1.0, 1.0], [0.0, 2.0], [-3.0, 0.5]])
    for trial in range(120):
        p = ANMParams(
            decode=decode,
            decode_cells=cells,
            n_controls=int(rng.choice([2, 3, 5, 8, 13])),
            control_interp=("linear", "smooth")[trial % 2],
            silent=("rest", "top")[(trial // 2) % 2],
            delta_max=int(rng.integers(1, 40)),
        )
        steps = int(rng.integers(1, 90))
        raster = (rng.random((9, steps)) < rng.uniform(0, 0.25)).astype(np.uint8)
        mask = rng.random(9) < 0.7
        offsets = rng.integers(-8, 9, size=9) * (rng.random(9) < 0.5)
        n_out = int(rng.integers(2, 40))
        ref = decode_reference(raster, mask, n_out, p, EQ2, bounds, np.zeros(3), offsets)
        fast = Decoder(p, EQ2, bounds, np.zeros(3), n_out)(raster, mask, offsets=offsets)
        np.testing.assert_allclose(fast, ref, rtol=0, atol=1e-9)


def test_group_reuse_sees_a_moved_train():
    """A timing copy has the elite's trains (``differs`` all false) and other offsets: its
    groups must be decoded again, not taken from the elite's output."""
    rng = np.random.default_rng(4)
    p = ANMParams(decode="time", decode_cells="cover")
    bounds = np.array([[-1.0, 1.0], [0.0, 2.0], [-3.0, 0.5]])
    dec = Decoder(p, EQ2, bounds, np.zeros(3), 20)
    raster = (rng.random((9, 60)) < 0.15).astype(np.uint8)
    mask = np.ones(9, bool)
    base_off = np.zeros(9, np.int64)
    base_out = dec(raster, mask, offsets=base_off)
    offs = np.zeros((3, 9), np.int64)
    offs[1, 4] = 2  # group 1 of candidate 1 moved
    offs[2, 0] = -1  # group 0 of candidate 2 moved
    outs, same = np.empty((3, 3, 20)), np.empty(3, np.bool_)
    differs = np.zeros((1, 9), np.bool_)
    dec.candidates(raster[None], mask[None], differs, raster, mask, base_out, outs, same,
                   offs, base_off)  # fmt: skip
    for i in range(3):
        np.testing.assert_array_equal(outs[i], dec(raster, mask, offsets=offs[i]))
    assert same[0] and not same[1] and not same[2]
    np.testing.assert_array_equal(outs[1][[0, 2]], base_out[[0, 2]])  # the others reused


def test_shift_kernel_matches_its_reference_and_stays_in_bounds():
    rng = np.random.default_rng(8)
    for _ in range(50):
        s, m = int(rng.integers(2, 9)), int(rng.integers(1, 40))
        steps, most = int(rng.integers(1, 5)), int(rng.integers(4, 10))
        elite = rng.integers(-most, most + 1, size=m)
        classes = np.array([-1, *rng.integers(0, 5, size=s - 1)], np.int64)
        uniforms = rng.random((s, m, UNIFORMS_PER_NEURON))
        p = float(rng.uniform(0, 1))
        got = np.zeros((s, m), np.int64)
        shift_offsets(got, elite, classes, uniforms, p, steps, most)
        want = shift_offsets_reference(elite, classes, uniforms, p, steps, most)
        np.testing.assert_array_equal(got, want)
        assert np.abs(got).max() <= most
        for j in range(s):  # only timing copies move, each neuron by at most `steps`
            moved = got[j] != elite
            if classes[j] != TIMING:
                assert not moved.any()
            assert np.all(np.abs(got[j] - elite) <= steps)
            assert not (moved & (uniforms[j, :, 0] >= p)).any()


def test_timing_copies_leave_genomes_alone(small_params):
    from anmrehab.anm.genome import random_genome

    g = random_genome(small_params, np.random.default_rng(1))
    before = g.copy()
    touched = np.zeros((4, 6), np.bool_)
    uniforms = np.zeros((4, 6, UNIFORMS_PER_NEURON))  # every neuron chosen
    classes = np.array([-1, TIMING, TIMING, TIMING])
    mutate_population(
        g.ctype, g.map_h, g.map_v, g.readin, g.readout, classes, uniforms, 1.0, 24, touched
    )
    assert g.equal(before) and not touched.any()
    assert n_classes(0) == 4 and n_classes(2) == 5


def test_learner_with_timing(toy_task, small_params):
    p = small_params.replace(shift_steps=2, shift_max=3, decode_cells="cover")
    anm = ANM(toy_task, p, seed=3)
    hist = anm.run(80)
    st = anm.state
    assert all(b <= a for a, b in itertools.pairwise(hist))
    assert np.abs(st.offset).max() <= 3 and np.abs(st.elite_offset).max() <= 3
    assert np.any(st.offset != 0)  # timing copies moved trains
    # the elite's fitness is that of its trains moved by its offsets
    seqs = anm._decoder(st.elite_raster, st.mask, offsets=st.elite_offset)
    assert toy_task.fitness(seqs) == st.elite_fitness
    assert np.array_equal(anm.best_sequences(), seqs)
    uncached = ANM(toy_task, p, seed=3, use_cache=False).run(80)
    assert uncached == hist
    off = ANM(toy_task, small_params.replace(shift_steps=0), seed=3)
    off.run(40)
    assert not off.state.offset.any() and not off.state.elite_offset.any()


def test_checkpoint_keeps_offsets(tmp_path, toy_task, small_params):
    p = small_params.replace(shift_steps=2)
    straight = ANM(toy_task, p, seed=9)
    straight.run(60)
    first = ANM(toy_task, p, seed=9)
    first.run(30)
    assert first.state.offset.any()
    first.save(tmp_path / "c.npz")
    resumed = ANM.load(tmp_path / "c.npz", toy_task, p)
    np.testing.assert_array_equal(resumed.state.offset, first.state.offset)
    resumed.run(30)
    assert resumed.state.history_fitness == straight.state.history_fitness
    np.testing.assert_array_equal(resumed.state.elite_offset, straight.state.elite_offset)


def _rewrite(path, drop=(), change=None):
    """The checkpoint at ``path`` without the arrays ``drop`` (or with ``change`` applied),
    digest recomputed: what an earlier anmrehab (or a tampering tool) would have written."""
    with np.load(path) as z:
        data = {k: z[k] for k in z.files}
    meta = json.loads(str(data.pop("meta")))
    for k in drop:
        del data[k]
    if change:
        change(data)
    meta["digest"] = ck._digest(data, meta)
    buf = io.BytesIO()
    np.savez_compressed(buf, meta=np.array(json.dumps(meta)), **data)
    path.write_bytes(buf.getvalue())


def test_checkpoint_from_before_offsets_resumes_exactly(tmp_path, toy_task, small_params):
    p = small_params.replace(**EARLIER)
    straight = ANM(toy_task, p, seed=5)
    straight.run(40)
    first = ANM(toy_task, p, seed=5)
    first.run(20)
    first.save(tmp_path / "old.npz")
    _rewrite(tmp_path / "old.npz", drop=("offset", "elite_offset"))
    resumed = ANM.load(tmp_path / "old.npz", toy_task, p)
    assert not resumed.state.offset.any()
    resumed.run(20)
    assert resumed.state.history_fitness == straight.state.history_fitness


def test_checkpoint_with_bad_offsets_is_refused(tmp_path, toy_task, small_params):
    ANM(toy_task, small_params, seed=5).save(tmp_path / "c.npz")

    def far(data):
        data["offset"] = data["offset"] + 100

    _rewrite(tmp_path / "c.npz", change=far)
    with pytest.raises(CheckpointError, match="timing offsets"):
        ANM.load(tmp_path / "c.npz", toy_task)


def test_new_fields_keep_the_earlier_digests_and_are_checked():
    old = {k: v for k, v in ANMParams(**EARLIER).to_dict().items() if k not in ADDED_LATER}
    blob = json.dumps(old, sort_keys=True).encode()
    assert ANMParams(**EARLIER).digest() == hashlib.sha256(blob).hexdigest()[:16]
    assert ANMParams.from_dict(old) == ANMParams(**EARLIER)  # a stored dict without them
    assert ANMParams().digest() != ANMParams(**EARLIER).digest()
    with pytest.raises(OptionError, match="shift_max"):
        ANMParams(shift_steps=9, shift_max=8)
    with pytest.raises(OptionError, match="decode_cells"):
        ANMParams(decode_cells="hat")
