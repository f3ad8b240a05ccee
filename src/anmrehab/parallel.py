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
- :class:`DaskExecutor`: a Dask distributed cluster (``scheduler="tcp://HOST:PORT"``). Dask is
  the engine; it is imported only here, and a missing install raises
  :class:`~anmrehab.errors.MissingExtraError` naming the extra to install.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import re
import signal
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from typing import Any

from anmrehab.errors import MissingExtraError, OptionError

__all__ = [
    "DaskExecutor",
    "Executor",
    "ProcessExecutor",
    "SerialExecutor",
    "available_cores",
    "make_executor",
    "parse_scheduler",
]

#: Seconds to wait for a Dask scheduler to answer before giving up with a clear error.
CONNECT_TIMEOUT_S = 5.0
#: Seconds to wait for a reachable Dask scheduler to have at least one worker.
WORKER_TIMEOUT_S = 15.0

_ADDRESS = re.compile(
    r"^(?P<proto>tcp|tls)://(?P<host>\[[0-9a-fA-F:]+\]|[A-Za-z0-9_.\-]+)"
    r":(?P<port>\d{1,5})/?$"
)


def available_cores() -> int:
    """Cores this process may run on (its CPU affinity where the OS tells it)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


class Executor:
    """Apply a function to items, yielding ``(item, result)`` pairs as runs finish.

    Use as a context manager; :meth:`close` releases workers or connections.
    """

    #: A short description for manifests and progress lines, e.g. ``"processes (2 workers)"``.
    description: str = "executor"
    #: How many items can run at once.
    workers: int = 1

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


def _ignore_sigint() -> None:
    """Worker initializer: Ctrl-C is the caller's to handle; workers finish or are cancelled."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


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
            max_workers=self.workers, mp_context=ctx, initializer=_ignore_sigint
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

    def close(self) -> None:
        pool, self._pool = getattr(self, "_pool", None), None
        if pool is not None:
            pool.shutdown(wait=True, cancel_futures=True)


def parse_scheduler(address: str) -> str:
    """Check a Dask scheduler address (``tcp://HOST:PORT`` or ``tls://HOST:PORT``).

    Returns it normalised (no trailing slash); raises :class:`OptionError` saying what a valid
    address looks like.
    """
    m = _ADDRESS.match(str(address).strip())
    if m is None or not 0 < int(m["port"]) < 65536:
        raise OptionError(
            f"--scheduler {address!r}: not a Dask scheduler address; give tcp://HOST:PORT "
            f"(e.g. tcp://127.0.0.1:8786, what `dask scheduler` prints)"
        )
    return f"{m['proto']}://{m['host']}:{int(m['port'])}"


class DaskExecutor(Executor):
    """Send items to a Dask distributed cluster: ``Client(address).submit`` / ``as_completed``.

    Raises :class:`OptionError` within :data:`CONNECT_TIMEOUT_S` seconds if the scheduler cannot
    be reached, and :class:`MissingExtraError` if ``distributed`` is not installed.
    """

    def __init__(
        self,
        address: str,
        *,
        connect_timeout: float = CONNECT_TIMEOUT_S,
        worker_timeout: float = WORKER_TIMEOUT_S,
    ):
        address = parse_scheduler(address)
        try:
            import distributed
        except ImportError:
            raise MissingExtraError(
                "the Dask executor (--scheduler) needs dask.distributed; install it with "
                'pip install "anmrehab[dask]"'
            ) from None
        self._distributed = distributed
        try:
            self._client = distributed.Client(
                address, timeout=f"{connect_timeout}s", set_as_default=False
            )
        except (OSError, TimeoutError) as exc:
            raise OptionError(
                f"--scheduler {address}: cannot reach a Dask scheduler there within "
                f"{connect_timeout:g} s ({type(exc).__name__}); start one with "
                f"`dask scheduler` and `dask worker {address}`, or check the address"
            ) from None
        try:
            self._client.wait_for_workers(1, timeout=worker_timeout)
        except (TimeoutError, OSError):
            self._client.close()
            raise OptionError(
                f"--scheduler {address}: the scheduler has no workers after "
                f"{worker_timeout:g} s; start some with `dask worker {address}`"
            ) from None
        self.workers = max(
            1, sum(w.get("nthreads", 1) for w in self._client.scheduler_info()["workers"].values())
        )
        self.description = f"dask ({address}, {self.workers} worker threads)"

    def map_unordered(self, fn, items):
        items = list(items)
        futures = [self._client.submit(fn, item, pure=False) for item in items]
        index = {fut.key: i for i, fut in enumerate(futures)}
        try:
            for fut, result in self._distributed.as_completed(
                futures, loop=self._client.loop, with_results=True
            ):
                yield items[index[fut.key]], result
        finally:
            self._client.cancel([f for f in futures if not f.done()])

    def close(self) -> None:
        client, self._client = getattr(self, "_client", None), None
        if client is not None:
            client.close()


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
    n = available_cores() if workers is None else int(workers)
    if n == 1:
        return SerialExecutor()
    return ProcessExecutor(n, preload=preload)
