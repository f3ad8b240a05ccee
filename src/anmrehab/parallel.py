"""One executor interface for many independent runs: serial, local processes, or Dask.

Every experiment run is a pure function of a small picklable spec, so it does not matter where
or in what order runs execute: the results are identical whatever the executor or the number
of workers. An executor only has to apply a function to items and hand back each result with
its item, in whatever order they finish:

>>> with make_executor(workers=1) as ex:
...     sorted(r for _, r in ex.map_unordered(abs, [-2, 1]))
[1, 2]

- :class:`SerialExecutor`: in this process, one item after the other (``workers=1``).
- :class:`ProcessExecutor`: a local pool of worker processes (the default: all cores). Workers
  are forked from a clean ``forkserver`` process, never from the caller, whose threads (a
  progress bar, say) could otherwise be copied mid-lock.
- :class:`~anmrehab.cluster.DaskExecutor`: a Dask distributed cluster
  (``scheduler="tcp://HOST:PORT"``), with its faults turned into one clear error
  (:mod:`anmrehab.cluster`).

**Processes die with their caller.** A local worker watches the process that started the pool
(a pidfd where Linux has one, else a poll every second) and exits at once when it ends, be it
``kill -9``; the ``forkserver`` and multiprocessing's resource tracker then end too, as they
stay up only while a worker holds their pipes. On an error or Ctrl-C the pool's running runs
are terminated rather than waited for (a run is pure: resuming computes it again).
"""

from __future__ import annotations

import multiprocessing as mp
import multiprocessing.util as mp_util
import os
import select
import signal
import threading
import time
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from typing import Any

from anmrehab.cluster import DaskExecutor
from anmrehab.errors import OptionError
from anmrehab.resources import available_cores, cap_workers
from anmrehab.scheduler import parse_scheduler

__all__ = [
    "DaskExecutor",
    "Executor",
    "ProcessExecutor",
    "SerialExecutor",
    "available_cores",
    "make_executor",
    "parse_scheduler",
]


class Executor:
    """Apply a function to items, yielding ``(item, result)`` pairs as runs finish.

    Use as a context manager; :meth:`close` releases workers or connections.
    """

    #: A short description for manifests and progress lines, e.g. ``"processes (2 workers)"``.
    description: str = "executor"
    #: How many items can run at once.
    workers: int = 1
    #: Whether the items run on this machine (its memory and cores are what they get).
    local: bool = True

    def map_unordered(self, fn: Callable[[Any], Any], items: Iterable) -> Iterator[tuple]:
        raise NotImplementedError

    def close(self) -> None:
        """Release workers or connections (idempotent)."""

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class SerialExecutor(Executor):
    """Run items one after the other in this process."""

    description = "serial (1 worker, in-process)"
    workers = 1

    def map_unordered(self, fn, items):
        for item in items:
            yield item, fn(item)


# ----------------------------------------------------------------------------- lifetime
#: Seconds between two checks that the caller is alive, where the system has no pidfd.
WATCH_INTERVAL_S = 1.0


#: Seconds a worker told to stop may take to end by itself before it is ended at once.
STOP_GRACE_S = 5.0


def _watch(pid: int) -> None:
    """Block until process ``pid`` has ended, then stop this process (:func:`_stop`)."""
    try:
        fd = os.pidfd_open(pid)
    except (AttributeError, OSError):  # not Linux ≥ 5.3: poll instead
        while True:
            time.sleep(WATCH_INTERVAL_S)
            try:
                os.kill(pid, 0)
            except ProcessLookupError:
                break
            except PermissionError:  # pragma: no cover - the pid was reused by another user
                break
    else:
        select.select([fd], [], [])  # a pidfd becomes readable when its process ends
    os.kill(os.getpid(), signal.SIGTERM)
    time.sleep(STOP_GRACE_S)
    os._exit(EXIT_ORPHANED)


#: Exit status of a worker whose caller ended (killed, or exited without closing the pool).
EXIT_ORPHANED = 70


def _stop(signum, frame):
    """SIGTERM in a worker: end now (between two kernel calls), after multiprocessing's exit
    handlers have released what the worker holds (numba's threading layer registers a lock
    that would otherwise be reported as leaked). The pool's own loop would catch a
    ``SystemExit`` and wait for more work, so the process ends with ``os._exit``."""
    mp_util._run_finalizers(0)  # what multiprocessing runs at a worker's normal exit
    mp_util._run_finalizers()
    os._exit(EXIT_ORPHANED)


def _worker_start(caller: int) -> None:
    """Worker initializer. Ctrl-C is the caller's to handle (workers are cancelled or
    stopped); SIGTERM ends a worker cleanly; and a worker ends within a moment of its caller,
    however the caller ended (``kill -9`` included): a daemon thread waits on the caller's
    pidfd."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, _stop)
    threading.Thread(target=_watch, args=(caller,), name="anmrehab-lifeline", daemon=True).start()


class ProcessExecutor(Executor):
    """A local pool of ``workers`` processes (``concurrent.futures`` on a forkserver)."""

    def __init__(self, workers: int | None = None, *, preload: tuple[str, ...] = ()):
        self.workers = int(workers) if workers is not None else available_cores()
        if self.workers < 1:
            raise OptionError(f"workers must be ≥ 1, got {workers}")
        self.description = f"processes ({self.workers} workers)"
        # One BLAS thread per worker: every run is single-threaded and the runs go in
        # parallel; pycma's small eigendecompositions ran ~10x slower with OpenBLAS threads on
        # a busy machine. The worker processes inherit this environment.
        for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
            os.environ.setdefault(var, "1")
        method = "forkserver" if "forkserver" in mp.get_all_start_methods() else "spawn"
        ctx = mp.get_context(method)
        if method == "forkserver" and preload:
            ctx.set_forkserver_preload(list(preload))
        self._pool = ProcessPoolExecutor(
            max_workers=self.workers,
            mp_context=ctx,
            initializer=_worker_start,
            initargs=(os.getpid(),),
        )

    def map_unordered(self, fn, items):
        pending = {self._pool.submit(fn, item): item for item in items}
        try:
            while pending:
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for fut in done:
                    item = pending.pop(fut)
                    yield item, fut.result()
        finally:
            for fut in pending:
                fut.cancel()

    def close(self, *, abort: bool = False) -> None:
        """Shut the pool down; with ``abort`` (an error or Ctrl-C) the running runs are
        terminated at once rather than waited for (they are recomputed on resume)."""
        pool, self._pool = getattr(self, "_pool", None), None
        if pool is None:
            return
        if abort:
            # concurrent.futures has no public way to stop running work before Python 3.14
            # (terminate_workers); its pool keeps the worker processes in ``_processes``
            processes = list((getattr(pool, "_processes", None) or {}).values())
            pool.shutdown(wait=False, cancel_futures=True)
            for proc in processes:
                if proc.is_alive():
                    proc.terminate()  # SIGTERM: the worker exits cleanly (_stop)
            deadline = time.monotonic() + STOP_GRACE_S
            for proc in processes:
                proc.join(timeout=max(0.0, deadline - time.monotonic()))
                if proc.is_alive():
                    proc.kill()
                    proc.join(timeout=1)
        pool.shutdown(wait=True, cancel_futures=True)

    def __exit__(self, exc_type, *exc) -> None:
        self.close(abort=exc_type is not None)


def make_executor(
    workers: int | None = None, scheduler: str | None = None, *, preload: tuple[str, ...] = ()
) -> Executor:
    """The executor for ``--workers W`` / ``--scheduler ADDRESS``.

    ``scheduler`` wins if given (the cluster decides its own worker count, so ``workers`` must
    then be None). Otherwise ``workers == 1`` is serial and anything else (default: every
    available core) a local process pool; ``preload`` names modules each worker imports once.
    """
    if workers is not None and (isinstance(workers, bool) or int(workers) < 1):
        raise OptionError(f"--workers must be an integer ≥ 1, got {workers!r}")
    if scheduler is not None:
        if workers is not None:
            raise OptionError(
                "--workers and --scheduler exclude each other: a Dask cluster has its own workers"
            )
        return DaskExecutor(scheduler)
    n = available_cores() if workers is None else cap_workers(int(workers))
    if n == 1:
        return SerialExecutor()
    return ProcessExecutor(n, preload=preload)
