"""The synthetic stand-in kept in the user's cache: the same trials as the tree it comes from,
made once, a damaged entry rebuilt, nothing cached where nothing can be written."""

import json
import os

import numpy as np
import pytest

from anmrehab import caches
from anmrehab.data.trsp import load_dataset
from anmrehab.data.trsp.synth import PARAMS, write_synthetic
from anmrehab.data.trsp.synth import cache as synth_cache
from anmrehab.data.trsp.synth.cache import CACHE, cache_key, entry_path, synthetic_dataset


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    folder = tmp_path / "cache"
    monkeypatch.setenv(caches.CACHE_VARIABLE, str(folder))
    return folder / CACHE


def _entry(folder, seed=0, profile="tiny"):
    return entry_path(folder, cache_key(seed, profile))


def _same_trials(a, b):
    assert len(a) == len(b) and a.synthetic_info == b.synthetic_info
    assert a.synthetic is b.synthetic is True and a.warnings == b.warnings == ()
    for x, y in zip(a, b, strict=True):
        for f in ("subject", "group", "movement", "compensation", "side", "repeat", "dt"):
            assert getattr(x, f) == getattr(y, f), (x.name, f)
        assert x.positions.tobytes() == y.positions.tobytes(), x.name
        assert x.labels.tobytes() == y.labels.tobytes(), x.name


def test_the_same_trials_as_the_tree_bit_for_bit_and_no_folder(cache_dir, tmp_path):
    write_synthetic(tmp_path / "tree", seed=0, profile="tiny")
    tree = load_dataset(tmp_path / "tree")
    made = synthetic_dataset(seed=0, profile="tiny")  # made, and kept
    assert _entry(cache_dir).is_file()
    kept = synthetic_dataset(seed=0, profile="tiny")  # read back
    for ds in (made, kept):
        _same_trials(ds, tree)
        assert ds.root is None and ds.demographics_path is None
        assert all(t.path is None for t in ds)
        assert not ds.trials[0].positions.flags.writeable


def test_kept_once_then_read_not_made(cache_dir, monkeypatch):
    synthetic_dataset(seed=1, profile="tiny")
    before = _entry(cache_dir, 1).stat().st_mtime_ns

    def never(*a, **k):
        raise AssertionError("made again, though the cache holds it")

    monkeypatch.setattr(synth_cache, "_make", never)
    assert len(synthetic_dataset(seed=1, profile="tiny")) > 0
    assert _entry(cache_dir, 1).stat().st_mtime_ns == before


def _flip(path):
    data = bytearray(path.read_bytes())
    data[len(data) // 2] ^= 0xFF
    path.write_bytes(bytes(data))


def _truncate(path):
    path.write_bytes(path.read_bytes()[:1000])


def _other_key(path):
    with np.load(path) as z:
        meta, pos, lab = json.loads(str(z["meta"][()])), z["positions"], z["labels"]
    meta["key"]["seed"] = 99
    np.savez(path, meta=np.array(json.dumps(meta)), positions=pos, labels=lab)


def _other_arrays(path):
    with np.load(path) as z:
        meta, pos, lab = str(z["meta"][()]), z["positions"].copy(), z["labels"]
    pos[0, 0, 0] += 1.0  # the digest no longer matches
    np.savez(path, meta=np.array(meta), positions=pos, labels=lab)


@pytest.mark.parametrize("damage", [_flip, _truncate, _other_key, _other_arrays])
def test_a_damaged_entry_is_rebuilt_never_used(cache_dir, monkeypatch, damage):
    good = synthetic_dataset(seed=2, profile="tiny")
    entry = _entry(cache_dir, 2)
    damage(entry)
    made = []
    real = synth_cache._make

    def counting(*a, **k):
        made.append(1)
        return real(*a, **k)

    monkeypatch.setattr(synth_cache, "_make", counting)
    again = synthetic_dataset(seed=2, profile="tiny")
    assert made == [1]
    _same_trials(again, good)
    assert synth_cache._read(entry, cache_key(2, "tiny")) is not None  # written whole again


def test_keys_name_the_generator_seed_profile_parameters_and_code():
    key = cache_key(0, "tiny")
    assert set(key) == {"generator_version", "seed", "profile", "params", "code"}
    assert cache_key(1, "tiny") != key and cache_key(0, "full") != key
    other = type(PARAMS)(n_styles=3)
    assert cache_key(0, "tiny", other)["params"] != key["params"]
    assert cache_key(0, "tiny") == key  # the code digest is stable


def test_nowhere_to_write_makes_it_without_keeping_it(tmp_path, monkeypatch):
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    monkeypatch.setenv(caches.CACHE_VARIABLE, str(blocker))  # a folder under a file: unwritable
    assert caches.cache_folder(CACHE) is None
    ds = synthetic_dataset(seed=0, profile="tiny")
    assert len(ds) > 0 and list(tmp_path.iterdir()) == [blocker]


def test_the_cache_folder_follows_the_caches_rules(tmp_path):
    env = {"HOME": str(tmp_path / "home"), "XDG_CACHE_HOME": str(tmp_path / "xdg")}
    assert caches.cache_folder("x", env) == tmp_path / "xdg" / "anmrehab" / "x"
    env[caches.CACHE_VARIABLE] = str(tmp_path / "mine")
    assert caches.cache_folder("x", env) == tmp_path / "mine" / "x"
    assert (tmp_path / "mine" / "x").is_dir()
    no_home = {"XDG_CACHE_HOME": str(tmp_path / "a-file" / "x")}
    (tmp_path / "a-file").write_text("")
    private = caches.cache_folder("x", no_home)  # an unwritable home: this user's temporary one
    assert private is not None and private.name == f"anmrehab-x-{os.getuid()}"
