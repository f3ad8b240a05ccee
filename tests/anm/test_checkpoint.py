"""Checkpoints: bit-identical resume, transfer, and refusal of what does not fit."""

import json
import zipfile

import numpy as np
import pytest

from anmrehab.anm import ANM
from anmrehab.anm import checkpoint as ck
from anmrehab.errors import CheckpointError

from .conftest import ToyTask, reach


def test_resume_is_bit_identical(tmp_path, toy_task, small_params):
    straight = ANM(toy_task, small_params, seed=9)
    straight.run(60)
    first = ANM(toy_task, small_params, seed=9)
    first.run(30)
    first.save(tmp_path / "c.npz")
    resumed = ANM.load(tmp_path / "c.npz", toy_task, small_params)
    resumed.run(30)
    assert resumed.state.history_fitness == straight.state.history_fitness
    assert resumed.state.history_level == straight.state.history_level
    assert resumed.state.genome.equal(straight.state.genome)
    assert np.array_equal(resumed.state.mask, straight.state.mask)
    assert resumed.state.rng.bit_generator.state == straight.state.rng.bit_generator.state


def test_transfer_starts_from_the_saved_state(tmp_path, small_params):
    src = ToyTask(reach())
    anm = ANM(src, small_params, seed=1)
    anm.run(20)
    anm.save(tmp_path / "src.npz")
    dst = ToyTask(reach(amp=0.2))
    tl = ANM.load(tmp_path / "src.npz", dst, transfer=True)
    assert tl.state.cycle == 20
    assert tl.state.elite.equal(anm.state.elite)  # the transferred elite...
    # ...re-encoded and re-evaluated on the new task, before any cycle
    assert tl.state.carry_over == [(20, dst.fitness(tl.best_sequences()))]
    assert tl.state.elite_fitness == tl.state.carry_over[0][1]


def test_other_parameters_are_refused(tmp_path, toy_task, small_params):
    ANM(toy_task, small_params, seed=1).save(tmp_path / "c.npz")
    with pytest.raises(CheckpointError, match=r"other parameters.*delta_max"):
        ANM.load(tmp_path / "c.npz", toy_task, small_params.replace(delta_max=8))


def test_other_format_version_is_refused(tmp_path, toy_task, small_params, monkeypatch):
    monkeypatch.setattr(ck, "FORMAT_VERSION", 99)
    ANM(toy_task, small_params, seed=1).save(tmp_path / "c.npz")
    monkeypatch.undo()
    with pytest.raises(CheckpointError, match="format version 99"):
        ANM.load(tmp_path / "c.npz", toy_task)


def test_truncated_file_is_refused(tmp_path, toy_task, small_params):
    path = tmp_path / "c.npz"
    ANM(toy_task, small_params, seed=1).save(path)
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(CheckpointError, match="truncated or corrupt"):
        ANM.load(path, toy_task)


def test_corrupted_array_is_refused(tmp_path, toy_task, small_params):
    path = tmp_path / "c.npz"
    ANM(toy_task, small_params, seed=1).save(path)
    # rewrite one array with a changed value but keep the old meta: the digest catches it
    with np.load(path) as z:
        data = {k: z[k] for k in z.files}
    data["mask"] = ~data["mask"]
    np.savez(path, **data)
    with pytest.raises(CheckpointError, match="digest"):
        ANM.load(path, toy_task)


def test_flipped_bytes_are_refused_or_harmless(tmp_path, toy_task, small_params):
    # A flipped byte either makes the file refused with CheckpointError, or (in zip header
    # fields such as a timestamp) leaves the state exactly as saved; never a silently
    # different state or another exception.
    path = tmp_path / "c.npz"
    anm = ANM(toy_task, small_params, seed=1)
    anm.run(5)
    anm.save(path)
    data = path.read_bytes()
    refused = 0
    for pos in range(0, len(data), max(1, len(data) // 150)):
        bad = bytearray(data)
        bad[pos] ^= 0xFF
        path.write_bytes(bytes(bad))
        try:
            got = ANM.load(path, toy_task)
        except CheckpointError:
            refused += 1
            continue
        assert got.state.genome.equal(anm.state.genome)
        assert np.array_equal(got.state.raster, anm.state.raster)
        assert got.state.history_fitness == anm.state.history_fitness
    assert refused > 100


def test_not_a_checkpoint(tmp_path, toy_task):
    (tmp_path / "x.npz").write_text("x,y,z\n0,0,0\n")
    with pytest.raises(CheckpointError, match=r"not an \.npz archive"):
        ANM.load(tmp_path / "x.npz", toy_task)
    (tmp_path / "y.npz").write_bytes(b"PK\x03\x04" + b"\0" * 40)
    with pytest.raises(CheckpointError, match="truncated or corrupt"):
        ANM.load(tmp_path / "y.npz", toy_task)
    with pytest.raises(CheckpointError, match="no such"):
        ANM.load(tmp_path / "missing.npz", toy_task)


def test_meta_is_documented_json(tmp_path, toy_task, small_params):
    path = tmp_path / "c.npz"
    anm = ANM(toy_task, small_params, seed=1)
    anm.run(3)
    anm.save(path)
    with zipfile.ZipFile(path) as z:
        assert "meta.npy" in z.namelist()
    meta = ck.read_meta(path)
    for key in (
        "format",
        "format_version",
        "anmrehab_version",
        "params",
        "params_digest",
        "cycle",
        "elite_fitness",
        "history_fitness",
        "rng",
        "digest",
    ):
        assert key in meta
    assert meta["cycle"] == 3 and meta["params"] == small_params.to_dict()
    json.dumps(meta)
