"""Run specs, pure execution, history encoding and the resumable store."""

import json

import numpy as np
import pytest

from anmrehab.anm import ANMParams
from anmrehab.errors import OptionError
from anmrehab.experiments.framework.chain import execute
from anmrehab.experiments.framework.history import (
    at_cycle,
    decode_history,
    encode_history,
    stage_history,
)
from anmrehab.experiments.framework.spec import RunSpec, Stage, stable_hash
from anmrehab.experiments.framework.store import RunStore, run_specs
from anmrehab.experiments.scales import SCALES
from anmrehab.experiments.world import movements as world
from anmrehab.experiments.world import perpetual, transfer
from anmrehab.parallel import SerialExecutor

SMALL = ANMParams(n_subnets=4, neurons_per_subnet=8, n_high_level=4, block=4)


def spec(key="up-lift", seed=0, cycles=10, **kw):
    stages = kw.pop("stages", (Stage(world.RANDOM, key, cycles, snapshots=(min(5, cycles),)),))
    return RunSpec("test", key, seed, stages, SMALL, **kw)


def test_stable_hash_is_fixed():
    # SHA-256 based: the same in every process (Python's hash() is salted per process).
    assert stable_hash("perpetual/up-lift") == stable_hash("perpetual/up-lift")
    assert stable_hash("a") != stable_hash("b")
    assert stable_hash("a") == int.from_bytes(
        bytes.fromhex("ca978112ca1bbdcafac231b39a23dc4da786eff8147c4e72b9807785afee48bb")[:8],
        "little",
    )


def test_execute_is_pure_and_order_free():
    a, b = spec("up-lift", 1), spec("shrug", 2)
    first = [execute(a)["stages"], execute(b)["stages"]]
    again = [execute(a)["stages"]]
    assert first[0] == again[0]
    assert execute(b)["stages"] == first[1]


def test_seed_and_key_change_the_stream():
    h = [stage_history(execute(s)["stages"][0]) for s in (spec(seed=0), spec(seed=1))]
    assert not np.array_equal(h[0], h[1])


def test_record_contents():
    rec = execute(spec())
    assert rec["spec"]["seed"] == 0 and rec["spec"]["params"]["neurons_per_subnet"] == 8
    assert rec["version"] and rec["spec_digest"] == spec().digest()
    st = rec["stages"][0]
    h = stage_history(st)
    assert len(h) == 10 and np.all(np.diff(h) <= 0)  # the elite is never lost
    assert st["first"] == h[0] and st["final"] == h[-1] and st["carry_over"] is None
    snap = st["snapshots"]["5"]
    assert snap["dtw"] == h[4] and np.asarray(snap["output"]).shape == (50, 3)
    assert st["best_constant"] == pytest.approx(
        float(np.abs(world.points("up-lift") - np.median(world.points("up-lift"), 0)).sum())
    )
    json.dumps(rec)  # JSON-ready


def test_history_encoding_roundtrip():
    h = [5.0, 5.0, 4.5, 4.5, 4.5, 3.25, 3.25]
    enc = encode_history(h)
    assert enc == [[0, 5.0], [2, 4.5], [5, 3.25]]
    assert decode_history(enc, len(h)).tolist() == h
    st = {"history": enc, "cycles": len(h)}
    assert [at_cycle(st, c) for c in (1, 2, 3, 6, 7)] == [5.0, 5.0, 4.5, 3.25, 3.25]
    assert np.isnan(at_cycle(st, 8))


def test_branches_start_from_the_same_state():
    stages = (
        Stage(world.RANDOM, world.ALL4, 8),
        Stage(world.RANDOM, "up-lift", 4, after=0),
        Stage(world.RANDOM, "up-lift", 4, after=0),
        Stage(world.RANDOM, "shrug", 4, after=1),
    )
    rec = execute(spec(stages=stages))
    s = rec["stages"]
    assert s[1] == s[2]  # same state, same generator state, same task: the same stage
    assert s[1]["carry_over"] is not None and s[1]["start_cycle"] == 8
    assert s[3]["start_cycle"] == 12


def test_transfer_source_is_the_perpetual_run_prefix():
    sc = SCALES.get_scale("world", "smoke")
    src = transfer.specs(sc, [0])[0]
    per = next(s for s in perpetual.specs(sc, [0]) if s.key == world.ALL4)
    a = stage_history(execute(src)["stages"][0])
    b = stage_history(execute(per)["stages"][0])
    assert np.array_equal(a, b[: len(a)])


def test_spec_validation():
    with pytest.raises(OptionError, match="scratch"):
        spec(stages=(Stage("up-lift", "up-lift", 3), Stage("up-lift", "shrug", 3)))
    with pytest.raises(OptionError, match="earlier"):
        spec(stages=(Stage("up-lift", "up-lift", 3), Stage("up-lift", "shrug", 3, after=1)))
    with pytest.raises(OptionError, match="snapshots"):
        spec(stages=(Stage("up-lift", "up-lift", 3, snapshots=(4,)),))
    with pytest.raises(OptionError, match="no stages"):
        spec(stages=())
    with pytest.raises(OptionError):
        world.points("shrugg")


def test_store_resumes_and_refuses_other_settings(tmp_path):
    store = RunStore(tmp_path)
    specs = [spec("up-lift", s, cycles=4) for s in range(3)]
    calls = []

    class Counting(SerialExecutor):
        def map_unordered(self, fn, items):
            items = list(items)
            calls.append(len(items))
            return super().map_unordered(fn, items)

    first = run_specs(specs, Counting(), store)
    assert calls == [3] and all(store.path(s).is_file() for s in specs)
    store.path(specs[1]).unlink()
    again = run_specs(specs, Counting(), store)
    assert calls == [3, 1]
    assert [r["stages"] for r in again.values()] == [r["stages"] for r in first.values()]
    other = RunSpec("test", "up-lift", 0, specs[0].stages, SMALL.replace(block=8))
    with pytest.raises(OptionError, match="other settings"):
        store.load(other)


def test_the_time_per_cycle_leaves_the_compiling_first_cycle_out(monkeypatch):
    import time

    from anmrehab.anm import ANM
    from anmrehab.experiments.framework.chain import time_per_unit

    step, calls = ANM.step, []

    def slow(self):  # the first cycle as numba compiling on a fresh install
        calls.append(1)
        if len(calls) == 1:
            time.sleep(0.5)
        return step(self)

    monkeypatch.setattr(ANM, "step", slow)
    per_cycle, n = time_per_unit(spec(cycles=20), seconds=0.05)
    assert n >= 1 and len(calls) == n + 1 and per_cycle < 0.1, (per_cycle, n)
