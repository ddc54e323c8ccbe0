"""Where independent units of work run: here on threads, or on a Dask distributed cluster.

The use cases hand out pure functions over independent work items (the Monte Carlo's chunks
of runs, a sweep's points, a comparison's candidates) through one interface,
:meth:`Executor.map`: results in the order of the items, whatever runs them. A result never
depends on the executor: the work items carry everything (a chunk of runs its run indices,
whose random streams come from ``SeedSequence(seed)`` by run index), so a Dask cluster gives
the numbers of the local run.

* :class:`LocalExecutor`: this process, on a thread pool (numpy releases the GIL in its
  inner loops), or in order on the calling thread for one worker.
* :class:`DaskExecutor`: ``distributed.Client(address)``, or a ``LocalCluster`` started on
  this machine; the optional ``dask`` extra (``pip install 'gyroreq[dask]'``), imported only
  here, when it is asked for. The scheduler is connected to on entering the context, with a
  short timeout, before any work: a missing extra or a scheduler that does not answer is one
  :class:`SchedulerError` (an input error, exit 2).
"""

from __future__ import annotations

import collections
import contextlib
import itertools
import logging
import os
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from types import TracebackType
from typing import Any, TypeVar

from gyroreq.errors import InputError, one_line

T = TypeVar("T")
R = TypeVar("R")

CONNECT_TIMEOUT_S = 5.0
"""How long to wait for a Dask scheduler to answer before giving up (s)."""

DASK_EXTRA = "pip install 'gyroreq[dask]'"
"""How to install what :class:`DaskExecutor` needs."""


def default_workers() -> int:
    """Threads of a local run when none are asked for: the CPU count, at most 4."""
    return min(os.cpu_count() or 1, 4)


class SchedulerError(InputError):
    """A Dask scheduler cannot be used: ``OPTION message`` on one line, exit 2."""

    def __init__(self, message: str, option: str) -> None:
        super().__init__(message, field=option)

    def format(self) -> str:
        return f"{self.field} {self.message}"


class Executor:
    """Maps a pure function over independent work items; a context manager (``with``).

    Subclasses implement :meth:`map`; entering connects to whatever runs the work (a no-op
    here), leaving releases it.
    """

    def map(self, fn: Callable[[T], R], items: Sequence[T]) -> Iterator[R]:
        """``fn(item)`` for every item, yielded in the order of ``items``."""
        raise NotImplementedError

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None,
                 traceback: TracebackType | None) -> None:
        self.close()

    def close(self) -> None:
        """Release what :meth:`__enter__` acquired (nothing here)."""


class LocalExecutor(Executor):
    """This process: ``workers`` threads (one: in order on the calling thread)."""

    def __init__(self, workers: int = 1) -> None:
        if workers < 1:
            raise ValueError(f"expected at least one worker, got {workers}")
        self.workers = int(workers)

    IN_FLIGHT = 2
    """Items submitted per worker ahead of the one consumed: memory stays bounded by the
    workers, not by the number of items (a million chunks hold a few futures at a time)."""

    def map(self, fn: Callable[[T], R], items: Sequence[T]) -> Iterator[R]:
        if self.workers == 1 or len(items) <= 1:
            yield from map(fn, items)
            return
        pending: collections.deque[Future[R]] = collections.deque()
        source = iter(items)
        pool = ThreadPoolExecutor(max_workers=min(self.workers, len(items)))
        finished = False
        try:
            for item in itertools.islice(source, self.IN_FLIGHT * self.workers):
                pending.append(pool.submit(fn, item))
            while pending:
                result = pending.popleft().result()
                for item in itertools.islice(source, 1):
                    pending.append(pool.submit(fn, item))
                yield result
            finished = True
        finally:
            # Stopped early (an error, Ctrl-C): what has not started never will, and the
            # caller does not wait for what runs (the threads end with their item).
            pool.shutdown(wait=finished, cancel_futures=True)


class DaskExecutor(Executor):
    """A Dask distributed cluster: the scheduler at ``address``, or (None) a ``LocalCluster``.

    ``workers``: the local cluster's worker processes (default: Dask's choice for this
    machine); ``option`` names the command-line option in messages. Work items and results
    travel pickled; an exception raised by a work item is raised again here, as it is.
    """

    def __init__(self, address: str | None = None, *, workers: int | None = None,
                 timeout: float | None = None, option: str | None = None) -> None:
        self.address = address
        self.workers = workers
        self.timeout = CONNECT_TIMEOUT_S if timeout is None else timeout
        self.option = option or ("--scheduler" if address is not None else "--dask")
        self._client: Any = None
        self._cluster: Any = None

    def __enter__(self) -> DaskExecutor:
        self.connect()
        return self

    def connect(self) -> None:
        """Connect to the scheduler (start the local cluster first), or raise :class:`SchedulerError`."""
        if self._client is not None:
            return
        try:
            import distributed  # the optional extra: imported only here
        except ImportError:
            raise SchedulerError(f"needs the dask extra: {DASK_EXTRA}", self.option) from None
        with _quiet_dask_logs():
            if self.address is None:
                self._cluster = distributed.LocalCluster(
                    n_workers=self.workers, threads_per_worker=1, processes=True,
                    dashboard_address=":0")  # any free port: never clash with a running one
                target: Any = self._cluster
            else:
                target = _checked_address(self.address, self.option)
            try:
                self._client = distributed.Client(target, timeout=self.timeout,
                                                  set_as_default=False)
            except (OSError, TimeoutError, ValueError) as err:
                self.close()
                where = self.address or "the local cluster"
                raise SchedulerError(f"{where}: cannot connect to the Dask scheduler "
                                     f"({one_line(str(err)) or type(err).__name__})",
                                     self.option) from None

    BATCH = 4096
    """Items handed to the scheduler at a time (a million chunks are never all pending)."""

    def map(self, fn: Callable[[T], R], items: Sequence[T]) -> Iterator[R]:
        self.connect()
        for start in range(0, len(items), self.BATCH):
            batch = [items[i] for i in range(start, min(start + self.BATCH, len(items)))]
            yield from self._map_batch(fn, batch)

    def _map_batch(self, fn: Callable[[T], R], items: list[T]) -> Iterator[R]:
        futures = self._client.map(_guarded, [fn] * len(items), items, pure=False)
        try:
            for future in futures:
                try:
                    value = future.result()
                except Exception as err:  # not the work item's own: it returns a _Failure
                    where = self.address or "the local cluster"
                    raise SchedulerError(
                        f"{where}: the work failed on the cluster ({type(err).__name__}: "
                        f"{one_line(str(err))}); the workers need this gyroreq and numpy",
                        self.option) from None
                yield _unwrap(value)
        finally:
            self._client.cancel(futures)

    def close(self) -> None:
        with _quiet_dask_logs():
            if self._client is not None:
                self._client.close()
                self._client = None
            if self._cluster is not None:
                self._cluster.close()
                self._cluster = None


def _checked_address(address: str, option: str) -> str:
    """``address`` if Dask can parse it (a known scheme, a port for TCP), else :class:`SchedulerError`.

    Checked before the client exists: a client refused for its address lingers until exit.
    """
    from distributed.comm import parse_address
    from distributed.comm.addressing import parse_host_port
    from distributed.comm.registry import get_backend

    try:
        scheme, location = parse_address(address)
        get_backend(scheme)
        if scheme in ("tcp", "tls", "ws", "wss"):
            parse_host_port(location)
    except ValueError as err:
        raise SchedulerError(f"{address}: not a Dask scheduler address, e.g. "
                             f"tcp://scheduler:8786 ({one_line(str(err))})", option) from None
    return address


def executor_for(scheduler: str | None = None, local_cluster: bool = False,
                 workers: int | None = None, *, local_default: int = 1) -> Executor:
    """The executor the command line asks for: ``--scheduler ADDRESS``, ``--dask``, or here.

    Here: a :class:`LocalExecutor` of ``workers`` threads (default ``local_default``). With
    ``--dask``, ``workers`` is the local cluster's worker processes (default: Dask's choice);
    a remote cluster has its own.
    """
    if scheduler is not None:
        return DaskExecutor(scheduler, option="--scheduler")
    if local_cluster:
        return DaskExecutor(None, workers=workers, option="--dask")
    return LocalExecutor(workers or local_default)


# --------------------------------------------------------------------------- results across processes

class _Failure:
    """An exception raised by a work item, carried back as data.

    An exception is pickled as ``cls(*args)``, which fails for one whose constructor takes
    other arguments (:class:`~gyroreq.errors.InputError`'s keywords); this rebuilds it from its
    class, ``args`` and attributes instead.
    """

    def __init__(self, exc: BaseException) -> None:
        self.exc = exc

    def __reduce__(self) -> tuple[Any, ...]:
        exc = self.exc
        return (_rebuild_failure, (type(exc), exc.args, dict(vars(exc))))


def _rebuild_failure(cls: type[BaseException], args: tuple[Any, ...],
                     state: dict[str, Any]) -> _Failure:
    exc = cls.__new__(cls, *args)
    exc.args = args
    vars(exc).update(state)
    return _Failure(exc)


def _guarded(fn: Callable[[T], R], item: T) -> R | _Failure:
    """``fn(item)``, or its exception as a :class:`_Failure` (runs on a Dask worker)."""
    try:
        return fn(item)
    except Exception as exc:
        return _Failure(exc)


def _unwrap(value: Any) -> Any:
    if isinstance(value, _Failure):
        raise value.exc
    return value


@contextlib.contextmanager
def _quiet_dask_logs(names: Iterable[str] = ("distributed", "tornado")) -> Iterator[None]:
    """Dask's own log lines (connection retries, cluster start and stop) kept off stderr."""
    loggers = [logging.getLogger(n) for n in names]
    levels = [lg.level for lg in loggers]
    for lg in loggers:
        lg.setLevel(logging.CRITICAL)
    try:
        yield
    finally:
        for lg, level in zip(loggers, levels, strict=True):
            lg.setLevel(level)
