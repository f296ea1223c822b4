"""Where a sweep goes: nothing (memory), a Zarr store, or a NetCDF file written beside its
working store; the checks on what is there before anything is written, and opening what the
sweep fills."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from magswim.errors import ParameterError
from magswim.sweeps.grid import Grid
from magswim.sweeps.netcdf import NetcdfFile
from magswim.sweeps.storage import MemoryResult, is_claim, is_store
from magswim.sweeps.store import Store, check_target, clean_stale


@dataclass
class Target:
    """Where a sweep goes: ``store`` (``None``: memory), ``nc`` (the NetCDF file of an ``out``
    ending in ``.nc``; its working store is ``out + ".zarr"``), ``finished`` (an exported sweep
    to resume: nothing to compute) and, once opened, ``resumed`` (a store with saved chunks)."""

    out: Path | None
    store: Path | None
    nc: Path | None
    resume: bool
    overwrite: bool
    finished: Path | None = None
    resumed: bool = False

    @classmethod
    def of(cls, out: str | Path | None, resume: bool, overwrite: bool) -> Target:
        """Check ``out`` (what is there, the flags) before anything is computed or written."""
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
        if is_claim(store):
            t.resume = True  # a start-up stopped before anything was saved: nothing to lose
        if t.resume:
            if kind_nc == "file" and not is_store(store):
                t.finished = nc  # an exported sweep: checked to be the same one, nothing to do
            return t  # a store to continue, or nothing saved there yet: the sweep starts
        if not overwrite:
            t._refuse_existing(kind_nc)
        return t

    def _refuse_existing(self, kind_nc: str | None) -> None:
        if kind_nc == "file":
            raise ParameterError(
                "out",
                str(self.out),
                "a new file (it exists: pass resume=True to continue it, or overwrite=True)",
            )
        if self.store is not None and is_store(self.store):
            raise ParameterError(
                "out",
                str(self.store),
                "a new store (it exists: pass resume=True (--resume) to continue it, or "
                "overwrite=True)",
            )

    def saved_in(self) -> str | None:
        """Where finished chunks are kept: the store, once it exists (``None`` before)."""
        return str(self.store) if self.store is not None and is_store(self.store) else None

    def open(
        self, grid: Grid, sid: str, options: dict, say: Callable[[str], None], *, claim: bool
    ) -> Store | MemoryResult:
        """The store to fill, locked (created, replaced or opened to resume); with ``claim``
        (a NetCDF sweep whose chunks come back to this process), a new working store is only
        claimed (:meth:`~magswim.sweeps.store.Store.claim`), and a claimed one found on resume
        (nothing saved) is taken over."""
        if self.store is None:
            return MemoryResult(grid, sid, options)
        clean_stale(self.store)
        if self.nc is not None:
            clean_stale(self.nc)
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
            if s.claimed and claim:  # killed before anything was saved: start in it
                say(f"nothing was saved in {self.out} yet: starting")
                s.grid = grid
                return s
            self.resumed = True
            if s.claimed:
                s.grid = grid
                s.materialize()
            return s
        if self.resume:
            say(f"nothing was saved in {self.out} yet: starting")
        if self.nc is not None and claim:
            return Store.claim(self.store, grid, sid, options, replace=self.overwrite)
        # the working store of a NetCDF file is removed once the file is written: flat keys
        keys = "flat" if self.nc is not None else "nested"
        return Store.create(self.store, grid, sid, options, replace=self.overwrite, keys=keys)

    def netcdf(self, store: Store | MemoryResult) -> NetcdfFile | None:
        """The NetCDF file written as the chunks come (``None`` without one)."""
        if self.nc is None or not isinstance(store, Store):
            return None
        return NetcdfFile(self.nc, store.grid, dict(store.attrs))
