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
"""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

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
