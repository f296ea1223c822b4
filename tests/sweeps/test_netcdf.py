"""The NetCDF file of a sweep, written chunk by chunk with netCDF4: the same dataset as the one
in memory (values, dtypes, attributes), in any chunk order, atomically."""

from __future__ import annotations

import numpy as np

from magswim.sweeps.grid import Grid
from magswim.sweeps.netcdf import NetcdfFile
from magswim.sweeps.storage import MemoryResult, open_sweep, variable_specs

AXES = dict(alpha=[1.0, 2.0, 3.0], beta=[0.0, 0.5], eps=0.4, drag_ratio=2.0, omega=[1.0, 2.0])


def _values(grid: Grid, k: int) -> dict[str, np.ndarray]:
    """Made-up values of chunk ``k`` (every variable, its dtype; NaN in X for one point)."""
    chunk = grid.chunk(k)
    flat = np.arange(chunk.start, chunk.stop, dtype=float).reshape(chunk.shape)
    out = {n: (flat * 1.5 - 2).astype(dt) for n, (dt, _, _) in variable_specs(grid.mode).items()}
    out["X"] = np.where(flat == 3, np.nan, flat / 7)
    out["status"] = (flat % 3 - 1).astype(np.int8)
    out["done"] = np.ones(chunk.shape, dtype=np.int8)
    return out


def test_a_file_written_in_any_chunk_order_is_the_dataset_in_memory(tmp_path):
    grid = Grid.build("dimensionless", AXES, 4)
    mem = MemoryResult(grid, "sweep-id", {"tail_tol": 1e-9})
    nc = NetcdfFile(tmp_path / "s.nc", grid, mem.attrs)
    for k in reversed(range(grid.n_chunks)):
        mem.write(k, _values(grid, k))
        nc.write(k, _values(grid, k))
    assert not (tmp_path / "s.nc").exists()  # a temporary until finished
    nc.finish()
    assert [p.name for p in tmp_path.iterdir()] == ["s.nc"]
    back, ref = open_sweep(tmp_path / "s.nc", sweep_id="sweep-id"), mem.dataset()
    assert list(back.data_vars) == list(ref.data_vars)
    for name in ref.variables:
        np.testing.assert_array_equal(back[name].values, ref[name].values)
        assert back[name].dtype == ref[name].dtype, name
        assert set(back[name].attrs) == set(ref[name].attrs), name
    assert back["status"].attrs["flag_meanings"] == ref["status"].attrs["flag_meanings"]
    assert back.attrs["sweep_id"] == "sweep-id" and back.attrs["mode"] == "dimensionless"


def test_discard_leaves_nothing(tmp_path):
    grid = Grid.build("dimensionless", AXES, 4)
    nc = NetcdfFile(tmp_path / "s.nc", grid, MemoryResult(grid, "id", {}).attrs)
    nc.write(0, _values(grid, 0))
    nc.discard()
    assert list(tmp_path.iterdir()) == []
