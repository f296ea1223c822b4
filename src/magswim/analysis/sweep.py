"""Parameter sweeps of the exact (periodic) gait, on local processes or a Dask cluster.

:func:`sweep` evaluates ``X`` and ``V`` on the full grid (outer product) of the given parameter
values with the periodic solver (:func:`magswim.solvers.periodic.periodic_orbit`), beside the
leading-order values of :mod:`magswim.analysis.theory` (eq. 8), and returns an
:class:`xarray.Dataset`. The grid is cut into chunks of points, each solved as one batch by a
worker of a :class:`concurrent.futures.Executor`: local processes by default, or a Dask
distributed cluster (a scheduler address or a :class:`distributed.Client`).

Interrupted sweeps lose nothing: with ``out=``, every finished chunk is written to the NetCDF file
at once, atomically (a temporary file in the same directory, then :func:`os.replace`), with a
``done`` mask; ``resume=True`` reads it back and computes only the points not done. The file
carries a ``sweep_id`` (a hash of the grid and solver options); resuming from a file of another
sweep, or from a corrupt file, raises :class:`~magswim.errors.ParameterError`.
"""

from __future__ import annotations

import concurrent.futures as cf
import hashlib
import json
import os
import sys
import time
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import xarray as xr

from magswim import _validation as check
from magswim.errors import ParameterError
from magswim.model.chain import ChainModel
from magswim.solvers.periodic import STATUS_CODES, periodic_orbit

#: Grid axes of a dimensionless sweep, in dimension order (omega last: fastest varying).
DIMENSIONLESS_AXES = ("alpha", "beta", "eps", "drag_ratio", "omega")
#: Grid axes of a physical sweep (SI units), in dimension order.
PHYSICAL_AXES = ("length", "c_t", "stiffness", "h1", "h2", "b_x", "eps", "drag_ratio", "omega")

_AXIS_ATTRS = {
    "alpha": ("1", "alpha = t_m/t_k = 16 k/(b_x h2), stiffness ratio"),
    "beta": ("1", "beta = h1/h2, magnetization ratio"),
    "eps": ("1", "eps = b_y/b_x, field amplitude ratio"),
    "omega": ("1/t_m", "field angular frequency"),
    "drag_ratio": ("1", "c_n/c_t, normal to axial drag ratio"),
    "length": ("m", "link length l"),
    "c_t": ("Pa s", "axial drag coefficient per unit length"),
    "stiffness": ("N m/rad", "joint torsion stiffness k"),
    "h1": ("A m^2", "magnetization of link 1 (rear)"),
    "h2": ("A m^2", "magnetization of link 2 (front)"),
    "b_x": ("T", "constant field component"),
}
_PHYS_OMEGA = ("rad/s", "field angular frequency")

#: Format version of the sweep file.
FILE_VERSION = 1


def _status_attrs() -> dict[str, object]:
    return {
        "flag_values": np.arange(len(STATUS_CODES), dtype=np.int8),
        "flag_meanings": " ".join(s.value for s in STATUS_CODES),
        "flag_messages": " | ".join(f"{i}: {s.message}" for i, s in enumerate(STATUS_CODES)),
        "description": "periodic solver status (0 = success; otherwise X, V are NaN, see message)",
    }


# ---------------------------------------------------------------------------- the worker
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
    ``floquet_max`` (largest Floquet multiplier modulus), each of the batch's length.
    """
    options = dict(options or {})
    n = np.size(alpha)
    out = {
        "X": np.full(n, np.nan),
        "V": np.full(n, np.nan),
        "status": np.zeros(n, dtype=np.int8),
        "n_harmonics": np.zeros(n, dtype=np.int16),
        "floquet_max": np.full(n, np.nan),
    }
    drag_ratio = np.asarray(drag_ratio, dtype=float)
    for dr in np.unique(drag_ratio):
        sel = np.flatnonzero(drag_ratio == dr)
        model = ChainModel.dimensionless(
            alpha[sel], beta[sel], eps[sel], omega[sel], drag_ratio=float(dr)
        )
        orb = periodic_orbit(model, **options)  # type: ignore[arg-type]
        out["X"][sel] = orb.X
        out["V"][sel] = orb.V
        out["status"][sel] = orb.status_codes
        out["n_harmonics"][sel] = orb.n_harmonics
        with np.errstate(invalid="ignore"):
            out["floquet_max"][sel] = np.max(np.abs(orb.floquet_multipliers), axis=-1)
    return out


# ---------------------------------------------------------------------------- grid handling
def _axis_values(name: str, value: object, *, positive: bool = False) -> np.ndarray:
    arr = np.atleast_1d(check.finite_array(name, value))
    if arr.ndim != 1 or arr.size == 0:
        raise ParameterError(name, value, "a number or a non-empty 1-D sequence of numbers")
    if positive and np.any(arr <= 0):
        raise ParameterError(name, value, "all > 0")
    return arr.astype(float)


def _grid(
    mode: str, values: Mapping[str, object]
) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """Coordinates of the grid and the flat dimensionless inputs of every point."""
    axes = DIMENSIONLESS_AXES if mode == "dimensionless" else PHYSICAL_AXES
    positive = {"omega", "drag_ratio", "length", "c_t", "b_x"}
    coords = {a: _axis_values(a, values[a], positive=a in positive) for a in axes if a in values}
    for a in axes:
        if a not in coords:
            raise ParameterError(a, None, "given (a number or a sequence)")
    if np.any(coords["eps"] < 0):
        raise ParameterError("eps", values["eps"], "all >= 0")
    mesh = np.meshgrid(*[coords[a] for a in axes], indexing="ij")
    flat = {a: m.ravel() for a, m in zip(axes, mesh, strict=True)}
    if mode == "dimensionless":
        dimless = {k: flat[k] for k in ("alpha", "beta", "eps", "omega", "drag_ratio")}
    else:
        if np.any(coords["h2"] <= 0):
            raise ParameterError("h2", values["h2"], "all > 0 (t_m = 4 c_t l^3/(3 b_x h2) > 0)")
        t_m = 4.0 * flat["c_t"] * flat["length"] ** 3 / (3.0 * flat["b_x"] * flat["h2"])
        dimless = {
            "alpha": 16.0 * flat["stiffness"] / (flat["b_x"] * flat["h2"]),
            "beta": flat["h1"] / flat["h2"],
            "eps": flat["eps"],
            "omega": flat["omega"] * t_m,
            "drag_ratio": flat["drag_ratio"],
            "t_m": t_m,
            "length": flat["length"],
        }
    return coords, dimless


def _sweep_id(mode: str, coords: Mapping[str, np.ndarray], options: Mapping[str, object]) -> str:
    payload = {
        "mode": mode,
        "coords": {k: [float(x).hex() for x in v] for k, v in coords.items()},
        "options": {k: repr(v) for k, v in sorted(options.items())},
        "version": FILE_VERSION,
    }
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()[:32]


# ---------------------------------------------------------------------------- dataset
def _leading_order(alpha: np.ndarray, beta: np.ndarray, omega: np.ndarray):
    """Leading-order ``X/(eps^2 l)``, ``V/(eps^2 l/t_m)`` and eq. (5) stability (theory)."""
    from magswim.analysis import theory

    with np.errstate(all="ignore"):
        xn = np.asarray(theory.X_norm(omega, alpha, beta, where_unstable=np.nan), dtype=float)
        vn = np.asarray(theory.V_norm(omega, alpha, beta, where_unstable=np.nan), dtype=float)
        st = np.asarray(theory.is_stable(alpha, beta)).astype(np.int8)
    return xn, vn, st, True


def _empty_dataset(
    mode: str,
    coords: Mapping[str, np.ndarray],
    dimless: Mapping[str, np.ndarray],
    sweep_id: str,
    options: Mapping[str, object],
) -> xr.Dataset:
    axes = list(coords)
    shape = tuple(v.size for v in coords.values())

    def grid(a: np.ndarray) -> np.ndarray:
        return np.asarray(a).reshape(shape)

    ds = xr.Dataset(coords={a: (a, v) for a, v in coords.items()})
    for a in axes:
        units, desc = _PHYS_OMEGA if (a == "omega" and mode == "physical") else _AXIS_ATTRS[a]
        ds[a].attrs.update(units=units, long_name=desc)
    nan = np.full(shape, np.nan)
    eps = grid(dimless["eps"])
    xn, vn, stable, have = _leading_order(
        grid(dimless["alpha"]), grid(dimless["beta"]), grid(dimless["omega"])
    )
    lo = "leading order in eps (eq. 8, magswim.analysis.theory)"
    variables = {
        "X": (nan.copy(), "l", "net displacement per cycle (exact, periodic solver)"),
        "V": (nan.copy(), "l/t_m", "mean speed omega X/(2 pi) (exact, periodic solver)"),
        "X_norm": (nan.copy(), "1", "X/(eps^2 l) (exact)"),
        "V_norm": (nan.copy(), "1", "V/(eps^2 l/t_m) (exact)"),
        "X_leading": (xn * eps**2, "l", f"X at {lo}"),
        "V_leading": (vn * eps**2, "l/t_m", f"V at {lo}"),
        "X_norm_leading": (xn, "1", f"X/(eps^2 l) at {lo}"),
        "V_norm_leading": (vn, "1", f"V/(eps^2 l/t_m) at {lo}"),
        "floquet_max": (nan.copy(), "1", "largest Floquet multiplier modulus of the orbit"),
    }
    for name, (arr, units, desc) in variables.items():
        ds[name] = (axes, arr, {"units": units, "long_name": desc})
    ds["stable_eq5"] = (
        axes,
        stable,
        {
            "units": "1",
            "long_name": "straight state stable by eq. (5) (1 yes, 0 no)",
        },
    )
    ds["status"] = (axes, np.zeros(shape, dtype=np.int8), _status_attrs())
    ds["n_harmonics"] = (
        axes,
        np.zeros(shape, dtype=np.int16),
        {"units": "1", "long_name": "harmonics used by the periodic solver (adaptive)"},
    )
    ds["done"] = (
        axes,
        np.zeros(shape, dtype=np.int8),
        {"units": "1", "long_name": "1 where the point has been computed"},
    )
    if mode == "physical":
        ds["alpha"] = (axes, grid(dimless["alpha"]), {"units": "1", "long_name": "alpha"})
        ds["beta"] = (axes, grid(dimless["beta"]), {"units": "1", "long_name": "beta"})
        ds["omega_tm"] = (axes, grid(dimless["omega"]), {"units": "1", "long_name": "omega t_m"})
        ds["t_m"] = (axes, grid(dimless["t_m"]), {"units": "s", "long_name": "visco-magnetic time"})
        ds["X_physical"] = (axes, nan.copy(), {"units": "m", "long_name": "X in metres"})
        ds["V_physical"] = (axes, nan.copy(), {"units": "m/s", "long_name": "V in m/s"})
    ds.attrs.update(
        title="magswim parameter sweep (exact periodic gait)",
        magswim_sweep_version=FILE_VERSION,
        sweep_id=sweep_id,
        mode=mode,
        solver="magswim.solvers.periodic.periodic_orbit (harmonic balance + Newton)",
        solver_options=json.dumps({k: repr(v) for k, v in sorted(options.items())}),
        leading_order="magswim.analysis.theory" if have else "unavailable",
        units_note="dimensionless units l = 1, t_m = 1 unless stated",
    )
    return ds


def _fill(ds: xr.Dataset, idx: np.ndarray, res: Mapping[str, np.ndarray], dimless) -> None:
    shape = ds["done"].shape
    eps = dimless["eps"][idx]
    with np.errstate(invalid="ignore", divide="ignore"):
        vals = {
            "X": res["X"],
            "V": res["V"],
            "X_norm": np.where(eps > 0, res["X"] / np.where(eps > 0, eps, 1.0) ** 2, np.nan),
            "V_norm": np.where(eps > 0, res["V"] / np.where(eps > 0, eps, 1.0) ** 2, np.nan),
            "floquet_max": res["floquet_max"],
            "status": res["status"],
            "n_harmonics": res["n_harmonics"],
            "done": np.ones(idx.size, dtype=np.int8),
        }
        if "X_physical" in ds:
            length = dimless["length"][idx]
            vals["X_physical"] = res["X"] * length
            vals["V_physical"] = res["V"] * length / dimless["t_m"][idx]
    for name, v in vals.items():
        arr = ds[name].values.reshape(-1)
        arr[idx] = v
        ds[name].values = arr.reshape(shape)


def _write_atomic(ds: xr.Dataset, path: Path) -> None:
    """Write ``ds`` to ``path`` via a temporary file and :func:`os.replace` (never partial)."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        ds.to_netcdf(tmp, engine="netcdf4")
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def open_sweep(path: str | Path, *, sweep_id: str | None = None) -> xr.Dataset:
    """Load a sweep file into memory, checking that it is a magswim sweep (and the expected one).

    Raises
    ------
    ParameterError
        When the file cannot be read as NetCDF (corrupt), is not a magswim sweep, or its
        ``sweep_id`` differs from ``sweep_id`` (a file from another sweep).
    """
    path = Path(path)
    try:
        with xr.open_dataset(path, engine="netcdf4") as f:
            ds = f.load()
    except FileNotFoundError:
        raise ParameterError("out", str(path), "an existing sweep file to resume") from None
    except Exception as exc:  # netCDF4/HDF5 raise OSError, ValueError, RuntimeError...
        raise ParameterError(
            "out", str(path), "a readable magswim sweep NetCDF file", f"corrupt: {exc}"
        ) from None
    if ds.attrs.get("magswim_sweep_version") != FILE_VERSION or "done" not in ds:
        raise ParameterError("out", str(path), "a magswim sweep file (version 1)")
    if sweep_id is not None and ds.attrs.get("sweep_id") != sweep_id:
        raise ParameterError(
            "out",
            str(path),
            "a file of the same sweep to resume (same grid and solver options)",
            "it holds another sweep; use another --out or drop --resume",
        )
    for name in ("status", "done", "n_harmonics", "stable_eq5"):
        ds[name] = ds[name].astype({"n_harmonics": np.int16}.get(name, np.int8))
    return ds


# ---------------------------------------------------------------------------- executors
def _make_executor(executor, scheduler, client, n_workers):
    """The executor to use and whether to shut it down at the end."""
    given = [x is not None for x in (executor, scheduler, client)]
    if sum(given) > 1:
        raise ParameterError(
            "executor/scheduler/client", "several", "at most one of executor, scheduler, client"
        )
    if executor is not None:
        if not isinstance(executor, cf.Executor):
            raise ParameterError("executor", executor, "a concurrent.futures.Executor")
        return executor, None
    if client is not None or scheduler is not None:
        try:
            import distributed
        except ImportError:  # pragma: no cover
            raise ParameterError(
                "scheduler", scheduler, "usable: install dask[distributed]"
            ) from None
        if client is None:
            if not isinstance(scheduler, str) or not scheduler:
                raise ParameterError("scheduler", scheduler, "a scheduler address 'host:port'")
            try:
                client = distributed.Client(scheduler, timeout=10)
            except (OSError, TimeoutError) as exc:
                raise ParameterError(
                    "scheduler", scheduler, "the address of a running Dask scheduler", str(exc)
                ) from None
            return client.get_executor(pure=False), client
        if not isinstance(client, distributed.Client):
            raise ParameterError("client", client, "a distributed.Client")
        return client.get_executor(pure=False), None
    workers = n_workers if n_workers is not None else min(os.cpu_count() or 1, 8)
    if not isinstance(workers, int | np.integer) or workers < 1:
        raise ParameterError("n_workers", n_workers, "an integer >= 1")
    if workers == 1:
        return None, None  # run in this process
    pool = cf.ProcessPoolExecutor(max_workers=int(workers), initializer=_die_with_parent)
    return pool, "shutdown"


def _die_with_parent() -> None:  # pragma: no cover - runs in the worker processes
    """Ask Linux to kill this worker when the sweep process dies (e.g. on SIGKILL)."""
    if sys.platform.startswith("linux"):
        import ctypes
        import signal

        try:
            ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
        except OSError:
            pass


# ---------------------------------------------------------------------------- the sweep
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
) -> xr.Dataset:
    """Exact ``X`` and ``V`` on a parameter grid, beside the leading order (paper, eq. 8).

    Parameters
    ----------
    alpha, beta, eps, omega, drag_ratio
        Dimensionless grid axes (a number or a 1-D sequence each): ``alpha = t_m/t_k``,
        ``beta = h1/h2``, ``eps = b_y/b_x``, ``omega`` in ``1/t_m``, ``drag_ratio = c_n/c_t``.
        The grid is their outer product; every axis becomes a dimension (of size 1 for a number).
    physical
        Instead of the dimensionless axes: a mapping with the SI axes ``length`` [m], ``c_t``
        [Pa s], ``stiffness`` [N m/rad], ``h1``, ``h2`` [A m^2], ``b_x`` [T], ``eps``, ``omega``
        [rad/s] and optionally ``drag_ratio``. ``X_physical`` [m] and ``V_physical`` [m/s] are
        added; the dimensionless groups are variables.
    out
        NetCDF file written incrementally (after every finished chunk, atomically).
    resume
        Continue the sweep saved in ``out``: only points not yet done are computed.
    overwrite
        Replace an existing ``out`` (otherwise an existing file without ``resume`` is an error,
        so finished work is never discarded by accident).
    executor, scheduler, client
        Where chunks run: a :class:`concurrent.futures.Executor`; a Dask scheduler address
        (``"tcp://host:8786"``); or a :class:`distributed.Client`. By default a local
        :class:`~concurrent.futures.ProcessPoolExecutor` with ``n_workers`` processes (``1``:
        in this process).
    chunk_size
        Points per chunk (one batched solve per chunk).
    progress
        Show a tqdm progress bar (default: when stderr is a terminal).
    solver_options
        Passed to :func:`~magswim.solvers.periodic.periodic_orbit` (e.g. ``tail_tol``).

    Returns
    -------
    xarray.Dataset
        Variables ``X, V, X_norm, V_norm`` (exact), ``X_leading, V_leading, X_norm_leading,
        V_norm_leading``, ``stable_eq5``, ``status`` (codes with ``flag_meanings``),
        ``floquet_max``, ``n_harmonics`` and ``done``, with units and descriptions as attributes.
        ``attrs["points_computed"]`` counts the points computed by this call.
    """
    options = dict(solver_options or {})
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
        mode = "physical"
    else:
        if alpha is None or omega is None:
            raise ParameterError("alpha/omega", None, "given (numbers or sequences)")
        values = dict(alpha=alpha, beta=beta, eps=eps, omega=omega, drag_ratio=drag_ratio)
        mode = "dimensionless"
    if not isinstance(chunk_size, int | np.integer) or chunk_size < 1:
        raise ParameterError("chunk_size", chunk_size, "an integer >= 1")
    coords, dimless = _grid(mode, values)
    sid = _sweep_id(mode, coords, options)
    path = None if out is None else Path(out)
    if path is not None:
        if path.is_dir():
            raise ParameterError("out", str(path), "a file path, not a directory")
        if not path.parent.is_dir() or not os.access(path.parent, os.W_OK | os.X_OK):
            raise ParameterError("out", str(path), "a path in an existing, writable directory")
    if resume:
        if path is None:
            raise ParameterError("resume", True, "used with out= (the file to resume)")
        ds = open_sweep(path, sweep_id=sid)
    else:
        if path is not None and path.exists() and not overwrite:
            raise ParameterError(
                "out",
                str(path),
                "a new file (it exists: pass resume=True to continue it, or overwrite=True)",
            )
        ds = _empty_dataset(mode, coords, dimless, sid, options)
        if path is not None:
            _write_atomic(ds, path)

    todo = np.flatnonzero(ds["done"].values.ravel() == 0)
    chunks = [todo[i : i + chunk_size] for i in range(0, todo.size, chunk_size)]
    if progress is None:
        progress = sys.stderr.isatty()
    bar = None
    if progress and todo.size:
        from tqdm.auto import tqdm

        bar = tqdm(total=todo.size, unit="pt", desc="magswim sweep")
    computed = 0
    t0 = time.perf_counter()

    def args_of(idx: np.ndarray) -> tuple:
        return tuple(dimless[k][idx] for k in ("alpha", "beta", "eps", "omega", "drag_ratio")) + (
            options,
        )

    def record(idx: np.ndarray, res: Mapping[str, np.ndarray]) -> None:
        nonlocal computed
        _fill(ds, idx, res, dimless)
        computed += idx.size
        if path is not None:
            _write_atomic(ds, path)
        if bar is not None:
            bar.update(idx.size)

    pool, owner = (None, None)
    try:
        local = executor is None and scheduler is None and client is None
        if chunks:
            if local and len(chunks) == 1:
                n_workers = 1
            pool, owner = _make_executor(executor, scheduler, client, n_workers)
            if pool is None:
                for idx in chunks:
                    record(idx, solve_points(*args_of(idx)))
            else:
                futures = {pool.submit(solve_points, *args_of(idx)): idx for idx in chunks}
                for fut in cf.as_completed(futures):
                    record(futures[fut], fut.result())
    finally:
        if bar is not None:
            bar.close()
        if owner == "shutdown" and pool is not None:
            pool.shutdown(wait=True, cancel_futures=True)
        elif owner is not None and owner != "shutdown":
            owner.close()
    ds.attrs["points_computed"] = int(computed)
    ds.attrs["elapsed_s"] = float(time.perf_counter() - t0)
    return ds


def status_summary(ds: xr.Dataset) -> dict[str, int]:
    """Number of points per solver status (names of :class:`SolverStatus`)."""
    codes = ds["status"].values[ds["done"].values == 1]
    return {
        STATUS_CODES[int(c)].value: int(np.sum(codes == c))
        for c in np.unique(codes)
        if 0 <= int(c) < len(STATUS_CODES)
    }


__all__ = [
    "DIMENSIONLESS_AXES",
    "PHYSICAL_AXES",
    "open_sweep",
    "solve_points",
    "status_summary",
    "sweep",
]
