"""The synthetic stand-in made once and kept: :func:`synthetic_dataset`.

Every command that learns on the stand-in without a TRSP folder (``reproduce toronto``,
``compare --suite toronto``, ``plan``) needs the same few datasets, and making one (writing its
tree of CSV files, then reading it back) takes seconds. So the dataset, as the loader read it, is
kept in the user's cache folder (:func:`anmrehab.caches.cache_folder`, ``trsp-synth``), one file
per key:

- **The key**: the generator's version, the seed, the profile, a digest of the
  :class:`~anmrehab.data.trsp.synth.params.SynthParams`, and a digest of the code that writes
  and reads the tree (``data/trsp/`` and ``data/reading.py``), so that an edited generator or
  reader is never answered from an entry made before the edit.
- **An entry** (``<key>.npz``): every trial's positions and labels, and a JSON record: the
  key, each trial's name, group, time step and frame count, ``SYNTHETIC.json``, the loader's
  warnings, and the SHA-256 of the arrays. It is written atomically (a temporary file renamed
  into place), so a reader never sees half an entry, and two commands that miss at once both
  build it and one of the two identical files stays.
- **Checked on every use**: an entry that cannot be read, holds another key, or whose arrays
  do not match their digest or their record is rebuilt, never used.
- **Nowhere to write** (no writable cache folder, a full disk): the stand-in is made as before,
  only not kept.

The dataset given has no folder (``root`` and every trial's ``path`` are None), cached or not,
so nothing made from it names the cache folder, and a result never depends on whether the
cache was warm; its trials equal those :func:`~anmrehab.data.trsp.loader.load_dataset` reads
from the tree :func:`~anmrehab.data.trsp.synth.write.write_synthetic` writes, bit for bit
(``tests/data/test_trsp_synth.py``).
"""

from __future__ import annotations

import dataclasses
import hashlib
import io
import json
import tempfile
import warnings
from pathlib import Path

import numpy as np

from anmrehab import __version__
from anmrehab.atomic import atomic_write_bytes
from anmrehab.caches import cache_folder
from anmrehab.data.trsp.constants import N_JOINTS, TRSPWarning
from anmrehab.data.trsp.dataset import Dataset, Trial
from anmrehab.data.trsp.loader import load_dataset
from anmrehab.data.trsp.synth.cohort import check_profile
from anmrehab.data.trsp.synth.params import PARAMS, SynthParams
from anmrehab.data.trsp.synth.people import check_seed
from anmrehab.data.trsp.synth.write import GENERATOR_VERSION, write_synthetic

__all__ = ["CACHE", "FORMAT", "cache_key", "entry_path", "synthetic_dataset"]

#: The cache folder's name (under the user's cache, :func:`anmrehab.caches.cache_folder`).
CACHE = "trsp-synth"
#: The layout of an entry; bumped when it changes.
FORMAT = 1
#: The trial fields an entry records, in order.
_FIELDS = ("subject", "group", "movement", "compensation", "side", "repeat", "dt")


def _params_digest(params: SynthParams) -> str:
    text = json.dumps(dataclasses.asdict(params), sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _code_digest() -> str:
    """A digest of the code that writes and reads the tree (the version, where it cannot be
    read)."""
    trsp = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    try:
        for path in [*sorted(trsp.rglob("*.py")), trsp.parent / "reading.py"]:
            h.update(path.relative_to(trsp.parent).as_posix().encode())
            h.update(path.read_bytes())
    except (OSError, ValueError):
        return f"anmrehab {__version__}"
    return h.hexdigest()[:16]


def cache_key(seed: int, profile: str, params: SynthParams = PARAMS) -> dict:
    """What an entry is made from (see the module docstring)."""
    return {
        "generator_version": GENERATOR_VERSION,
        "seed": int(seed),
        "profile": profile,
        "params": _params_digest(params),
        "code": _code_digest(),
    }


def entry_path(folder: Path, key: dict) -> Path:
    """The entry of ``key`` in the cache folder ``folder``."""
    digest = hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()[:16]
    name = f"g{key['generator_version']}-seed{key['seed']}-{key['profile']}-{digest}.npz"
    return folder / name


def _digest(positions: np.ndarray, labels: np.ndarray) -> str:
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(positions).tobytes())
    h.update(np.ascontiguousarray(labels).tobytes())
    return h.hexdigest()


def _pack(ds: Dataset, key: dict) -> tuple[dict, np.ndarray, np.ndarray]:
    """A loaded dataset as an entry's record and its two arrays."""
    positions = np.concatenate([t.positions for t in ds.trials])
    labels = np.concatenate([t.labels for t in ds.trials])
    meta = {
        "format": FORMAT,
        "key": key,
        "trials": [[*(getattr(t, f) for f in _FIELDS), t.n_frames] for t in ds.trials],
        "synthetic": bool(ds.synthetic),
        "synthetic_info": ds.synthetic_info,
        "warnings": list(ds.warnings),
        "sha256": _digest(positions, labels),
    }
    return meta, positions, labels


def _unpack(meta: dict, positions: np.ndarray, labels: np.ndarray) -> Dataset:
    """The dataset an entry holds, with no folder (see the module docstring)."""
    trials, at = [], 0
    for row in meta["trials"]:
        *fields, frames = row
        trials.append(
            Trial(
                **dict(zip(_FIELDS, fields, strict=True)),
                positions=positions[at : at + frames],
                labels=labels[at : at + frames],
            )
        )
        at += frames
    return Dataset(
        trials=tuple(trials),
        root=None,
        warnings=tuple(meta["warnings"]),
        synthetic=bool(meta["synthetic"]),
        synthetic_info=meta["synthetic_info"],
    )


def _read(path: Path, key: dict) -> Dataset | None:
    """The dataset of the entry at ``path`` if it is whole and holds ``key``, else None."""
    try:
        with np.load(path, allow_pickle=False) as z:
            meta = json.loads(str(z["meta"][()]))
            positions, labels = z["positions"], z["labels"]
        frames = sum(int(row[-1]) for row in meta["trials"])
        whole = (
            meta.get("format") == FORMAT
            and meta.get("key") == key
            and positions.dtype == np.float64
            and positions.shape == (frames, N_JOINTS, 3)
            and labels.dtype == np.int64
            and labels.shape == (frames,)
            and meta.get("sha256") == _digest(positions, labels)
        )
        return _unpack(meta, positions, labels) if whole else None
    except Exception:  # a damaged entry fails in many ways (zip, JSON, shapes): rebuild it
        return None


def _write(path: Path, meta: dict, positions: np.ndarray, labels: np.ndarray) -> None:
    buf = io.BytesIO()
    np.savez(buf, meta=np.array(json.dumps(meta)), positions=positions, labels=labels)
    try:
        atomic_write_bytes(path, buf.getvalue())
    except OSError:  # a full disk or a folder gone read-only: the stand-in is only not kept
        pass


def _make(seed: int, profile: str, params: SynthParams) -> Dataset:
    """The stand-in written to a temporary folder and read back, as the loader reads it."""
    with tempfile.TemporaryDirectory(prefix="anmrehab-trsp-") as tmp:
        write_synthetic(Path(tmp), seed=seed, profile=profile, params=params)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", TRSPWarning)
            return load_dataset(tmp)


def synthetic_dataset(
    seed: int = 0, profile: str = "full", params: SynthParams = PARAMS, *, cache: bool = True
) -> Dataset:
    """The synthetic stand-in of ``seed`` and ``profile``, from the cache when it holds it (and
    checks out), else made and kept there (``cache=False``: made, not kept; see the module
    docstring)."""
    seed = check_seed(seed)
    check_profile(profile)
    key = cache_key(seed, profile, params)
    folder = cache_folder(CACHE) if cache else None
    path = entry_path(folder, key) if folder is not None else None
    if path is not None and path.is_file():
        ds = _read(path, key)
        if ds is not None:
            return ds
    meta, positions, labels = _pack(_make(seed, profile, params), key)
    if path is not None:
        _write(path, meta, positions, labels)
    return _unpack(meta, positions, labels)
