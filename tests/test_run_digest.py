"""Whole learning runs give exactly what they gave before the learner's kernels were made
faster: the digests of ``scripts/run_digest.py`` (histories, elites, spike caches, masks,
generator states, outputs, a checkpoint resumed, a task switch, the ANM behind the learners'
API), recorded in ``tests/run_digests.json`` with the reference kernels."""

import importlib.util
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _script():
    spec = importlib.util.spec_from_file_location("run_digest", ROOT / "scripts/run_digest.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


RECORDED = json.loads((ROOT / "tests/run_digests.json").read_text())
SCRIPT = _script()


def test_every_recorded_run_is_still_a_run():
    assert set(RECORDED) == {*SCRIPT.RUNS, "total"}


@pytest.mark.parametrize("name", sorted(SCRIPT.RUNS))
def test_run_digest_unchanged(name):
    assert SCRIPT.RUNS[name]() == RECORDED[name]
