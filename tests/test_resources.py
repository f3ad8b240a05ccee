"""What the machine has, the memory estimate and the caches (``resources``, ``anm.memory``,
``caches``)."""

from __future__ import annotations

import os
import tempfile
import warnings

import numpy as np
import pytest

from anmrehab import resources
from anmrehab.anm import ANM, ANMParams
from anmrehab.anm.memory import memory_estimate
from anmrehab.caches import cache_dirs_for
from anmrehab.errors import OptionError
from anmrehab.tasks import CartesianTask


def test_the_estimate_covers_the_learners_arrays():
    p = ANMParams(n_subnets=4, neurons_per_subnet=9, n_high_level=4, block=2)
    t = np.linspace(0, 1, 30)
    pts = np.stack([t, 0.5 * t, 0.2 * np.sin(t)], 1)
    task = CartesianTask(pts, pts[::-1].copy(), np.array([[-1, -1, -1], [2, 2, 2]], float))
    anm = ANM(task, p, seed=0)
    st = anm.state
    held = sum(a.nbytes for a in (*st.genome.arrays(), *st.elite.arrays(), st.raster,
                                  st.elite_raster, st.masks))  # fmt: skip
    est = memory_estimate(p, 30, 30)
    assert held <= sum(est.values()) <= 20 * held + 200_000
    assert est["genomes"] >= sum(a.nbytes for a in st.genome.arrays())
    assert est["spike cache"] >= st.raster.nbytes


def test_the_estimate_grows_with_what_the_issue_found():
    base = sum(memory_estimate(ANMParams(), 50, 50).values())
    # the largest the schema allows (neurons_per_subnet=10^8 and tail_steps=10^9 are refused
    # by their bounds now)
    big = memory_estimate(ANMParams(neurons_per_subnet=4096, n_subnets=1024, grid=32), 50, 50)
    assert big["genomes"] > 20 * 2**30 > 1000 * base
    long = memory_estimate(
        ANMParams(tail_steps=100_000, n_subnets=1024, neurons_per_subnet=4096), 50, 50
    )
    assert long["spike cache"] > 200 * 2**30


def test_check_memory_refuses_with_the_estimate(monkeypatch):
    monkeypatch.setattr(resources, "available_memory", lambda: 2**30)
    with pytest.raises(OptionError, match=r"needs about 3\.\d GiB.*genomes.*1\.0 GiB available"):
        resources.check_memory({"genomes": 3 * 2**30}, what="this", fix="less")
    assert resources.check_memory({"genomes": 1}, what="this", fix="less") > 0


def test_workers_are_capped_at_the_cores():
    cores = resources.available_cores()
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        assert resources.cap_workers(cores + 5) == cores
        assert resources.cap_workers(1) == 1
    assert len(seen) == 1 and "using" in str(seen[0].message)


def test_caches_fall_back_when_nothing_is_writable(tmp_path, monkeypatch):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path / "tmp"))
    (tmp_path / "tmp").mkdir()
    blocked = tmp_path / "a-file"
    blocked.write_text("")  # nothing can be made below a file, not even by root
    env = {"XDG_CACHE_HOME": str(blocked / "cache"), "XDG_CONFIG_HOME": str(blocked / "cfg")}
    found = cache_dirs_for(blocked / "package", env)
    uid = os.getuid()
    assert found == {
        "NUMBA_CACHE_DIR": str(tmp_path / "tmp" / f"anmrehab-numba-{uid}"),
        "MPLCONFIGDIR": str(tmp_path / "tmp" / f"anmrehab-matplotlib-{uid}"),
    }
    assert cache_dirs_for(blocked, {**env, "NUMBA_CACHE_DIR": "x", "MPLCONFIGDIR": "y"}) == {}
    home = {"XDG_CACHE_HOME": str(tmp_path / "c"), "XDG_CONFIG_HOME": str(tmp_path / "g")}
    assert cache_dirs_for(blocked / "package", home) == {}  # the tools' own folders work
