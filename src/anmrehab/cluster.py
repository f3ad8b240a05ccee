"""Runs on a Dask distributed cluster, with every fault ended in seconds by one clear line.

:class:`DaskExecutor` sends runs to a cluster (``--scheduler tcp://HOST:PORT``; see
``docs/scaling.md``). Dask is an optional extra (``pip install "anmrehab[dask]"``), imported
only here. What can go wrong, and what the user gets (:class:`~anmrehab.errors.ClusterError`,
one line, exit status 2), within the bounds below:

- **Not a scheduler there.** Before Dask is asked to connect, :func:`~anmrehab.scheduler.probe`
  opens the socket and reads the greeting every Dask server sends first, both within
  :data:`~anmrehab.scheduler.CONNECT_TIMEOUT_S`:
  nothing listening, a silent listener, an HTTP server (it waits for a request) and a server
  that sends a banner of its own (which Dask would read as a message length) are told apart
  and refused. Then Dask's own identity call, within the same time, must answer "Scheduler":
  a worker's address, a ``tls://`` address without Dask's TLS settings and a plain scheduler
  given as ``tls://`` (the handshake fails) are each one line (Dask would raise after 15 s).
- **No workers.** The scheduler must have a worker within :data:`WORKER_TIMEOUT_S`.
- **Workers without anmrehab, or with another version.** Every worker is asked for
  ``anmrehab.__version__`` (by the standard library's ``pkgutil.resolve_name``, which needs
  nothing of ours on the worker) before any run is sent; a worker that joins later and cannot
  import anmrehab fails its run, which is reported the same way.
- **Every worker gone mid-run.** A cluster that has no worker for :data:`WORKER_TIMEOUT_S`
  stops the reproduction; a worker lost and replaced in that time (a nanny restarting it, a
  job scheduler starting another) does not: Dask runs its runs again elsewhere.
- **Scheduler lost mid-run.** The finished runs are already recorded, so the error says to
  start the cluster again and rerun the same command, which resumes.
"""

from __future__ import annotations

import asyncio
import logging
import pkgutil
import ssl
import time

from anmrehab import __version__
from anmrehab.errors import ClusterError, MissingExtraError
from anmrehab.scheduler import (
    CONNECT_TIMEOUT_S,
    GREETING_KEY,
    check_versions,
    parse_scheduler,
    probe,
)

__all__ = [
    "CONNECT_TIMEOUT_S",
    "GREETING_KEY",
    "WORKER_TIMEOUT_S",
    "DaskExecutor",
    "check_versions",
    "parse_scheduler",
    "probe",
]

#: Seconds a cluster may have no worker (at the start, or after losing them all).
WORKER_TIMEOUT_S = 15.0
#: Seconds the connection to the scheduler may be down before the run stops.
LOST_TIMEOUT_S = 5.0
#: Seconds between two looks at the cluster while runs are in flight.
POLL_S = 0.25
#: Seconds between two counts of the workers.
COUNT_S = 2.0


def _distributed():
    try:
        import distributed
    except ImportError:
        raise MissingExtraError(
            "the Dask executor (--scheduler) needs dask.distributed; install it with "
            'pip install "anmrehab[dask]"'
        ) from None
    return distributed


def identify(distributed, address: str, timeout: float) -> None:
    """Ask the server at ``address`` who it is (Dask's ``identity`` call, with the TLS settings
    of Dask's configuration for ``tls://``), within ``timeout`` seconds; refuse anything but
    a scheduler with a :class:`ClusterError` that says what is there."""
    where = f"--scheduler {address}"

    async def ask():
        args = distributed.security.Security().get_connection_args("client")
        comm = await distributed.comm.connect(address, timeout=timeout, **args)
        try:
            await comm.write({"op": "identity", "reply": True})
            return await comm.read()
        finally:
            await comm.close()

    try:
        reply = asyncio.run(asyncio.wait_for(ask(), timeout))
    except TypeError as exc:
        if "ssl_context" not in str(exc):
            raise ClusterError(f"{where}: Dask could not connect ({exc})") from None
        raise ClusterError(
            f"{where}: tls:// needs Dask's TLS settings (distributed.comm.tls: the CA file and "
            f"the client's certificate and key), and none are set; set them, or give the "
            f"tcp:// address `dask scheduler` prints"
        ) from None
    except ssl.SSLError as exc:
        raise ClusterError(
            f"{where}: the TLS handshake failed ({exc.reason or exc}); a scheduler without TLS "
            f"is reached at tcp://, a TLS one with its certificates set in Dask's configuration"
        ) from None
    except distributed.comm.CommClosedError as exc:
        if not address.startswith("tls://"):
            raise ClusterError(
                f"{where}: the server closed the connection to Dask's identity call "
                f"({type(exc).__name__}); give the address `dask scheduler` prints"
            ) from None
        raise ClusterError(
            f"{where}: the TLS handshake failed (the server there may not speak TLS: a "
            f"scheduler without TLS is reached at tcp://HOST:PORT)"
        ) from None
    except (OSError, TimeoutError) as exc:
        raise ClusterError(
            f"{where}: no answer to Dask's identity call within {timeout:g} s "
            f"({type(exc).__name__}); give the address `dask scheduler` prints"
        ) from None
    kind = reply.get("type") if isinstance(reply, dict) else None
    if kind != "Scheduler":
        what = f"a Dask {str(kind).lower()}'s" if kind else "not a Dask scheduler's"
        its = (
            f" (its scheduler is {reply['scheduler']})"
            if isinstance(reply, dict) and (reply.get("scheduler"))
            else ""
        )
        raise ClusterError(
            f"{where}: this is {what} address, not the scheduler's{its}; give the address "
            f"`dask scheduler` prints"
        )


class _Quiet:
    """Silence Dask's own log lines (this module reports every fault in one line)."""

    NAMES = ("distributed", "tornado")

    def __enter__(self):
        names = [
            n
            for n in [*self.NAMES, *logging.root.manager.loggerDict]
            if n.split(".")[0] in self.NAMES
        ]
        self._levels = {}
        for name in dict.fromkeys(names):
            log = logging.getLogger(name)
            self._levels[name] = log.level
            log.setLevel(logging.CRITICAL + 1)
        return self

    def __exit__(self, *exc):
        for name, level in self._levels.items():
            logging.getLogger(name).setLevel(level)
        return False


def _quiet_loop(client) -> None:
    """Drop the "Task exception was never retrieved" reports of the client's own event loop
    for what a lost cluster leaves behind (gathers given up on, closed connections)."""
    loop = getattr(client.loop, "asyncio_loop", None)
    if loop is None:  # pragma: no cover - another event loop
        return

    def handler(loop, context):
        exc = context.get("exception")
        if exc is None or type(exc).__name__ in _LEFTOVERS or isinstance(exc, OSError):
            return
        loop.default_exception_handler(context)

    loop.set_exception_handler(handler)


#: What a lost cluster leaves in the client's event loop, reported by this module instead.
_LEFTOVERS = {"AllExit", "CancelledError", "FutureCancelledError", "CommClosedError"}


class DaskExecutor:
    """Send items to a Dask distributed cluster (the :class:`anmrehab.parallel.Executor`
    interface: ``map_unordered``, ``close``, a context manager). Every fault is a
    :class:`ClusterError` within the bounds of the module docstring."""

    #: The runs go to other machines: this machine's memory is not what they get.
    local = False

    def __init__(
        self,
        address: str,
        *,
        connect_timeout: float | None = None,
        worker_timeout: float | None = None,
    ):
        """``connect_timeout`` and ``worker_timeout`` default to :data:`CONNECT_TIMEOUT_S`
        and :data:`WORKER_TIMEOUT_S` (read when the executor is made)."""
        connect_timeout = CONNECT_TIMEOUT_S if connect_timeout is None else connect_timeout
        worker_timeout = WORKER_TIMEOUT_S if worker_timeout is None else worker_timeout
        self.address = address = parse_scheduler(address)
        self.worker_timeout = float(worker_timeout)
        self._client = None
        self._distributed = distributed = _distributed()
        probe(address, connect_timeout)
        self._quiet = _Quiet().__enter__()
        try:
            identify(distributed, address, connect_timeout)
            try:
                self._client = distributed.Client(
                    address, timeout=f"{connect_timeout}s", set_as_default=False
                )
            except (OSError, TimeoutError) as exc:
                raise ClusterError(
                    f"--scheduler {address}: the scheduler did not let us in within "
                    f"{connect_timeout:g} s ({type(exc).__name__}); check that it is a "
                    f"scheduler (not a worker) and that it runs the same Dask version"
                ) from None
            try:
                self._client.wait_for_workers(1, timeout=worker_timeout)
            except (TimeoutError, OSError):
                raise ClusterError(
                    f"--scheduler {address}: the scheduler has no workers after "
                    f"{worker_timeout:g} s; start some with `dask worker {address}`"
                ) from None
            found = self._client.run(
                pkgutil.resolve_name, "anmrehab:__version__", on_error="return"
            )
            check_versions(found)
        except BaseException:
            self.close()
            raise
        self.workers = max(1, sum(self._client.nthreads().values()))
        self.description = f"dask ({address}, {self.workers} worker threads)"
        _quiet_loop(self._client)
        self._down_since = self._empty_since = None
        self._next_count = 0.0

    # ------------------------------------------------------------------ health
    def _count_workers(self) -> int | None:
        """Workers the scheduler has now (None: it cannot be asked)."""
        client = self._client
        if client is None or client.status != "running":
            return None
        try:
            info = client.sync(
                client.scheduler.identity, n_workers=-1, callback_timeout=COUNT_S * 2
            )
        except Exception:
            return None
        return len(info.get("workers", {}))

    def _lost(self) -> ClusterError:
        return ClusterError(
            f"--scheduler {self.address}: lost the connection to the Dask scheduler (it "
            f"stopped, or the network failed); the finished runs are recorded: start the "
            f"cluster again and rerun the same command to resume",
            resumable=True,
        )

    def _no_workers(self) -> ClusterError:
        return ClusterError(
            f"--scheduler {self.address}: every Dask worker left the cluster and none came "
            f"back within {self.worker_timeout:g} s; the finished runs are recorded: start "
            f"workers (`dask worker {self.address}`) and rerun the same command to resume",
            resumable=True,
        )

    def _check(self) -> None:
        """Raise the fault if the scheduler has been unreachable for :data:`LOST_TIMEOUT_S`,
        or the cluster without workers for ``worker_timeout`` (called while waiting)."""
        now = time.monotonic()
        if self._client is None or self._client.status != "running":
            self._down_since = self._down_since or now
            if now - self._down_since > LOST_TIMEOUT_S:
                raise self._lost()
            return
        self._down_since = None
        if now < self._next_count:
            return
        self._next_count = now + COUNT_S
        n = self._count_workers()
        if n == 0:
            self._empty_since = self._empty_since or now
            if now - self._empty_since > self.worker_timeout:
                raise self._no_workers()
        elif n is not None:
            self._empty_since = None

    def _result(self, fut):
        """The result of a finished future (fetched again while the cluster is healthy: a
        result on a worker that died is computed again elsewhere), or the fault as a
        :class:`ClusterError`."""
        distributed = self._distributed
        while True:
            if fut.status == "cancelled":
                raise self._lost()
            try:
                return fut.result(timeout=COUNT_S)
            except TimeoutError:
                self._check()
            except distributed.client.FutureCancelledError:
                raise self._lost() from None
            except distributed.KilledWorker as exc:
                raise ClusterError(
                    f"a run made Dask workers of {self.address} die several times (killed, or "
                    f"out of memory: {exc}); give the workers more memory, or run it with "
                    f"--workers; the finished runs are recorded: rerun the same command to "
                    f"resume",
                    resumable=True,
                ) from None
            except distributed.comm.CommClosedError:  # the scheduler or a worker went away
                time.sleep(POLL_S)
                self._check()
            except ImportError as exc:
                if "anmrehab" not in str(exc):
                    raise
                raise ClusterError(
                    f"a Dask worker of {self.address} cannot import anmrehab ({exc}); install "
                    f"anmrehab {__version__} on every worker and rerun the same command to "
                    f"resume",
                    resumable=True,
                ) from None

    # ------------------------------------------------------------------ the runs
    def map_unordered(self, fn, items):
        items = list(items)
        if not items:
            return
        client = self._client
        futures = [client.submit(fn, item, pure=False) for item in items]
        index = {fut.key: i for i, fut in enumerate(futures)}
        done = self._distributed.as_completed(futures, loop=client.loop)
        left = len(futures)
        self._down_since = self._empty_since = None
        self._next_count = time.monotonic() + COUNT_S
        try:
            while left:
                if done.has_ready():
                    for fut in done.next_batch(block=False):
                        left -= 1
                        yield items[index[fut.key]], self._result(fut)
                    continue
                time.sleep(POLL_S)
                self._check()
        finally:
            if client.status == "running":
                try:
                    client.cancel([f for f in futures if not f.done()])
                except Exception:
                    pass

    def close(self) -> None:
        """Disconnect (idempotent; never waits long for a scheduler that is gone)."""
        client, self._client = getattr(self, "_client", None), None
        if client is not None:
            try:
                client.close(timeout=2)
            except Exception:
                pass
        quiet, self._quiet = getattr(self, "_quiet", None), None
        if quiet is not None:
            quiet.__exit__(None, None, None)

    def __enter__(self) -> DaskExecutor:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
