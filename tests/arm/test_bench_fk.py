"""The FK benchmark runs at a tiny size and its numbers are self-consistent."""

import importlib.util
from pathlib import Path

BENCH = Path(__file__).resolve().parents[2] / "benchmarks" / "bench_fk_parts.py"


def test_measure_fk_at_tiny_size():
    spec = importlib.util.spec_from_file_location("bench_fk_parts", BENCH)
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    r = bench.measure_fk(n=300, repeats=1)
    assert r["n"] == 300 and r["max_abs_diff_m"] < 1e-9
    assert set(r["total_s"]) == {
        "fingertip_batch",
        "fingertip_motors_nb",
        "mujoco_loop",
        "reference",
    }
    assert all(t > 0 for t in r["total_s"].values())
    ratio = r["ratio"]["mujoco_loop / fingertip_batch"]
    assert ratio == r["total_s"]["mujoco_loop"] / r["total_s"]["fingertip_batch"]
