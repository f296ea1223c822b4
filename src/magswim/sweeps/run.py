"""Parameter sweeps of the exact (periodic) gait, on local processes or a Dask cluster.

:func:`sweep` evaluates ``X`` and ``V`` on the full grid (outer product) of the given parameter
values with the periodic solver (:func:`magswim.solvers.periodic.periodic_orbit`), beside the
leading-order values of :mod:`magswim.theory.leading_order` (eq. 8), and returns an
:class:`xarray.Dataset`. The grid (:class:`~magswim.sweeps.grid.Grid`, never materialised) is
cut into chunks of points, each solved as one batch by a worker: local processes by default, or
a Dask distributed cluster (a scheduler address or a :class:`distributed.Client`). At most a
few chunks are in flight at once, so the memory of the calling process does not grow with the
grid.

With ``out=``, every finished chunk is written at once as its own region of a Zarr store
(:mod:`~magswim.sweeps.store`) with a checksum; ``resume=True`` verifies the chunks on disk and
computes only the others. An ``out`` ending in ``.nc`` runs in the store ``out + ".zarr"`` and
is exported to that one NetCDF file when every point is done (the store is then removed).
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import math
import shutil
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

from magswim import _validation as check
from magswim.errors import ParameterError
from magswim.sweeps import executors as ex
from magswim.sweeps.estimate import LARGE_SWEEP, MAX_POINTS, check_size
from magswim.sweeps.grid import PHYSICAL_AXES, Grid, sweep_id
from magswim.sweeps.storage import FILE_VERSION, MemoryResult, is_store, open_sweep
from magswim.sweeps.store import Store, check_target, clean_stale, stale_start, write_netcdf

#: The most points whose results may be in flight back to the sweep process at once (about
#: 70 MB), unless the workers write their chunks themselves (``write_on_workers``).
MAX_INFLIGHT_POINTS = 1_000_000

#: Times a chunk whose Dask future failed is submitted again before the sweep stops.
CHUNK_RETRIES = 2


class SweepInterrupted(KeyboardInterrupt):  # noqa: N818 - a KeyboardInterrupt, named as one
    """The sweep was stopped by SIGINT or SIGTERM; every finished chunk is saved.

    ``signum``, ``points_done`` (saved), ``points`` (of the grid), ``where`` (the store or
    file), ``exit_code`` (``128 + signum``: 130 for SIGINT, 143 for SIGTERM).
    """

    def __init__(self, signum: int, points_done: int, points: int, where: str | None) -> None:
        self.signum, self.points_done, self.points, self.where = signum, points_done, points, where
        self.exit_code = 128 + int(signum)
        name = signal.Signals(signum).name
        if where is None:
            msg = f"interrupted ({name}): {points_done:,} of {points:,} points computed, not saved"
        else:
            msg = (
                f"interrupted ({name}): {points_done:,} of {points:,} points saved in {where}; "
                "rerun the same command with --resume (resume=True) to continue"
            )
        super().__init__(msg)


@dataclass
class SweepResult:
    """What :func:`run_sweep` returns: the dataset, a summary counted chunk by chunk (without
    reading the whole grid again) and the notes (estimate, capped workers, corrupt chunks)."""

    dataset: xr.Dataset
    points: int
    points_done: int = 0
    points_computed: int = 0
    status: dict[str, int] = field(default_factory=dict)
    X_norm_min: float | None = None
    X_norm_max: float | None = None
    notes: list[str] = field(default_factory=list)
    chunks_recomputed: list[int] = field(default_factory=list)


class _Tally:
    def __init__(self) -> None:
        self.done = 0
        self.codes: dict[int, int] = {}
        self.lo = math.inf
        self.hi = -math.inf

    def add(self, _k: int, values: Mapping[str, np.ndarray]) -> None:
        done = values["done"] == 1
        self.done += int(done.sum())
        codes, n = np.unique(values["status"][done], return_counts=True)
        for c, m in zip(codes, n, strict=True):
            self.codes[int(c)] = self.codes.get(int(c), 0) + int(m)
        xn = values["X_norm"][done & (values["status"] == 0)]
        xn = xn[np.isfinite(xn)]
        if xn.size:
            self.lo, self.hi = min(self.lo, float(xn.min())), max(self.hi, float(xn.max()))

    def add_summary(self, s: Mapping) -> None:
        self.done += int(s["done"])
        for c, m in s["codes"].items():
            self.codes[int(c)] = self.codes.get(int(c), 0) + int(m)
        if s["lo"] is not None:
            self.lo, self.hi = min(self.lo, s["lo"]), max(self.hi, s["hi"])

    def into(self, res: SweepResult) -> None:
        from magswim.sweeps.storage import status_attrs

        attrs = status_attrs()
        labels = dict(zip(attrs["flag_values"], attrs["flag_meanings"].split(), strict=True))
        res.points_done = self.done
        res.status = {labels[c]: n for c, n in sorted(self.codes.items()) if c in labels}
        res.X_norm_min = self.lo if math.isfinite(self.lo) else None
        res.X_norm_max = self.hi if math.isfinite(self.hi) else None


class _Stop(Exception):  # noqa: N818 - internal control flow
    pass


class _Signals:
    """SIGINT/SIGTERM handlers for the duration of a sweep (main thread only): the first signal
    stops the sweep at once, except while a chunk is being written (then right after it)."""

    def __init__(self) -> None:
        self.signum: int | None = None
        self.writing = False
        self._old: dict[int, object] = {}

    def _handler(self, signum: int, _frame: object) -> None:
        if self.signum is None:
            self.signum = signum
        if not self.writing:
            raise _Stop

    def __enter__(self) -> _Signals:
        if threading.current_thread() is threading.main_thread():
            for s in (signal.SIGINT, signal.SIGTERM):
                self._old[s] = signal.signal(s, self._handler)
        return self

    def __exit__(self, *exc: object) -> None:
        for s, h in self._old.items():
            signal.signal(s, h)  # type: ignore[arg-type]

    @contextlib.contextmanager
    def shield(self) -> Iterator[None]:
        self.writing = True
        try:
            yield
        finally:
            self.writing = False
        if self.signum is not None:
            raise _Stop


def sweep(
    *,
    alpha: object = None,
    beta: object = 0.0,
    eps: object = 0.4,
    omega: object = None,
    drag_ratio: object = 2.0,
    physical: Mapping[str, object] | None = None,
    out: str | Path | None = None,
    resume: bool = False,
    overwrite: bool = False,
    executor: cf.Executor | None = None,
    scheduler: str | None = None,
    client: object = None,
    n_workers: int | None = None,
    chunk_size: int = 1000,
    progress: bool | None = None,
    solver_options: Mapping[str, object] | None = None,
    max_points: int = MAX_POINTS,
    cluster_timeout: float = ex.CLUSTER_TIMEOUT_S,
    write_on_workers: bool = False,
    waveform: object = None,
) -> xr.Dataset:
    """Exact ``X`` and ``V`` on a parameter grid, beside the leading order (paper, eq. 8).

    Parameters
    ----------
    alpha, beta, eps, omega, drag_ratio
        Dimensionless grid axes (a number or a strictly increasing 1-D sequence each):
        ``alpha = t_m/t_k``, ``beta = h1/h2``, ``eps = b_y/b_x``, ``omega`` in ``1/t_m``,
        ``drag_ratio = c_n/c_t``. The grid is their outer product; every axis becomes a
        dimension (of size 1 for a number).
    physical
        Instead of the dimensionless axes: a mapping with the SI axes ``length`` [m], ``c_t``
        [Pa s], ``stiffness`` [N m/rad], ``h1``, ``h2`` [A m^2], ``b_x`` [T], ``eps``, ``omega``
        [rad/s] and optionally ``drag_ratio``. ``X_physical`` [m] and ``V_physical`` [m/s] are
        added; the dimensionless groups are variables.
    out
        Where the sweep is saved as it runs: a Zarr store directory (each finished chunk
        written as its region, with a checksum), or a path ending in ``.nc``: the sweep runs
        in the store ``out + ".zarr"`` and is exported to that NetCDF file when done.
    resume
        Continue the sweep saved in ``out``: chunks on disk are verified against their
        checksums and only the others (missing or corrupt) are computed. A store whose start-up
        was killed (nothing saved) starts afresh; a path with nothing at all is an error.
    overwrite
        Replace an existing ``out`` (a regular file, a sweep store or an empty directory; never
        anything else). Without ``resume`` or ``overwrite`` an existing ``out`` is an error, so
        finished work is never discarded by accident.
    executor, scheduler, client
        Where chunks run: a :class:`concurrent.futures.Executor`; a Dask scheduler address
        (``"tcp://host:8786"``); or a :class:`distributed.Client`. By default local processes:
        ``n_workers`` of them (default the CPUs, at most 8; more than the CPUs is capped at
        the CPUs, with a note); ``1`` runs in this process.
    chunk_size
        The most points per chunk (one batched solve, one region of the store). Chunks follow
        the grid (a chunk is a block of whole trailing axes), so some hold fewer points. When
        resuming, the store's chunking is kept.
    progress
        Show a tqdm progress bar (default: when stderr is a terminal).
    solver_options
        Passed to :func:`~magswim.solvers.periodic.periodic_orbit` (e.g. ``tail_tol``).
    max_points
        The most points a sweep starts with (default :data:`~magswim.sweeps.estimate.MAX_POINTS`);
        a larger grid raises :class:`~magswim.errors.ParameterError` carrying its estimate.
    cluster_timeout
        Seconds a Dask cluster may have no worker, or an unreachable scheduler, before the sweep
        stops with :class:`~magswim.sweeps.executors.ClusterLostError` (finished chunks kept).
    write_on_workers
        Workers write their chunks into the store themselves and send back only a checksum
        and a summary (the store must be on a filesystem they share with this process, e.g. a
        cluster's parallel filesystem): the sweep process then neither holds nor writes
        results, which is what lets a large cluster run at full speed. Off by default (the
        calling process writes every chunk).
    waveform
        A :class:`~magswim.parameters.field.FourierField` whose *shape* replaces the paper's
        sinusoid: every point is driven by it scaled so that the equivalent amplitude of
        ``b_y`` (the root of the sum of its squared coefficients) is the point's ``eps``, at
        the fundamental ``omega``; the leading-order variables are then that waveform's (each
        harmonic of ``b_y`` gives eq. (8) at ``n omega``). Recorded in the sweep's identity.

    Returns
    -------
    xarray.Dataset
        Variables ``X, V, X_norm, V_norm`` (exact), ``X_leading, V_leading, X_norm_leading,
        V_norm_leading``, ``stable_eq5``, ``status`` (codes with ``flag_meanings``),
        ``floquet_max``, ``n_harmonics`` and ``done``, with units and descriptions as attributes
        (read lazily from a store). ``attrs["points_computed"]`` counts the points computed by
        this call.

    Raises
    ------
    SweepInterrupted
        On SIGINT or SIGTERM (a :class:`KeyboardInterrupt`): finished chunks are saved.

    Examples
    --------
    >>> import numpy as np
    >>> from magswim import sweep
    >>> ds = sweep(alpha=[1.0, 5.0], beta=0.0, eps=0.4, omega=[1.0, 2.0], n_workers=1)
    >>> dict(ds.sizes)
    {'alpha': 2, 'beta': 1, 'eps': 1, 'drag_ratio': 1, 'omega': 2}
    >>> np.round(ds["X_norm"].sel(alpha=5.0).values.ravel(), 6)
    array([0.254054, 0.149327])
    """
    return run_sweep(**{k: v for k, v in locals().items()}).dataset


def run_sweep(
    *,
    alpha: object = None,
    beta: object = 0.0,
    eps: object = 0.4,
    omega: object = None,
    drag_ratio: object = 2.0,
    physical: Mapping[str, object] | None = None,
    out: str | Path | None = None,
    resume: bool = False,
    overwrite: bool = False,
    executor: cf.Executor | None = None,
    scheduler: str | None = None,
    client: object = None,
    n_workers: int | None = None,
    chunk_size: int = 1000,
    progress: bool | None = None,
    solver_options: Mapping[str, object] | None = None,
    max_points: int = MAX_POINTS,
    cluster_timeout: float = ex.CLUSTER_TIMEOUT_S,
    write_on_workers: bool = False,
    waveform: object = None,
    note: Callable[[str], None] | None = None,
) -> SweepResult:
    """:func:`sweep`, returning a :class:`SweepResult` (the dataset and a summary); ``note``
    is called with each note as soon as it is known (the estimate before any work starts)."""
    t0 = time.perf_counter()
    options = dict(solver_options or {})
    if "waveform" in options:
        raise ParameterError("solver_options", "waveform", "no 'waveform' key (use waveform=)")
    if waveform is not None:
        options["waveform"] = ex.waveform_shape(waveform)
    mode, values = _axes(alpha, beta, eps, omega, drag_ratio, physical)
    grid = Grid.build(mode, values, chunk_size)
    max_points = int(check.integer("max_points", max_points, minimum=1))
    given = [x is not None for x in (executor, scheduler, client)]
    if sum(given) > 1:
        raise ParameterError(
            "executor/scheduler/client", "several", "at most one of executor, scheduler, client"
        )
    local = not any(given)
    workers, cap = ex.local_workers(n_workers) if local else (1, None)
    est = check_size(grid.size, workers, max_points, mode)
    sid = sweep_id(mode, grid.coords, options, FILE_VERSION)
    target = _Target.of(out, resume, overwrite)
    if write_on_workers and target.store is None:
        raise ParameterError("write_on_workers", True, "used with out= (the store they write)")
    notes: list[str] = []

    def say(text: str) -> None:
        notes.append(text)
        if note is not None:
            note(text)

    if target.finished is not None:  # resume of an exported sweep: nothing to compute
        ds = open_sweep(target.finished, sweep_id=sid)
        return _finish(ds, grid.size, 0, t0, notes, tally_of=ds)
    if cap:
        say(cap)
    if grid.size >= LARGE_SWEEP:
        say(f"sweep of {est}")
    if local and (grid.n_chunks == 1 or workers == 1):
        workers = 1
    if executor is not None and not isinstance(executor, cf.Executor):
        raise ParameterError("executor", executor, "a concurrent.futures.Executor")
    with _Signals() as sig:
        runner = _Runner(executor, scheduler, client, workers, cluster_timeout)  # connects first
        store: Store | MemoryResult | None = None
        tally = _Tally()
        computed = 0
        recomputed: list[int] = []
        ok = False
        try:
            store = target.open(grid, sid, options, say)
            if isinstance(store, Store):
                grid = store.grid
                good, recomputed = store.verify(on_chunk=tally.add) if target.resumed else (
                    np.zeros(grid.n_chunks, dtype=bool),
                    [],
                )  # fmt: skip
                if recomputed:
                    say(_corrupt_note(store, recomputed))
                todo = np.flatnonzero(~good)
            else:
                todo = np.arange(grid.n_chunks)
            bar = _bar(progress, grid, todo)

            def record(k: int, values: Mapping) -> None:
                nonlocal computed
                with sig.shield():
                    if "checksum" in values:  # written by the worker: record its checksum
                        store.commit(k, int(values["checksum"]))
                        tally.add_summary(values)
                        n = int(values["done"])
                    else:
                        store.write(k, values)
                        tally.add(k, values)
                        n = int(values["done"].size)
                    computed += n
                if bar is not None:
                    bar.update(n)

            path = str(store.path) if write_on_workers and isinstance(store, Store) else None
            try:
                runner.run(grid, todo, options, record, sig, path)
            finally:
                if bar is not None:
                    bar.close()
        except _Stop:
            runner.abort()
            where = None if target.store is None else str(target.store)
            raise SweepInterrupted(
                sig.signum or signal.SIGINT, tally.done, grid.size, where
            ) from None
        except ex.ClusterLostError as exc:
            runner.abort()
            where = "memory" if target.store is None else str(target.store)
            raise ex.ClusterLostError(
                f"{exc}: {tally.done:,} of {grid.size:,} points saved in {where}; "
                "rerun with --resume (resume=True) when the cluster is back"
            ) from None
        except BaseException:
            runner.abort()
            raise
        else:
            runner.close()
            ok = True
        finally:
            if isinstance(store, Store) and (target.nc is None or not ok):
                store.close()
        if isinstance(store, MemoryResult):
            ds = store.dataset()
        elif target.nc is not None:
            try:
                with sig.shield():
                    write_netcdf(store, target.nc)
                    shutil.rmtree(store.path, ignore_errors=True)
            except _Stop:
                pass  # a signal during the export: it finished first, and the sweep is done
            finally:
                store.close()
            ds = open_sweep(target.nc, sweep_id=sid)
        else:
            ds = open_sweep(store.path, sweep_id=sid)
    res = _finish(ds, grid.size, computed, t0, notes, tally=tally)
    res.chunks_recomputed = [int(k) for k in recomputed]
    return res


def _finish(ds, points, computed, t0, notes, tally=None, tally_of=None) -> SweepResult:  # noqa: ANN001
    ds.attrs["points_computed"] = int(computed)
    ds.attrs["elapsed_s"] = float(time.perf_counter() - t0)
    res = SweepResult(ds, int(points), points_computed=int(computed), notes=notes)
    if tally_of is not None:
        tally = _Tally()
        tally.add(0, {k: tally_of[k].values for k in ("done", "status", "X_norm")})
    tally.into(res)
    return res


def _corrupt_note(store: Store, chunks: list[int]) -> str:
    spans = ", ".join(
        f"points {store.grid.chunk(k).start}-{store.grid.chunk(k).stop - 1}" for k in chunks[:3]
    )
    more = f" and {len(chunks) - 3} more" if len(chunks) > 3 else ""
    return (
        f"{len(chunks)} chunk(s) of {store.path} did not match their checksum ({spans}{more}): "
        "computing them again"
    )


def _bar(progress: bool | None, grid: Grid, todo: np.ndarray):  # noqa: ANN202
    if progress is None:
        progress = sys.stderr.isatty()
    if not progress or todo.size == 0:
        return None
    from tqdm.auto import tqdm

    total = sum(grid.chunk(int(k)).size for k in todo) if todo.size < 100_000 else None
    return tqdm(total=total, unit="pt", desc="magswim sweep")


@dataclass
class _Target:
    """Where a sweep goes: nothing (memory), a store, or a store exported to a NetCDF file."""

    out: Path | None
    store: Path | None
    nc: Path | None
    resume: bool
    overwrite: bool
    finished: Path | None = None
    resumed: bool = False

    @classmethod
    def of(cls, out: str | Path | None, resume: bool, overwrite: bool) -> _Target:
        if out is None:
            if resume:
                raise ParameterError("resume", True, "used with out= (the store to resume)")
            return cls(None, None, None, False, False)
        path = Path(out)
        if path.suffix == ".nc":
            nc, store = path, path.with_name(path.name + ".zarr")
            kind_nc = check_target("out", nc, want="file", replace=overwrite)
        else:
            nc, store, kind_nc = None, path, None
        kind = check_target("out", store, want="dir", replace=overwrite)
        t = cls(path, store, nc, bool(resume), bool(overwrite))
        if kind == "dir" and not is_store(store) and any(store.iterdir()):
            raise ParameterError(
                "out", str(store), "a sweep store directory (it is a directory holding no sweep)"
            )
        if resume:
            if kind_nc == "file" and not is_store(store):
                t.finished = nc  # an exported sweep: checked to be the same one, nothing to do
            elif not is_store(store) and not stale_start(store) and kind is None:
                raise ParameterError(
                    "out", str(path), "an existing sweep to resume", "nothing there: drop --resume"
                )
            return t
        if not overwrite:
            if kind_nc == "file":
                raise ParameterError(
                    "out",
                    str(path),
                    "a new file (it exists: pass resume=True to continue it, or overwrite=True)",
                )
            if is_store(store):
                raise ParameterError(
                    "out",
                    str(store),
                    "a new store (it exists: pass resume=True (--resume) to continue it, or "
                    "overwrite=True)",
                )
        return t

    def open(self, grid: Grid, sid: str, options, say) -> Store | MemoryResult:  # noqa: ANN001
        """The store to fill, locked (created, replaced or opened to resume)."""
        if self.store is None:
            return MemoryResult(grid, sid, options)
        clean_stale(self.store)
        if self.resume and is_store(self.store):
            s = Store.open(self.store)
            if s.attrs.get("sweep_id") != sid:
                s.close()
                raise ParameterError(
                    "out",
                    str(self.out),
                    "a file of the same sweep to resume (same grid and solver options)",
                    "it holds another sweep; use another --out or drop --resume",
                )
            self.resumed = True
            return s
        if self.resume:
            say(f"nothing was saved in {self.out} (its start-up was interrupted): starting")
        return Store.create(self.store, grid, sid, options, replace=self.overwrite)


class _Runner:
    """Runs chunks in this process, on local processes or on a Dask cluster, at most a few in
    flight (so memory does not grow with the grid); connects when made (before anything is
    written)."""

    def __init__(self, executor, scheduler, client, workers, cluster_timeout) -> None:  # noqa: ANN001
        self.pool: cf.Executor | None = None
        self.own_pool = False
        self.client = None
        self.own_client = False
        self.watch: ex.ClusterWatch | None = None
        self.slots = 2
        if scheduler is not None:
            self.client = ex.connect(scheduler)
            self.own_client = True
        elif client is not None:
            import distributed

            if not isinstance(client, distributed.Client):
                raise ParameterError("client", client, "a distributed.Client")
            self.client = client
        if self.client is not None:
            self.watch = ex.ClusterWatch(self.client, cluster_timeout)
            self.pool = self.client.get_executor(pure=False)
            self.slots = max(1, sum(self.client.nthreads().values()))
        elif executor is not None:
            self.pool = executor
            self.slots = getattr(executor, "_max_workers", None) or 2
        self.workers = workers  # local processes, started when there is work (run)
        self.inflight: dict[cf.Future, int] = {}
        self.retries: dict[int, int] = {}

    def run(self, grid: Grid, todo: np.ndarray, options, record, sig, path=None) -> None:  # noqa: ANN001
        """Solve the chunks ``todo`` and ``record`` each as it arrives; with ``path``, the
        workers write them into that store (and return a summary)."""
        if todo.size == 0:
            return
        if self.pool is None and self.client is None and self.workers > 1 and todo.size > 1:
            self.pool = ex.start_pool(self.workers)
            self.own_pool = True
            self.slots = self.workers
        if self.pool is None:
            for k in todo:
                record(int(k), ex.solve_chunk(grid, int(k), options))
            return
        it = iter(todo)
        exhausted = False
        # results that come back to this process are bounded in points (memory); a summary of
        # a chunk written by its worker is a few numbers
        cap = None if path else max(2, MAX_INFLIGHT_POINTS // math.prod(grid.chunks_shape))
        while True:
            threads = max(self.slots, self.watch.threads if self.watch is not None else 0)
            window = 2 * threads + 2 if cap is None else min(2 * threads + 2, cap)
            while not exhausted and len(self.inflight) < window:
                k = next(it, None)
                if k is None:
                    exhausted = True
                    break
                if path is None:
                    fut = self.pool.submit(ex.solve_chunk, grid, int(k), options)
                else:
                    fut = self.pool.submit(ex.solve_and_write_chunk, grid, int(k), options, path)
                self.inflight[fut] = int(k)
            if not self.inflight:
                return
            done, _ = cf.wait(list(self.inflight), timeout=0.25, return_when=cf.FIRST_COMPLETED)
            for fut in done:
                k = self.inflight.pop(fut)
                try:
                    values = fut.result()
                except cf.process.BrokenProcessPool:
                    time.sleep(0.5)  # a signal to the process group reaches the workers first
                    if sig.signum is not None:
                        raise _Stop from None
                    raise
                except cf.CancelledError:
                    if self.client is None:
                        raise
                    raise ex.ClusterLostError(
                        "the Dask cluster stopped answering: its scheduler is gone (it "
                        "cancelled the chunks in flight)"
                    ) from None
                except Exception as exc:
                    if self.client is None:
                        raise
                    # a worker killed while its result is fetched can fail the future with an
                    # error of distributed's own (seen: a ValueError from a truncated reply):
                    # the chunk is submitted again (its points are pure functions of the grid),
                    # and the cluster watch reports a cluster that has no worker left
                    tries = self.retries.get(k, 0)
                    if tries < CHUNK_RETRIES:
                        self.retries[k] = tries + 1
                        if path is None:
                            again = self.pool.submit(ex.solve_chunk, grid, k, options)
                        else:
                            again = self.pool.submit(
                                ex.solve_and_write_chunk, grid, k, options, path
                            )
                        self.inflight[again] = k
                        continue
                    raise ex.ClusterLostError(
                        f"a chunk failed on the Dask cluster {tries + 1} times "
                        f"({type(exc).__name__}: {exc})"
                    ) from None
                record(k, values)
            if self.watch is not None:
                self.watch.check()

    def abort(self) -> None:
        """Stop at once: pending chunks cancelled, local workers killed, own client closed."""
        for fut in self.inflight:
            fut.cancel()
        self.inflight.clear()
        if self.own_pool and self.pool is not None:
            ex.stop_pool(self.pool, kill=True)
        if self.client is not None and self.own_client:
            ex.close_client(self.client)

    def close(self) -> None:
        if self.own_pool and self.pool is not None:
            ex.stop_pool(self.pool, kill=False)
        if self.client is not None and self.own_client:
            ex.close_client(self.client)


def _axes(alpha, beta, eps, omega, drag_ratio, physical):  # noqa: ANN001, ANN202
    """The sweep's mode (``"dimensionless"`` or ``"physical"``) and its axis values."""
    if physical is not None:
        if alpha is not None or omega is not None:
            raise ParameterError(
                "physical", "with alpha/omega", "given instead of the dimensionless axes"
            )
        values = dict(physical)
        values.setdefault("drag_ratio", 2.0)
        unknown = set(values) - set(PHYSICAL_AXES)
        if unknown:
            raise ParameterError("physical", sorted(unknown), f"keys among {PHYSICAL_AXES}")
        return "physical", values
    if alpha is None or omega is None:
        raise ParameterError("alpha/omega", None, "given (numbers or sequences)")
    return "dimensionless", dict(
        alpha=alpha, beta=beta, eps=eps, omega=omega, drag_ratio=drag_ratio
    )
