"""Checkpoints: the learner's whole state, written out.

Format (``FORMAT_VERSION`` 1): a NumPy ``.npz`` archive (a zip file) holding

- ``meta``: a JSON string with ``format`` (``"anmrehab-anm-checkpoint"``), ``format_version``,
  ``anmrehab_version``, ``params`` (every :class:`ANMParams` field), ``params_digest``,
  ``task_name``, ``cycle``, ``elite_fitness``, ``history_fitness``, ``history_level``,
  ``carry_over``, ``rng`` (the bit generator's name and state) and ``digest``;
- the arrays ``genome_<field>`` (S, M, G, G), ``raster`` (S, M, T), ``elite_<field>`` (M, G, G),
  ``elite_raster`` (M, T), ``masks`` (H, M), ``mask`` (M,), ``input_lines`` (N, 3), and the
  timing offsets ``offset`` (S, M) and ``elite_offset`` (M,) (int64; docs/model.md §6).

A version-1 file written before the timing offsets existed has no ``offset`` arrays: it was
made with the timing class off (``shift_steps`` = 0, which its parameters say, since a field
a stored dict lacks takes its earlier value), so every offset was 0, and it loads with zero
offsets, which resumes it exactly.

``digest`` is a SHA-256 over every array's bytes and the rest of ``meta``; a file whose digest
does not match is refused as corrupt. Files are written atomically.
"""

from __future__ import annotations

import hashlib
import io
import json
import math
import stat
import zipfile
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from anmrehab.anm.genome import FIELDS, Genome
from anmrehab.anm.params import ANMParams
from anmrehab.anm.state import ANMState
from anmrehab.atomic import atomic_write_bytes
from anmrehab.errors import CheckpointError
from anmrehab.schema.base import Count, Text, message

__all__ = ["FORMAT", "FORMAT_VERSION", "load_checkpoint", "save_checkpoint"]

FORMAT = "anmrehab-anm-checkpoint"
FORMAT_VERSION = 1
#: The longest ``meta`` read (a 10,000-cycle history takes about 300 KB).
MAX_META_CHARS = 64 << 20
#: A fitness as stored: a number, or ``"inf"``/``"nan"`` for the values JSON cannot hold.
Fitness = float | Literal["inf", "-inf", "nan"]


class CheckpointMeta(BaseModel):
    """The ``meta`` record of a checkpoint, checked before any of it is used (its arrays are
    checked by the digest and against the parameters)."""

    model_config = ConfigDict(strict=True, extra="allow", allow_inf_nan=False)

    format: Literal["anmrehab-anm-checkpoint"]
    format_version: Literal[1]
    anmrehab_version: Text[100]
    params: dict[str, Any]
    params_digest: Text[64]
    task_name: Text[10_000] = ""
    cycle: Count[0, 10**12]
    elite_fitness: Fitness
    history_fitness: list[Fitness] = Field(max_length=10**9)
    history_level: list[Literal["cytoskeletal", "reference"]] = Field(max_length=10**9)
    carry_over: list[tuple[Count[0, 10**12], Fitness]] = Field(default_factory=list)
    rng: dict[str, Any]
    digest: Text[64]


def package_version() -> str:
    """The installed anmrehab's version, as ``anmrehab.__version__`` reads it (looked up here
    so that the learner imports nothing of the package outside ``anm``)."""
    try:
        return version("anmrehab")
    except PackageNotFoundError:  # running from a source tree that is not installed
        return "0.0.0+unknown"


def _arrays(state) -> dict[str, np.ndarray]:
    out = {}
    for f in FIELDS:
        out[f"genome_{f}"] = getattr(state.genome, f)
        out[f"elite_{f}"] = getattr(state.elite, f)
    out["raster"] = state.raster
    out["elite_raster"] = state.elite_raster
    out["masks"] = state.masks
    out["mask"] = state.mask
    out["input_lines"] = state.input_lines
    s, m = state.raster.shape[:2]
    out["offset"] = state.offset if state.offset is not None else np.zeros((s, m), np.int64)
    out["elite_offset"] = (
        state.elite_offset if state.elite_offset is not None else np.zeros(m, np.int64)
    )
    return out


def _digest(arrays: dict[str, np.ndarray], meta: dict) -> str:
    h = hashlib.sha256()
    for name in sorted(arrays):
        a = np.ascontiguousarray(arrays[name])
        h.update(name.encode())
        h.update(str(a.dtype).encode())
        h.update(str(a.shape).encode())
        h.update(a.tobytes())
    body = {k: v for k, v in meta.items() if k != "digest"}
    h.update(json.dumps(body, sort_keys=True).encode())
    return h.hexdigest()


def _float(x: float):
    return x if math.isfinite(x) else str(x)


def save_checkpoint(path, state, params: ANMParams, *, task_name: str = "") -> Path:
    """Write ``state`` and ``params`` to ``path`` (atomic; parent folders are created)."""
    arrays = _arrays(state)
    meta = {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "anmrehab_version": package_version(),
        "params": params.to_dict(),
        "params_digest": params.digest(),
        "task_name": task_name,
        "cycle": int(state.cycle),
        "elite_fitness": _float(float(state.elite_fitness)),
        "history_fitness": [_float(float(x)) for x in state.history_fitness],
        "history_level": list(state.history_level),
        "carry_over": [[int(c), _float(float(v))] for c, v in state.carry_over],
        "rng": state.rng.bit_generator.state,
    }
    meta["digest"] = _digest(arrays, meta)
    buf = io.BytesIO()
    np.savez_compressed(buf, meta=np.array(json.dumps(meta)), **arrays)
    return atomic_write_bytes(path, buf.getvalue())


def _unfloat(x) -> float:
    return float(x)


def read_meta(path) -> dict:
    """The ``meta`` record of a checkpoint, checked for format and version only."""
    return _open(path)[0]


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a pipe"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    return "not a regular file"


def _open(path):
    p = Path(path)
    try:
        st = p.stat()
    except FileNotFoundError:
        raise CheckpointError(f"{path}: no such checkpoint file") from None
    except (OSError, ValueError) as exc:
        raise CheckpointError(f"{path}: cannot be read ({getattr(exc, 'strerror', exc)})") from None
    if not stat.S_ISREG(st.st_mode):
        raise CheckpointError(
            f"{path}: is {_kind(st.st_mode)}, not a checkpoint file; pass the checkpoint.npz "
            "of a run folder"
        )
    try:
        with open(p, "rb") as fh:
            magic = fh.read(4)
    except OSError as exc:
        raise CheckpointError(
            f"{path}: cannot be read ({exc.strerror or exc}); check its permissions"
        ) from None
    if magic != b"PK\x03\x04":  # every .npz is a zip archive
        raise CheckpointError(
            f"{path}: not an anmrehab checkpoint (not an .npz archive); pass the "
            "checkpoint.npz of a run folder"
        )
    try:
        with np.load(p, allow_pickle=False) as z:
            data = {k: z[k] for k in z.files}
    except (
        zipfile.BadZipFile,
        EOFError,
        OSError,
        ValueError,
        KeyError,
        zipfile.LargeZipFile,
        RuntimeError,
    ) as exc:
        raise CheckpointError(
            f"{path}: truncated or corrupt checkpoint ({type(exc).__name__}: {exc}); "
            "use another checkpoint or start afresh"
        ) from None
    except Exception as exc:  # zlib.error and friends from a damaged member
        raise CheckpointError(
            f"{path}: truncated or corrupt checkpoint ({type(exc).__name__}: {exc})"
        ) from None
    if "meta" not in data:
        raise CheckpointError(f"{path}: not an anmrehab checkpoint (no meta record)")
    text = str(data.pop("meta"))
    try:
        head = json.loads(text) if len(text) < MAX_META_CHARS else None
    except (json.JSONDecodeError, RecursionError):
        head = None
    if not isinstance(head, dict):
        raise CheckpointError(f"{path}: corrupt checkpoint (meta is not a JSON object)")
    if head.get("format") != FORMAT:
        raise CheckpointError(f"{path}: not an anmrehab checkpoint (format {head.get('format')!r})")
    meta = head
    if meta.get("format_version") != FORMAT_VERSION:
        raise CheckpointError(
            f"{path}: checkpoint format version {meta.get('format_version')!r}, this anmrehab "
            f"reads version {FORMAT_VERSION}; re-create it with anmrehab "
            f"{meta.get('anmrehab_version', '?')} or start afresh"
        )
    try:
        CheckpointMeta.model_validate_json(text)
    except ValidationError as exc:
        raise CheckpointError(
            f"{path}: corrupt checkpoint ({message(exc, 'meta', {})}); use another checkpoint "
            "or start afresh"
        ) from None
    return meta, data


def load_checkpoint(path, params: ANMParams | None = None):
    """Read a checkpoint; return ``(state, params)``.

    Raises :class:`CheckpointError` for a missing, truncated or corrupt file, another format
    version, or (when ``params`` is given) parameters that differ from the checkpoint's.
    """
    meta, data = _open(path)
    if meta.get("digest") != _digest(data, meta):
        raise CheckpointError(f"{path}: corrupt checkpoint (its digest does not match)")
    try:
        stored = ANMParams.from_dict(meta["params"])
    except Exception as exc:
        raise CheckpointError(f"{path}: checkpoint parameters are unreadable ({exc})") from None
    if params is not None and params != stored:
        diff = ", ".join(
            f"{k}: checkpoint {a!r} vs asked {b!r}" for k, (a, b) in stored.diff(params).items()
        )
        raise CheckpointError(
            f"{path}: made with other parameters ({diff}); run with the checkpoint's "
            "parameters or start afresh"
        )
    rng_state = meta["rng"]
    try:
        bitgen = getattr(np.random, rng_state["bit_generator"])()
        bitgen.state = rng_state
    except Exception as exc:
        raise CheckpointError(f"{path}: the saved random generator is unusable ({exc})") from None
    s, m = data["raster"].shape[:2]
    offset = data.get("offset", np.zeros((s, m), np.int64))
    elite_offset = data.get("elite_offset", np.zeros(m, np.int64))
    if (
        offset.shape != (s, m)
        or elite_offset.shape != (m,)
        or max(np.abs(offset).max(initial=0), np.abs(elite_offset).max(initial=0))
        > stored.shift_max
    ):
        raise CheckpointError(
            f"{path}: corrupt checkpoint (timing offsets of shape {offset.shape} and "
            f"{elite_offset.shape} for {s} subnets of {m} neurons, or beyond shift_max="
            f"{stored.shift_max}); use another checkpoint or start afresh"
        )
    state = ANMState(
        genome=Genome(*(data[f"genome_{f}"] for f in FIELDS)),
        raster=data["raster"],
        elite=Genome(*(data[f"elite_{f}"] for f in FIELDS)),
        elite_raster=data["elite_raster"],
        elite_fitness=_unfloat(meta["elite_fitness"]),
        masks=data["masks"],
        mask=data["mask"],
        cycle=int(meta["cycle"]),
        input_lines=data["input_lines"],
        rng=np.random.Generator(bitgen),
        history_fitness=[_unfloat(x) for x in meta["history_fitness"]],
        history_level=list(meta["history_level"]),
        carry_over=[(int(c), _unfloat(v)) for c, v in meta.get("carry_over", [])],
        offset=offset.astype(np.int64),
        elite_offset=elite_offset.astype(np.int64),
    )
    return state, stored
