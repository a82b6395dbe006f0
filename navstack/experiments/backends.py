"""Where batches of trials run: in this process, a local process pool, or Dask distributed.

Each back end maps a picklable function over tasks and yields results as they finish (in
any order), keeping a few tasks per worker in flight so results stream back and Ctrl-C
stops quickly. Leaving the ``with`` block through an exception (``KeyboardInterrupt``)
cancels what has not started and stops the workers.

OMPL's random number generator is process-wide, so every back end runs one trial at a time
per process (the Dask LocalCluster has one thread per worker; workers joining a scheduler
should be started with ``--nthreads 1``).
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import importlib
import logging
import multiprocessing
import os
import signal
import threading
import warnings
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures.process import BrokenProcessPool
from typing import Any, TypeVar

from navstack.errors import NavstackError

T = TypeVar("T")
R = TypeVar("R")

IN_FLIGHT_PER_WORKER = 2
"""Tasks queued per worker: enough to keep it busy, few enough to stop quickly."""


class Backend:
    """Base class: run everything in this process, one task at a time."""

    name = "in-process"
    workers = 1

    def __enter__(self) -> Backend:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Release the workers."""

    def imap_unordered(self, fn: Callable[[T], R], tasks: Sequence[T]) -> Iterator[R]:
        """``fn(task)`` for every task, yielded as each finishes."""
        for task in tasks:
            yield fn(task)


MAX_WORKERS = 256
"""Most worker processes accepted even with ``oversubscribe`` (each imports OMPL and FCL)."""


class StopRequested(KeyboardInterrupt):
    """SIGTERM or SIGHUP reached the parent: stop like Ctrl-C (what finished is stored)."""


def _ignore_sigint() -> None:
    # Ctrl-C and a closed terminal are the parent's to handle; SIGTERM stays the default, so
    # close() can still stop a worker
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGHUP, signal.SIG_IGN)


@contextlib.contextmanager
def stop_on_signals() -> Iterator[None]:
    """Within the block, SIGTERM and SIGHUP raise :class:`StopRequested` (a
    ``KeyboardInterrupt``) in the main thread, so a batch stops as on Ctrl-C: the back end's
    ``with`` block stops its workers and every finished task stays stored. Outside the main
    thread (where handlers cannot be installed) it does nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum: int, _frame: object) -> None:
        raise StopRequested(signal.Signals(signum).name)

    previous = {sig: signal.signal(sig, handler) for sig in (signal.SIGTERM, signal.SIGHUP)}
    try:
        yield
    finally:
        for sig, old in previous.items():
            signal.signal(sig, old)


def cpu_count() -> int:
    """CPUs this process may run on (its affinity mask where the platform has one)."""
    try:
        return max(len(os.sched_getaffinity(0)), 1)
    except (AttributeError, OSError):
        return os.cpu_count() or 1


class ProcessPoolBackend(Backend):
    """A local pool of ``workers`` processes (``spawn`` start method: no inherited state).

    Parameters
    ----------
    workers : int
        Number of worker processes (>= 1).
    warm_up : callable, optional
        A picklable top-level function each worker runs once at the start (unpickling it
        imports its module, and with it the stack), so that the first tasks do not pay for
        the imports; ``None``: no warm-up.
    """

    name = "process pool"

    def __init__(self, workers: int, warm_up: Callable[[], object] | None = None) -> None:
        if workers < 1:
            raise NavstackError(f"--workers must be >= 1, got {workers}")
        self.workers = workers
        self._pool = cf.ProcessPoolExecutor(
            max_workers=workers,
            mp_context=multiprocessing.get_context("spawn"),
            initializer=_ignore_sigint,
        )
        if warm_up is not None:  # start every worker now, as a Dask LocalCluster does
            try:
                cf.wait([self._pool.submit(warm_up) for _ in range(workers)])
            except BaseException:  # Ctrl-C or SIGTERM while starting: no orphaned worker
                self.close()
                raise

    def imap_unordered(self, fn: Callable[[T], R], tasks: Sequence[T]) -> Iterator[R]:
        queue = list(reversed(tasks))
        running: set[cf.Future[R]] = set()
        while queue or running:
            while queue and len(running) < IN_FLIGHT_PER_WORKER * self.workers:
                running.add(self._pool.submit(fn, queue.pop()))
            done, running = cf.wait(running, return_when=cf.FIRST_COMPLETED)
            for fut in done:
                try:
                    result = fut.result()
                except BrokenProcessPool:
                    raise NavstackError(
                        "a worker process died (killed from outside?); finished trials are "
                        "stored: run the same command again to resume"
                    ) from None
                yield result

    def close(self) -> None:
        # shutdown() alone would wait for the running tasks (a whole batch each) after Ctrl-C;
        # the executor has no public handle on its processes, so stop them through _processes
        processes: dict[Any, Any] = getattr(self._pool, "_processes", None) or {}
        self._pool.shutdown(wait=False, cancel_futures=True)
        for proc in list(processes.values()):
            if proc.is_alive():
                proc.terminate()
        for proc in list(processes.values()):
            proc.join(timeout=5)
            if proc.is_alive():
                proc.kill()
                proc.join(timeout=5)


def _stop_http_server(dask_worker: Any) -> None:
    """Close the HTTP listener a Dask scheduler or worker always opens (its dashboard, health
    and metrics routes; ``dashboard_address=None`` alone leaves the scheduler's on 8787)."""
    server = getattr(dask_worker, "http_server", None)
    if server is not None:
        server.stop()
    services = getattr(dask_worker, "services", None)
    if isinstance(services, dict):
        services.pop("dashboard", None)


class DaskBackend(Backend):
    """Dask distributed: a LocalCluster on this machine, or a running scheduler.

    Parameters
    ----------
    address : str
        ``"local"`` starts a LocalCluster of ``workers`` single-threaded worker processes bound
        to 127.0.0.1, talking TLS with temporary credentials that only this process holds (a
        client without them is refused), with no dashboard and no HTTP listener at all;
        ``"tcp://HOST:PORT"`` joins a running scheduler.
    workers : int
        Worker processes of a LocalCluster (ignored when joining a scheduler).
    processes : bool
        LocalCluster workers as processes (default) or as threads of this process (then
        only one worker, since OMPL's RNG is process-wide).
    connect_timeout : float
        Seconds to wait for a scheduler to answer.
    """

    name = "dask"

    def __init__(
        self,
        address: str,
        workers: int = 2,
        *,
        processes: bool = True,
        connect_timeout: float = 20.0,
    ) -> None:
        try:
            dist: Any = importlib.import_module("distributed")  # untyped: keep it Any
            dask_config: Any = importlib.import_module("dask.config")
        except ImportError:
            raise NavstackError(
                "--dask needs dask[distributed] (pip install 'dask[distributed]')"
            ) from None
        self._cluster: Any = None
        if address == "local":
            n = workers if processes else 1
            try:
                self.security: Any = dist.security.Security.temporary()
            except ImportError:
                raise NavstackError(
                    "--dask local needs the cryptography package for its TLS credentials "
                    "(pip install cryptography)"
                ) from None
            # no HTTP routes while the servers start; the listeners are closed just after
            with (
                dask_config.set(
                    {"distributed.scheduler.http.routes": [], "distributed.worker.http.routes": []}
                ),
                warnings.catch_warnings(),
            ):
                # the scheduler's listener tries 8787 first (and warns when it is taken)
                warnings.filterwarnings("ignore", message="Port 8787 is already in use")
                self._cluster = dist.LocalCluster(
                    n_workers=n,
                    threads_per_worker=1,
                    processes=processes,
                    host="127.0.0.1",
                    protocol="tls://",
                    security=self.security,
                    dashboard_address=None,
                    silence_logs=logging.CRITICAL,  # a closing worker logs heartbeat errors
                )
                self._client: Any = dist.Client(self._cluster, security=self.security)
            try:
                _stop_http_server(self._cluster.scheduler)
                self._client.run(_stop_http_server)
            except BaseException:
                self.close()
                raise
            self.name = f"dask LocalCluster ({n} workers, TLS)"
        elif address.startswith("tcp://"):
            try:
                self._client = dist.Client(address, timeout=connect_timeout)
            except OSError as err:
                raise NavstackError(f"cannot reach the Dask scheduler {address}: {err}") from None
            self.name = f"dask scheduler {address}"
        else:
            raise NavstackError(f"--dask expects 'local' or tcp://HOST:PORT, got {address!r}")
        info = self._client.scheduler_info()
        threads = sum(int(w.get("nthreads", 1)) for w in info.get("workers", {}).values())
        self.workers = max(threads, 1)

    def imap_unordered(self, fn: Callable[[T], R], tasks: Sequence[T]) -> Iterator[R]:
        as_completed: Any = importlib.import_module("distributed").as_completed
        queue = list(reversed(tasks))
        window = IN_FLIGHT_PER_WORKER * self.workers
        first = [
            self._client.submit(fn, queue.pop(), pure=False) for _ in range(min(window, len(queue)))
        ]
        pending = as_completed(first)
        for fut in pending:
            result: R = fut.result()
            fut.release()
            if queue:
                pending.add(self._client.submit(fn, queue.pop(), pure=False))
            yield result

    def close(self) -> None:
        try:
            self._client.close()
        finally:
            if self._cluster is not None:
                self._cluster.close()


def resolve_workers(requested: int | None, *, oversubscribe: bool = False) -> tuple[int, str]:
    """The worker count to use for ``--workers`` and a note when it differs from the request.

    Parameters
    ----------
    requested : int or None
        ``--workers`` (None: the CPU count; 0: run in this process).
    oversubscribe : bool
        ``--oversubscribe``: allow more workers than CPUs (up to :data:`MAX_WORKERS`).

    Returns
    -------
    int, str
        The count, and a one-line note (empty when the request stands).

    Raises
    ------
    NavstackError
        Negative, or above :data:`MAX_WORKERS` with ``oversubscribe``.
    """
    cpus = cpu_count()
    if requested is None:
        return cpus, ""
    if requested < 0:
        raise NavstackError(f"--workers must be >= 0, got {requested}")
    if requested <= cpus:
        return requested, ""
    if not oversubscribe:
        return cpus, (
            f"--workers {requested} is more than the {cpus} CPU(s) here: using {cpus} "
            "(--oversubscribe to insist)"
        )
    if requested > MAX_WORKERS:
        raise NavstackError(
            f"--workers {requested}: at most {MAX_WORKERS} worker processes, even with "
            "--oversubscribe"
        )
    return requested, ""


def make_backend(
    workers: int | None, dask: str | None, warm_up: Callable[[], object] | None = None
) -> Backend:
    """The back end the CLI options name.

    Parameters
    ----------
    workers : int or None
        Worker processes (default: the number of CPUs; see :func:`resolve_workers` for the
        cap); 0 runs in this process.
    dask : str or None
        ``"local"`` or ``"tcp://HOST:PORT"`` for Dask, ``None`` for the process pool.
    warm_up : callable, optional
        Run once by each pool worker at the start (see :class:`ProcessPoolBackend`).
    """
    if workers is not None and workers > MAX_WORKERS:
        raise NavstackError(f"--workers {workers}: at most {MAX_WORKERS} worker processes")
    n = cpu_count() if workers is None else workers
    if dask is not None:
        return DaskBackend(dask, max(n, 1))
    if n == 0:
        return Backend()
    return ProcessPoolBackend(n, warm_up)
