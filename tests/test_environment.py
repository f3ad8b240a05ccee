"""The test run itself: numba's cache outside the source tree, hypothesis derandomised in CI."""

import os
from pathlib import Path

import numba
from hypothesis import settings

import anmrehab
from anmrehab.anm.cytoskeleton import simulate_population
from tests.conftest import hypothesis_profile

SOURCE = Path(anmrehab.__file__).resolve().parent


def test_numba_caches_outside_the_source_tree():
    cache = Path(numba.config.CACHE_DIR).resolve()
    assert numba.config.CACHE_DIR and cache == Path(os.environ["NUMBA_CACHE_DIR"]).resolve()
    assert SOURCE not in cache.parents and cache != SOURCE
    simulate_population.enable_caching()  # the locator a compiled kernel writes through
    where = Path(simulate_population._cache._cache_path).resolve()
    assert cache in where.parents, where


def test_ci_selects_the_derandomised_profile():
    assert hypothesis_profile({"CI": "1"}) == "ci"
    assert hypothesis_profile({"CI": "true", "HYPOTHESIS_PROFILE": "dev"}) == "dev"
    assert hypothesis_profile({}) == hypothesis_profile({"CI": "0"}) == "dev"
    assert settings.get_profile("ci").derandomize
    assert settings.default.derandomize == (hypothesis_profile(os.environ) == "ci")
