"""A sweep as one NetCDF file: written chunk by chunk with the netCDF4 library (no Dask, no
xarray: a chunk in memory at a time), in a temporary file beside the target that is renamed into
place once every chunk is in it; and :func:`export`, a finished store as one file.

The file holds what :func:`~magswim.sweeps.storage.open_sweep` reads: the grid's axes as
coordinate variables, every variable of :func:`~magswim.sweeps.storage.variable_specs` (zlib
level 1 with shuffle; ``_FillValue`` NaN for floats) with its attributes, and the sweep's
attributes (:func:`~magswim.sweeps.storage.dataset_attrs`).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from magswim.errors import ParameterError
from magswim.sweeps.grid import Grid
from magswim.sweeps.storage import axis_attrs, is_store, variable_specs
from magswim.sweeps.store import Store, check_target


class NetcdfFile:
    """A NetCDF file of the sweep on ``grid`` being written: :meth:`write` each chunk, then
    :meth:`finish` (flushed, synced, renamed to ``out``) or :meth:`discard`."""

    def __init__(self, out: Path, grid: Grid, attrs: Mapping[str, object]) -> None:
        import netCDF4

        self.out, self.grid = Path(out), grid
        self.sweep_id = str(attrs["sweep_id"])
        self.tmp = self.out.with_name(f".{self.out.name}.tmp-{os.getpid()}")
        self.tmp.unlink(missing_ok=True)
        self.file = netCDF4.Dataset(self.tmp, "w", format="NETCDF4")
        try:
            self.file.set_auto_mask(False)
            for a in grid.axes:
                self.file.createDimension(a, grid.coords[a].size)
                var = self.file.createVariable(a, "f8", (a,), fill_value=np.nan)
                var.setncatts(axis_attrs(grid.mode, a))
                var[:] = grid.coords[a]
            self.vars = {}
            for name, (dt, _, var_attrs) in variable_specs(grid.mode).items():
                fill = np.nan if dt.kind == "f" else None
                var = self.file.createVariable(
                    name, dt, grid.axes, zlib=True, complevel=1, shuffle=True, fill_value=fill
                )
                var.setncatts(dict(var_attrs))
                self.vars[name] = var
            self.file.setncatts(dict(attrs))
        except BaseException:
            self.discard()
            raise

    def write(self, k: int, values: Mapping[str, np.ndarray]) -> None:
        """Write chunk ``k``'s ``values`` (every variable) as their region of the file."""
        region = self.grid.chunk(k).region
        for name, var in self.vars.items():
            var[region] = values[name]

    def read(self, k: int) -> dict[str, np.ndarray]:
        """The values of chunk ``k`` written so far (every variable, its stored dtype)."""
        region = self.grid.chunk(k).region
        return {name: np.asarray(var[region]) for name, var in self.vars.items()}

    def finish(self) -> Path:
        """Close the file, sync it to disk and rename it to ``out`` (atomically)."""
        self.file.close()
        with open(self.tmp, "rb") as fh:
            os.fsync(fh.fileno())
        os.replace(self.tmp, self.out)
        return self.out

    def discard(self) -> None:
        """Close and remove the temporary file (an interrupted or failed sweep)."""
        try:
            if self.file.isopen():
                self.file.close()
        finally:
            self.tmp.unlink(missing_ok=True)


def export(store: str | Path, out: str | Path, *, overwrite: bool = False) -> Path:
    """Write the finished sweep in ``store`` to one NetCDF file ``out`` (atomically: a
    temporary file beside it, then :func:`os.replace`). Every chunk is verified as it is
    copied (one read of the store).

    Raises
    ------
    ParameterError
        When ``store`` is not a store, is being written, has missing or corrupt chunks, or
        ``out`` exists (without ``overwrite``) or is not a regular file.
    """
    store, out = Path(store), Path(out)
    if not is_store(store):
        raise ParameterError("STORE", str(store), "a magswim sweep store (a directory)")
    if out.suffix != ".nc":
        raise ParameterError("OUT", str(out), "a NetCDF file name ending in .nc")
    kind = check_target("OUT", out, want="file", replace=overwrite)
    if kind is not None and not overwrite:
        raise ParameterError("OUT", str(out), "a new file (it exists: pass --overwrite)")
    s = Store.open(store)
    try:
        if s.claimed:
            raise ParameterError("STORE", str(store), "a finished sweep", "nothing saved in it")
        nc = NetcdfFile(out, s.grid, s.attrs)
        try:
            good, corrupt = s.verify(on_chunk=nc.write)
            _check_finished(store, good, corrupt)
        except BaseException:
            nc.discard()
            raise
        return nc.finish()
    finally:
        s.close()


def _check_finished(store: Path, good: np.ndarray, corrupt: list[int]) -> None:
    if corrupt:
        raise ParameterError(
            "STORE",
            str(store),
            "a store whose chunks match their checksums",
            f"{len(corrupt)} corrupt chunk(s): run the sweep again with --resume",
        )
    if not good.all():
        raise ParameterError(
            "STORE",
            str(store),
            "a finished sweep",
            f"{int((~good).sum())} of {good.size} chunks not done: finish it with --resume",
        )
