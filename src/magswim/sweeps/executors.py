"""Where the chunks of a sweep run: local processes or a Dask cluster, and the watch that notices
a cluster that lost its workers or its scheduler (the tasks they run are in
:mod:`~magswim.sweeps.tasks`)."""

from __future__ import annotations

import concurrent.futures as cf
import os
import signal
import sys
import threading
import time

from magswim import _validation as check
from magswim.errors import MagswimError, ParameterError

#: Seconds to wait for a Dask scheduler to answer (a port where something else listens, e.g. a
#: web server, accepts the connection but never completes the handshake).
CONNECT_TIMEOUT_S = 15.0
#: Default seconds a Dask cluster may have no worker, or an unreachable scheduler, before the
#: sweep stops with :class:`ClusterLostError` (``cluster_timeout=``, ``--cluster-timeout``).
CLUSTER_TIMEOUT_S = 60.0


class ClusterLostError(MagswimError):
    """The Dask cluster lost all its workers or its scheduler for longer than the timeout."""


def cpu_count() -> int:
    """CPUs this process may run on (the affinity mask where the platform has one)."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def local_workers(n_workers: int | None) -> tuple[int, str | None]:
    """Local worker processes to start and a note when ``n_workers`` was capped at the CPUs."""
    cpus = cpu_count()
    if n_workers is None:
        return min(cpus, 8), None
    n = int(check.integer("n_workers", n_workers, minimum=1))
    if n > cpus:
        return cpus, f"{n} workers capped at {cpus} (the CPUs this process may use)"
    return n, None


def _worker_init() -> None:  # pragma: no cover - runs in the worker processes
    """A local worker ignores SIGINT/SIGTERM (the sweep process stops it: no traceback from a
    worker on Ctrl-C to the process group) and dies with the sweep process (e.g. SIGKILL)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT, signal.SIGTERM})
    if sys.platform.startswith("linux"):
        import ctypes

        try:
            ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
        except OSError:
            pass


def _noop() -> None:  # pragma: no cover - runs in the worker processes
    return None


def start_pool(n_workers: int) -> cf.ProcessPoolExecutor:
    """A started pool of ``n_workers`` local processes. SIGINT and SIGTERM are blocked in this
    thread while the processes fork, so no worker can see one before it ignores them."""
    sigs = {signal.SIGINT, signal.SIGTERM}
    main = threading.current_thread() is threading.main_thread()
    old = signal.pthread_sigmask(signal.SIG_BLOCK, sigs) if main else None
    try:
        pool = cf.ProcessPoolExecutor(max_workers=n_workers, initializer=_worker_init)
        pool.submit(_noop).result()  # with fork, the first submit starts every process
    finally:
        if old is not None:
            signal.pthread_sigmask(signal.SIG_SETMASK, old)
    return pool


def stop_pool(pool: cf.ProcessPoolExecutor, *, kill: bool) -> None:
    """Shut a local pool down; with ``kill``, end the worker processes at once (their chunks
    are lost, not waited for: an interrupted sweep must not hang on a long chunk)."""
    if kill:
        procs = list(getattr(pool, "_processes", {}).values())
        for p in procs:
            if p.is_alive():
                p.kill()
        pool.shutdown(wait=False, cancel_futures=True)
        for p in procs:
            p.join(timeout=5)
    else:
        pool.shutdown(wait=True, cancel_futures=True)


def connect(scheduler: str):  # noqa: ANN201
    """``distributed.Client(scheduler)``, bounded in time by :data:`CONNECT_TIMEOUT_S`."""
    import distributed

    if not isinstance(scheduler, str) or not scheduler:
        raise ParameterError("scheduler", scheduler, "a scheduler address 'host:port'")
    box: dict[str, object] = {}

    def target() -> None:
        try:
            box["client"] = distributed.Client(scheduler, timeout=10)
        except Exception as exc:  # noqa: BLE001  # reported below
            box["error"] = exc

    th = threading.Thread(target=target, daemon=True)
    th.start()
    th.join(CONNECT_TIMEOUT_S)
    if "client" in box:
        return box["client"]
    why = str(box.get("error") or f"no answer within {CONNECT_TIMEOUT_S:g} s")
    raise ParameterError("scheduler", scheduler, "the address of a running Dask scheduler", why)


def close_client(client) -> None:  # noqa: ANN001
    """Close a Dask client without waiting more than a few seconds (its scheduler may be
    gone)."""
    th = threading.Thread(target=lambda: _quiet(client.close, timeout=3), daemon=True)
    th.start()
    th.join(5)


def _quiet(fn, *args, **kwargs) -> None:  # noqa: ANN001
    try:
        fn(*args, **kwargs)
    except Exception:  # noqa: BLE001 - closing a broken connection
        pass


class ClusterWatch:
    """Notices a Dask cluster with no worker, or whose scheduler cannot be reached, for more
    than ``timeout`` seconds: :meth:`check` (called often) then raises
    :class:`ClusterLostError`. The scheduler is asked at most once a second."""

    def __init__(self, client, timeout: float = CLUSTER_TIMEOUT_S) -> None:  # noqa: ANN001
        self.client = client
        self.timeout = float(check.positive("cluster_timeout", timeout))
        self.bad_since: float | None = None
        self.why = ""
        self.threads = 0  # worker threads at the last check (the cluster may grow)
        self._last = 0.0

    def _state(self) -> str | None:
        """``None`` when healthy, else what is wrong."""
        if self.client.status in ("closing", "closed", "failed"):
            return "its scheduler is gone"
        try:
            info = self.client.sync(
                self.client.scheduler.identity, n_workers=-1, callback_timeout=2
            )
        except Exception:  # noqa: BLE001 - any failure to ask is an unreachable scheduler
            return "its scheduler cannot be reached"
        workers = info.get("workers") or {}
        if not workers:
            return "it has no worker"
        self.threads = sum(int(w.get("nthreads", 1)) for w in workers.values())
        return None

    def check(self) -> None:
        now = time.monotonic()
        if now - self._last < 1.0:
            return
        self._last = now
        why = self._state()
        if why is None:
            self.bad_since = None
            return
        if self.bad_since is None:
            self.bad_since, self.why = now, why
        elif now - self.bad_since >= self.timeout:
            raise ClusterLostError(
                f"the Dask cluster stopped answering: {self.why} "
                f"(for {self.timeout:g} s, the cluster timeout)"
            )
