"""Where the chunks of a sweep run: the worker function, local processes or a Dask cluster, and
the watch that notices a cluster that lost its workers or its scheduler."""

from __future__ import annotations

import concurrent.futures as cf
import os
import signal
import sys
import threading
import time
from collections.abc import Mapping

import numpy as np

from magswim import _validation as check
from magswim.errors import MagswimError, ParameterError, SolverStatus
from magswim.model.chain import ChainModel
from magswim.parameters.field import FourierField
from magswim.solvers.periodic import periodic_orbit

#: Status code of a point the solver raised an error for on its own (e.g. a value outside the
#: numerical range, ``omega = 1e-320``): :attr:`SolverStatus.POINT_ERROR <magswim.errors.
#: SolverStatus>`, whose label and message these are.
POINT_ERROR = SolverStatus.POINT_ERROR.code
POINT_ERROR_LABEL = SolverStatus.POINT_ERROR.label
POINT_ERROR_MESSAGE = SolverStatus.POINT_ERROR.message

#: Seconds to wait for a Dask scheduler to answer (a port where something else listens, e.g. a
#: web server, accepts the connection but never completes the handshake).
CONNECT_TIMEOUT_S = 15.0
#: Default seconds a Dask cluster may have no worker, or an unreachable scheduler, before the
#: sweep stops with :class:`ClusterLostError` (``cluster_timeout=``, ``--cluster-timeout``).
CLUSTER_TIMEOUT_S = 60.0


class ClusterLostError(MagswimError):
    """The Dask cluster lost all its workers or its scheduler for longer than the timeout."""


def waveform_shape(field: object) -> dict[str, object]:
    """The shape of a field waveform for a sweep: the coefficients of a
    :class:`~magswim.parameters.field.FourierField` divided by the equivalent amplitude of its
    ``b_y`` oscillation, ``sqrt(sum_n (by_cos_n^2 + by_sin_n^2))`` (``eps`` for the paper's
    field, ``b_y/b_x`` of a device file with a waveform). The sweep's ``eps`` axis scales the
    whole oscillating part back (so ``eps`` keeps its meaning, the amplitude of ``b_y``), its
    ``omega`` axis is the fundamental; the field's own ``b_x`` and ``omega`` are not used.
    JSON-serialisable, so it is part of the sweep's identity (``--resume`` refuses another)."""
    if not isinstance(field, FourierField) or field.batch_shape:
        raise ParameterError("waveform", field, "one magswim FourierField (not a batch)")
    amp = float(np.sqrt(np.sum(np.square(field.by_cos)) + np.sum(np.square(field.by_sin))))
    if not amp > 0:
        raise ParameterError("waveform", field, "a waveform whose b_y oscillates (eps > 0)")
    shape: dict[str, object] = {"bx_mean": float(field.bx_mean), "by_mean": float(field.by_mean)}
    for name in FourierField._names:
        shape[name] = [float(c) / amp for c in np.asarray(getattr(field, name))]
    return shape


def _model(alpha, beta, eps, omega, drag_ratio: float, wave) -> ChainModel:  # noqa: ANN001
    """The batched two-link model of a chunk: the paper's field, or ``wave`` (a
    :func:`waveform_shape`) scaled by ``eps`` at the fundamental ``omega``."""
    if wave is None:
        return ChainModel.dimensionless(
            alpha=alpha, beta=beta, eps=eps, omega=omega, drag_ratio=drag_ratio
        )
    e = np.asarray(eps, dtype=float)[:, None]
    field = FourierField(
        1.0,
        omega,
        bx_mean=wave["bx_mean"],
        by_mean=wave["by_mean"],
        **{k: e * np.asarray(wave[k], dtype=float) for k in FourierField._names},
    )
    return ChainModel.dimensionless(alpha=alpha, beta=beta, field=field, drag_ratio=drag_ratio)


def _solve_batch(alpha, beta, eps, omega, drag_ratio, options) -> dict[str, np.ndarray]:  # noqa: ANN001
    options = dict(options)
    wave = options.pop("waveform", None)
    n = np.size(alpha)
    out = {
        "X": np.full(n, np.nan),
        "V": np.full(n, np.nan),
        "status": np.zeros(n, dtype=np.int8),
        "n_harmonics": np.zeros(n, dtype=np.int16),
        "floquet_max": np.full(n, np.nan),
    }
    for dr in np.unique(drag_ratio):
        sel = np.flatnonzero(drag_ratio == dr)
        model = _model(alpha[sel], beta[sel], eps[sel], omega[sel], float(dr), wave)
        orb = periodic_orbit(model, **options)  # type: ignore[arg-type]
        out["X"][sel] = orb.X
        out["V"][sel] = orb.V
        out["status"][sel] = orb.status_codes
        out["n_harmonics"][sel] = orb.n_harmonics
        with np.errstate(invalid="ignore"):
            out["floquet_max"][sel] = np.max(np.abs(orb.floquet_multipliers), axis=-1)
    return out


def solve_points(
    alpha: np.ndarray,
    beta: np.ndarray,
    eps: np.ndarray,
    omega: np.ndarray,
    drag_ratio: np.ndarray,
    options: Mapping[str, object] | None = None,
) -> dict[str, np.ndarray]:
    """Solve a flat batch of dimensionless points (what one worker does with one chunk).

    Returns arrays ``X`` [l], ``V`` [l/t_m], ``status`` (int codes), ``n_harmonics`` and
    ``floquet_max`` (largest Floquet multiplier modulus), each of the batch's length. When the
    batched solve raises (one point it cannot take spoils the batch), the batch is split in
    halves and each solved again, down to single points: a point that raises on its own gets
    status :data:`POINT_ERROR` (NaN values) and every other point its own result.
    """
    options = dict(options or {})
    args = [np.asarray(a, dtype=float).ravel() for a in (alpha, beta, eps, omega, drag_ratio)]
    try:
        return _solve_batch(*args, options)
    except Exception:  # noqa: BLE001 - any error of the batch: split and retry
        n = args[0].size
        if n == 1:
            return {
                "X": np.full(1, np.nan),
                "V": np.full(1, np.nan),
                "status": np.full(1, POINT_ERROR, dtype=np.int8),
                "n_harmonics": np.zeros(1, dtype=np.int16),
                "floquet_max": np.full(1, np.nan),
            }
        half = n // 2
        lo = solve_points(*(a[:half] for a in args), options)
        hi = solve_points(*(a[half:] for a in args), options)
        return {k: np.concatenate([lo[k], hi[k]]) for k in lo}


def solve_chunk(grid, k: int, options: Mapping[str, object]) -> dict[str, np.ndarray]:  # noqa: ANN001
    """Worker task: solve chunk ``k`` of ``grid`` and return every stored variable of it (the
    points are computed from the grid here, so a task carries only the chunk's number)."""
    from magswim.sweeps.storage import chunk_values

    chunk = grid.chunk(k)
    dimless = grid.points(chunk.start, chunk.stop)
    keys = ("alpha", "beta", "eps", "omega", "drag_ratio")
    res = solve_points(*(dimless[key] for key in keys), options)
    return chunk_values(grid, chunk, dimless, res, waveform=options.get("waveform"))


def solve_and_write_chunk(grid, k: int, options: Mapping[str, object], path: str) -> dict:  # noqa: ANN001
    """Worker task of ``write_on_workers``: solve chunk ``k``, write it into the store at
    ``path`` itself, and return only its checksum and a summary (``done``, status counts,
    ``X_norm`` range), so that results never travel through the sweep process."""
    from magswim.sweeps.store import write_on_worker

    values = solve_chunk(grid, k, options)
    value = write_on_worker(path, grid, k, values)
    done = values["done"] == 1
    codes, counts = np.unique(values["status"][done], return_counts=True)
    xn = values["X_norm"][done & (values["status"] == 0)]
    xn = xn[np.isfinite(xn)]
    return {
        "checksum": value,
        "done": int(done.sum()),
        "codes": dict(zip(codes.tolist(), counts.tolist(), strict=True)),
        "lo": float(xn.min()) if xn.size else None,
        "hi": float(xn.max()) if xn.size else None,
    }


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
