"""Time our forward kinematics against MuJoCo's ``mj_kinematics`` on the same configurations.

Compared, on ``n`` random 7-joint configurations inside the joint limits (one seed):

- ``fingertip_batch``: our numba kernel, all ``n`` at once (parallel over configurations);
- ``fingertip_motors_nb``: the learner's serial kernel, motors 1-4 (joints 5-7 at rest), in
  chunks of 50 points as the learner calls it;
- ``mujoco_loop``: a Python loop that sets ``qpos``, calls ``mj_kinematics`` and reads the
  fingertip site, which is how one would use MuJoCo for the same job;
- ``reference``: the readable NumPy reference on a subsample, for scale.

Run ``python benchmarks/bench_fk_parts.py [n] [repeats]``; :func:`measure_fk` returns the
numbers. Times are the median over ``repeats`` runs after one warm-up run. The run also checks
that both agree (max difference in metres).
"""

from __future__ import annotations

import os
import statistics
import sys
import time
from collections.abc import Callable

import numpy as np

SEED = 20240913
CHUNK = 50  # the learner decodes 50-point trajectories
N_REFERENCE = 2000  # the NumPy reference is timed on this many configurations


def _median_time(fn: Callable[[], object], repeats: int) -> float:
    fn()  # warm up: numba dispatch and caches, MuJoCo data
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def measure_fk(n: int = 100_000, repeats: int = 3) -> dict:
    """Time the FK variants on ``n`` configurations; return seconds, ratios and settings.

    Keys: ``total_s`` (seconds for all ``n``: ``fingertip_batch``, ``fingertip_motors_nb``,
    ``mujoco_loop``, and ``reference`` scaled from ``N_REFERENCE``), ``per_config_ns``,
    ``ratio`` (``mujoco_loop`` time over ``fingertip_batch`` and over ``fingertip_motors_nb``;
    > 1 means ours is faster), ``max_abs_diff_m`` and the settings (``n``, ``repeats``, seed,
    numba threads and threading layer, load average).
    """
    import mujoco
    import numba

    from anmrehab.arm.joints import LIMITS_DEG, REST_DEG
    from anmrehab.arm.kinematics import fingertip_batch, fingertip_motors_nb, fingertip_reference
    from anmrehab.arm.mjcf import FINGERTIP_SITE, load_model

    rng = np.random.default_rng(SEED)
    q = rng.uniform(LIMITS_DEG[:, 0], LIMITS_DEG[:, 1], size=(n, LIMITS_DEG.shape[0]))
    q_motors = q.copy()
    q_motors[:, 4:] = REST_DEG[4:]
    q_rad = np.deg2rad(q)
    motors_t = np.ascontiguousarray(q_motors[:, :4].T)
    n_chunks = -(-n // CHUNK)
    motor_chunks = [
        np.ascontiguousarray(motors_t[:, i * CHUNK : (i + 1) * CHUNK]) for i in range(n_chunks)
    ]
    out_chunks = [np.empty((c.shape[1], 3)) for c in motor_chunks]

    model = load_model()
    data = mujoco.MjData(model)
    site = model.site(FINGERTIP_SITE).id
    mj_out = np.empty((n, 3))

    def mujoco_loop():
        for k in range(n):
            data.qpos[:] = q_rad[k]
            mujoco.mj_kinematics(model, data)
            mj_out[k] = data.site_xpos[site]

    def motors_kernel():
        for a, out in zip(motor_chunks, out_chunks):
            fingertip_motors_nb(a, out)

    def reference():
        for row in q[:N_REFERENCE]:
            fingertip_reference(row)

    t_batch = _median_time(lambda: fingertip_batch(q), repeats)
    t_motors = _median_time(motors_kernel, repeats)
    t_mujoco = _median_time(mujoco_loop, repeats)
    t_ref = _median_time(reference, 1) * n / min(n, N_REFERENCE)

    ours = fingertip_batch(q)
    mujoco_loop()
    diff = float(np.abs(ours - mj_out).max())
    total = {
        "fingertip_batch": t_batch,
        "fingertip_motors_nb": t_motors,
        "mujoco_loop": t_mujoco,
        "reference": t_ref,
    }
    return {
        "n": n,
        "repeats": repeats,
        "seed": SEED,
        "total_s": total,
        "per_config_ns": {k: 1e9 * v / n for k, v in total.items()},
        "ratio": {
            "mujoco_loop / fingertip_batch": t_mujoco / t_batch,
            "mujoco_loop / fingertip_motors_nb": t_mujoco / t_motors,
        },
        "max_abs_diff_m": diff,
        "numba_threads": numba.get_num_threads(),
        "threading_layer": _threading_layer(),
        "load_average": os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan"),
    }


def _threading_layer() -> str:
    import numba

    try:
        return numba.threading_layer()
    except ValueError:  # no parallel kernel has run yet
        return "unknown"


def main(argv: list[str]) -> None:
    n = int(argv[1]) if len(argv) > 1 else 100_000
    repeats = int(argv[2]) if len(argv) > 2 else 3
    r = measure_fk(n, repeats)
    print(
        f"forward kinematics, {r['n']:,} configurations, median of {r['repeats']} "
        f"(numba {r['numba_threads']} threads, {r['threading_layer']}; "
        f"load average {r['load_average']:.2f})"
    )
    for name, seconds in r["total_s"].items():
        print(f"  {name:22s} {seconds * 1e3:10.2f} ms   {r['per_config_ns'][name]:9.1f} ns/config")
    for name, ratio in r["ratio"].items():
        print(f"  {name:38s} {ratio:8.1f}×")
    print(f"  max |ours − MuJoCo| = {r['max_abs_diff_m']:.2e} m")


if __name__ == "__main__":
    main(sys.argv)
