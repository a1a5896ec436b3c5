"""Engines: the same :func:`~stlctl.batch.worker.run_one` on a local process pool or a Dask
cluster, yielding results as they finish; ``close(abort=True)`` is the Ctrl-C path."""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import uuid
from collections.abc import Iterator, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from typing import Any, Protocol

from stlctl.batch.worker import error_result, run_one, worker_init
from stlctl.errors import BatchError, Reason

DASK_HINT = "pip install 'stlctl[dask]'"
# imported once in the forkserver, so each worker starts warm (a fork of a one-thread server);
# stlctl.batch.worker brings its package, and naming a module below this one keeps one way
_PRELOAD = [
    "stlctl.batch.worker",
    "stlctl.pipeline",
    "stlctl.planner",
    "stlctl.corridor",
    "stlctl.optimise",
    "stlctl.check",
    "stlctl.outputs",
    "casadi",
]


class Engine(Protocol):
    """Runs jobs and yields ``(job index, result dict)`` as they finish."""

    name: str

    def results(self, jobs: Sequence[dict[str, Any]]) -> Iterator[tuple[int, dict[str, Any]]]: ...

    def running(self) -> set[int]: ...

    def close(self, *, abort: bool) -> None: ...


def _mp_context() -> multiprocessing.context.BaseContext:
    """forkserver (fast worker start, no fork of a threaded parent) where there is one."""
    if "forkserver" in multiprocessing.get_all_start_methods():
        ctx = multiprocessing.get_context("forkserver")
        ctx.set_forkserver_preload(_PRELOAD)
        _start_forkserver()
        return ctx
    return multiprocessing.get_context("spawn")  # pragma: no cover - not POSIX


def _start_forkserver() -> None:
    """Start the forkserver (once per process) with ``PYTHONSAFEPATH=1`` (Python 3.11's
    ``-P``).  It runs as ``python -c``, which would put the current folder first on
    ``sys.path``: a folder named ``stlctl`` there (even an empty one) would then shadow the
    package in the preload, and every worker forked from the server would inherit that.  The
    workers never import from the current folder; the variable stays in their environment, so
    whatever they start does not either."""
    from multiprocessing import forkserver

    old = os.environ.get("PYTHONSAFEPATH")
    os.environ["PYTHONSAFEPATH"] = "1"
    try:
        forkserver.ensure_running()
    finally:
        if old is None:
            del os.environ["PYTHONSAFEPATH"]
        else:
            os.environ["PYTHONSAFEPATH"] = old


class LocalEngine:
    """``concurrent.futures.ProcessPoolExecutor`` with ``workers`` processes (forkserver or
    spawn, never fork: CasADi and threads)."""

    name = "local"

    def __init__(self, workers: int) -> None:
        if workers < 1:
            raise BatchError(f"-j must be at least 1, got {workers}")
        self.workers = workers
        self._pool: ProcessPoolExecutor | None = None
        self._futures: dict[Future, int] = {}

    def results(self, jobs: Sequence[dict[str, Any]]) -> Iterator[tuple[int, dict[str, Any]]]:
        if not jobs:
            return
        self._pool = ProcessPoolExecutor(
            max_workers=min(self.workers, len(jobs)),
            mp_context=_mp_context(),
            initializer=worker_init,
        )
        self._futures = {self._pool.submit(run_one, job): i for i, job in enumerate(jobs)}
        for fut in as_completed(self._futures):
            i = self._futures[fut]
            exc = fut.exception()
            if exc is None:
                yield i, fut.result()
            else:
                yield i, error_result(jobs[i], Reason.CRASH, f"worker crashed: {_exc_text(exc)}")

    def running(self) -> set[int]:
        return {i for f, i in list(self._futures.items()) if f.running()}

    def close(self, *, abort: bool) -> None:
        pool, self._pool = self._pool, None
        if pool is None:
            return
        if not abort:
            pool.shutdown(wait=True)
            return
        procs = list((pool._processes or {}).values())  # running solves are not waited for
        manager = pool._executor_manager_thread  # shutdown(wait=False) forgets both
        results = pool._result_queue
        pool.shutdown(wait=False, cancel_futures=True)
        for p in procs:
            if p.is_alive():
                p.terminate()
        for p in procs:
            p.join(timeout=5)
        # A worker killed while sending its result leaves half a message in the result pipe,
        # and the pool's manager thread would wait in recv() for the rest for ever (a hang at
        # exit).  With every worker gone the parent holds the last write end: closing it turns
        # that wait into EOF, the pool counts as broken and its thread ends.
        with contextlib.suppress(AttributeError, OSError):
            results._writer.close()  # type: ignore[union-attr]
        if manager is not None:
            manager.join(timeout=10)
        _forget_finished_pools()


def _forget_finished_pools() -> None:
    """Drop finished pools from ``concurrent.futures``' exit hook.  On CPython 3.11 that hook
    wakes every pool it ever saw, and writing to the closed wake-up pipe of a pool shut down
    after an interrupt prints ``OSError: Bad file descriptor`` at exit (fixed in 3.12)."""
    from concurrent.futures import process

    wakeups = getattr(process, "_threads_wakeups", None)
    lock = getattr(process, "_global_shutdown_lock", None)
    if wakeups is None or lock is None:  # pragma: no cover - other Pythons
        return
    with lock:
        for thread in [t for t in list(wakeups) if not t.is_alive()]:
            wakeups.pop(thread, None)


class DaskEngine:
    """An existing ``dask.distributed`` cluster: jobs and results travel as plain data."""

    name = "dask"

    def __init__(self, address: str, *, timeout: float = 10.0) -> None:
        try:
            from distributed import Client
        except ImportError:
            raise BatchError(
                f"--scheduler needs Dask distributed, which is not installed: {DASK_HINT}"
            ) from None
        self.address = address
        try:
            self.client = Client(address, timeout=f"{timeout}s", set_as_default=False)
        except Exception as exc:
            raise BatchError(
                f"cannot connect to the Dask scheduler at {address!r}: {_exc_text(exc)}"
            ) from None
        self._futures: list[Any] = []

    def results(self, jobs: Sequence[dict[str, Any]]) -> Iterator[tuple[int, dict[str, Any]]]:
        from distributed import as_completed as dask_completed

        if not jobs:
            return
        tag = uuid.uuid4().hex[:12]
        index: dict[str, int] = {}
        for i, job in enumerate(jobs):
            key = f"stlctl-batch-{tag}-{i}"
            index[key] = i
            self._futures.append(self.client.submit(run_one, job, key=key, pure=False))
        for fut in dask_completed(self._futures, loop=self.client.loop):
            i = index[fut.key]
            if fut.status == "finished":
                yield i, fut.result()
            else:
                exc = fut.exception()
                yield i, error_result(jobs[i], Reason.CRASH, f"worker failed: {_exc_text(exc)}")

    def running(self) -> set[int]:
        return set()

    def close(self, *, abort: bool) -> None:
        try:
            if abort and self._futures:
                self.client.cancel(self._futures)
        finally:
            self._futures = []
            self.client.close()


def _exc_text(exc: BaseException | None) -> str:
    if exc is None:
        return "unknown failure"
    text = str(exc)
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__
