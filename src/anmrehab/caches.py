"""numba's kernel cache, matplotlib's config folder and anmrehab's own cache: always somewhere
writable.

numba caches each compiled kernel (``@njit(cache=True)``) beside its source, in the package's
``__pycache__``, or else in the user's cache folder (``~/.cache/numba``). When neither can be
written (a read-only install used by an account without a writable home, say), numba refuses
to import the kernels at all ("no locator available"); matplotlib, in the same case, warns on
every start that it made a temporary folder. :func:`ensure_writable_caches`, run when
:mod:`anmrehab` is imported and before numba or matplotlib are, then points
``NUMBA_CACHE_DIR`` and ``MPLCONFIGDIR`` at the first writable folder of
``$XDG_CACHE_HOME/anmrehab/<tool>`` (``~/.cache/anmrehab/<tool>``) and a folder of this user's
in the system's temporary directory. A variable set by the user always wins.

anmrehab's own cache (:func:`cache_folder`: the synthetic TRSP stand-in, say) follows the same
rule: ``$ANMREHAB_CACHE_DIR/<what>`` if the user set it, else the first writable of
``$XDG_CACHE_HOME/anmrehab/<what>`` and this user's folder in the temporary directory; None
(nothing cached) when none can be written.
"""

from __future__ import annotations

import os
import stat
import sys
import tempfile
from collections.abc import Mapping
from pathlib import Path

__all__ = ["CACHE_VARIABLE", "cache_dirs_for", "cache_folder", "ensure_writable_caches"]


def _writable(folder: Path) -> bool:
    """Whether ``folder`` (created if missing) takes a new file."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, name = tempfile.mkstemp(dir=folder, prefix=".anmrehab-probe-")
        os.close(fd)
        os.unlink(name)
    except OSError:
        return False
    return True


def _home_dir(env: Mapping[str, str], xdg: str, default: str) -> Path | None:
    base = env.get(xdg) or (str(Path(env["HOME"]) / default) if env.get("HOME") else "")
    return Path(base) if base else None


def _private_temp(tool: str) -> Path | None:
    """This user's folder for ``tool`` in the temporary directory (None if another owns it)."""
    uid = os.getuid() if hasattr(os, "getuid") else 0
    folder = Path(tempfile.gettempdir()) / f"anmrehab-{tool}-{uid}"
    try:
        folder.mkdir(mode=0o700, exist_ok=True)
        st = os.lstat(folder)
    except OSError:
        return None
    if not stat.S_ISDIR(st.st_mode) or (hasattr(os, "getuid") and st.st_uid != uid):
        return None
    return folder


def _fallback(tool: str, env: Mapping[str, str]) -> str | None:
    cache = _home_dir(env, "XDG_CACHE_HOME", ".cache")
    for folder in (cache / "anmrehab" / tool if cache else None, _private_temp(tool)):
        if folder is not None and _writable(folder):
            return str(folder)
    return None  # nowhere to write: the tool says so itself


#: The variable that moves anmrehab's own cache (:func:`cache_folder`).
CACHE_VARIABLE = "ANMREHAB_CACHE_DIR"


def cache_folder(what: str, env: Mapping[str, str] | None = None) -> Path | None:
    """A writable folder for anmrehab's cache of ``what`` (made if missing), or None.

    ``$ANMREHAB_CACHE_DIR/<what>`` when the variable is set (None if that cannot be written:
    the user's choice is not second-guessed), else the first writable of
    ``$XDG_CACHE_HOME/anmrehab/<what>`` (``~/.cache/anmrehab/<what>``) and
    ``anmrehab-<what>-<uid>`` in the temporary directory (this user's own, mode 0700).
    """
    env = os.environ if env is None else env
    chosen = env.get(CACHE_VARIABLE)
    if chosen:
        folder = Path(chosen) / what
        return folder if _writable(folder) else None
    found = _fallback(what, env)
    return Path(found) if found else None


def cache_dirs_for(package: Path, env: Mapping[str, str]) -> dict[str, str]:
    """The variables to set (``NUMBA_CACHE_DIR``, ``MPLCONFIGDIR``) for a process running the
    kernels under ``package`` with environment ``env``; empty when the tools' own folders do."""
    out = {}
    if not env.get("NUMBA_CACHE_DIR") and not os.access(package, os.W_OK):
        cache = _home_dir(env, "XDG_CACHE_HOME", ".cache")
        if cache is None or not _writable(cache / "numba"):  # numba's own user-wide cache
            folder = _fallback("numba", env)
            if folder:
                out["NUMBA_CACHE_DIR"] = folder
    if not env.get("MPLCONFIGDIR"):
        config = _home_dir(env, "XDG_CONFIG_HOME", ".config")
        if config is None or not _writable(config / "matplotlib"):
            folder = _fallback("matplotlib", env)
            if folder:
                out["MPLCONFIGDIR"] = folder
    return out


def ensure_writable_caches(package: Path) -> None:
    """Set the variables of :func:`cache_dirs_for` in this process; an already imported numba
    is told to read them again."""
    found = cache_dirs_for(package, os.environ)
    os.environ.update(found)
    config = sys.modules.get("numba.core.config")
    if "NUMBA_CACHE_DIR" in found and config is not None:
        config.reload_config()
