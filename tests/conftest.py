"""What every test run shares.

- **Numba's cache** goes to a folder in the system's temporary directory (one per user,
  kept between runs so that kernels compile once), never into the source tree: the variable
  is set before numba is first imported. An ``NUMBA_CACHE_DIR`` already set wins.
- **anmrehab's own cache** (the synthetic TRSP stand-in, :mod:`anmrehab.caches`) goes to a
  folder of its own in the temporary directory (one per user, kept between runs), never the
  user's: ``ANMREHAB_CACHE_DIR``, unless already set.
- **Hypothesis** runs derandomised in CI: with ``CI`` set (``.ci/run`` sets it) the ``ci``
  profile is loaded, whose examples follow from each test alone; ``HYPOTHESIS_PROFILE``
  chooses a profile by name.
- **Shared fixtures**: ``cli`` (the command line in this process, :func:`tests.helpers.run_cli`
  bound to ``capsys``) and ``tiny_trsp`` (the tiny synthetic TRSP tree, made once a run).
- **A fast default, the whole suite with** ``--full``. ``python -m pytest`` runs every test
  but the slow ones (:data:`SLOW`: real clusters, other processes and users, a browser, whole
  plans), marked ``slow``; ``python -m pytest --full`` (the README's command, and
  ``.ci/run``'s) runs them all. Tests named on the command line run whatever they are, and
  ``-m`` chooses by marker as usual.
"""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

import pytest
from hypothesis import settings


def numba_cache_dir() -> str:
    user = os.getuid() if hasattr(os, "getuid") else os.environ.get("USERNAME", "user")
    return str(Path(tempfile.gettempdir()) / f"anmrehab-numba-cache-{user}")


def anmrehab_cache_dir() -> str:
    user = os.getuid() if hasattr(os, "getuid") else os.environ.get("USERNAME", "user")
    return str(Path(tempfile.gettempdir()) / f"anmrehab-test-cache-{user}")


os.environ.setdefault("NUMBA_CACHE_DIR", numba_cache_dir())
os.environ.setdefault("ANMREHAB_CACHE_DIR", anmrehab_cache_dir())
if "numba" in sys.modules:  # imported before this file (a plugin): make it read the variable
    from numba.core.config import reload_config

    reload_config()

settings.register_profile("ci", derandomize=True, print_blob=True)
settings.register_profile("dev", settings.get_profile("default"))


def hypothesis_profile(env) -> str:
    """The profile for an environment: ``HYPOTHESIS_PROFILE``, else ``ci`` when ``CI`` is set
    (to anything but ``""``, ``0`` or ``false``), else ``dev``."""
    if env.get("HYPOTHESIS_PROFILE"):
        return env["HYPOTHESIS_PROFILE"]
    return "ci" if env.get("CI", "").lower() not in ("", "0", "false") else "dev"


PROFILE = hypothesis_profile(os.environ)
settings.load_profile(PROFILE)


def pytest_report_header(config):
    """Say which hypothesis profile and caches the run uses."""
    return [
        f"hypothesis profile: {PROFILE}",
        f"numba cache: {os.environ['NUMBA_CACHE_DIR']}",
        f"anmrehab cache: {os.environ['ANMREHAB_CACHE_DIR']}",
    ]


#: The slow tests (the beginnings of node ids: a module, or a test's name), in one
#: place so that marking them touches no test module. A pattern that matches no test fails the
#: run, so that a renamed test cannot leave the list unseen.
SLOW = (
    "tests/hostile/test_dask_faults.py",  # real Dask clusters, faults mid-run
    "tests/hostile/test_processes.py",  # processes of their own: kill -9, signals
    "tests/hostile/test_nonroot.py",  # subprocesses as the user nobody
    "tests/hostile/test_system.py::test_unreadable_data_is_one_line_as_another_user",
    "tests/hostile/test_folders.py::test_as_another_user",
    "tests/hostile/test_folders.py::test_force_writes_beside_the_users_files_and_keeps_them",
    "tests/hostile/test_completes.py::test_a_plan_is_written_whole",
    "tests/hostile/test_completes.py::test_a_trimmed_trial_is_noted_in_plan_md",
    "tests/report/test_reports_browser.py",  # Chromium
    "tests/plan/test_plan_browser.py",
    "tests/plan/test_plan.py",  # whole plans, learned
    "tests/plan/test_robot_stage.py::test_a_stage_outside_the_patients_range_is_refused",
    "tests/test_parallel.py::test_serial_processes_and_dask_give_identical_tables",
    "tests/experiments/test_toronto.py::test_smoke_writes_every_table_labelled_synthetic",
    "tests/experiments/test_cli.py::test_smoke_writes_every_file",
    "tests/experiments/test_resume.py::test_resume_after_sigkill_equals_uninterrupted",
    "tests/test_learning.py::test_learn_module_runs_as_script",
)


def pytest_addoption(parser):
    parser.addoption(
        "--full",
        action="store_true",
        help="run the slow tests too: the whole suite, as .ci/run does",
    )


def pytest_configure(config):
    config.addinivalue_line(
        "markers",
        "slow: a test of seconds to a minute (real processes, clusters, a browser); "
        "run with --full",
    )


def pytest_collection_modifyitems(config, items):
    """Mark :data:`SLOW`; without ``--full`` (or ``-m``) leave the slow tests out."""
    seen = set()
    for item in items:
        for pattern in SLOW:
            if item.nodeid.startswith(pattern):
                item.add_marker(pytest.mark.slow)
                seen.add(pattern)
    whole_run = not config.option.file_or_dir and not config.getoption("-k")
    unseen = [p for p in SLOW if p not in seen]
    if unseen and whole_run:
        raise pytest.UsageError(f"tests/conftest.py SLOW names no test: {unseen}")
    if config.getoption("--full") or config.getoption("-m") or config.option.file_or_dir:
        return  # the whole suite, a marker expression, or the tests named: as asked
    slow = [i for i in items if i.get_closest_marker("slow")]
    if slow:
        config.hook.pytest_deselected(items=slow)
        items[:] = [i for i in items if not i.get_closest_marker("slow")]


def pytest_report_collectionfinish(config, start_path, items):
    opts = config.option
    if not (config.getoption("--full") or config.getoption("-m") or opts.file_or_dir):
        return ["the slow tests are left out: run with --full for the whole suite"]
    return []


@pytest.fixture
def cli(capsys):
    """``cli(*argv) -> (exit status, stdout, stderr)``: ``anmrehab ARGV`` in this process."""
    from tests.helpers import run_cli

    return lambda *argv: run_cli(argv, capsys)


@pytest.fixture(scope="session")
def tiny_trsp(tmp_path_factory):
    """The tiny synthetic TRSP stand-in (seed 0, ``trsp synth --profile tiny``), made once a
    run; tests that change it work on a copy."""
    from anmrehab.data.trsp.synth import write_synthetic

    root = tmp_path_factory.mktemp("tiny_trsp")
    write_synthetic(root, seed=0, profile="tiny")
    return root
