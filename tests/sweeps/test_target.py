"""Where a sweep goes: what ``out`` may be before anything is written, the claimed working
store of a NetCDF sweep, and where its chunks are said to be saved."""

from __future__ import annotations

import numpy as np
import pytest

from magswim.errors import ParameterError
from magswim.sweeps import open_sweep, sweep
from magswim.sweeps.grid import Grid
from magswim.sweeps.store import Store
from magswim.sweeps.target import Target

KW = dict(alpha=[1.0, 5.0], beta=0.0, eps=0.4, omega=[0.5, 1.0], n_workers=1)
GRID = Grid.build("dimensionless", dict(alpha=[1.0, 5.0], beta=0.0, eps=0.4, drag_ratio=2.0,
                                        omega=[0.5, 1.0]), 2)  # fmt: skip


def test_out_checked_before_anything_is_written(tmp_path):
    assert Target.of(None, False, False).store is None
    with pytest.raises(ParameterError, match="resume"):
        Target.of(None, True, False)
    t = Target.of(tmp_path / "x.nc", False, False)
    assert (t.nc, t.store) == (tmp_path / "x.nc", tmp_path / "x.nc.zarr")
    assert Target.of(tmp_path / "never.zarr", True, False).finished is None  # it will start
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "notes.txt").write_text("mine")
    with pytest.raises(ParameterError, match="holding no sweep"):
        Target.of(tmp_path / "full", False, False)
    sweep(out=tmp_path / "done.nc", **KW)
    with pytest.raises(ParameterError, match="exists"):
        Target.of(tmp_path / "done.nc", False, False)
    assert Target.of(tmp_path / "done.nc", True, False).finished == tmp_path / "done.nc"
    assert list(tmp_path.iterdir()) != [] and not (tmp_path / "x.nc.zarr").exists()


def test_a_netcdf_sweep_claims_its_store_and_takes_a_claim_over(tmp_path):
    notes: list[str] = []
    t = Target.of(tmp_path / "x.nc", False, False)
    s = t.open(GRID, "sid", {}, notes.append, claim=True)
    try:
        assert isinstance(s, Store) and s.claimed and s.grid is GRID
        assert [p.name for p in (tmp_path / "x.nc.zarr").iterdir()] == ["zarr.json"]
        assert t.saved_in() == str(tmp_path / "x.nc.zarr")
    finally:
        s.close()
    with pytest.raises(ParameterError, match="nothing saved"):
        open_sweep(tmp_path / "x.nc.zarr")
    # the claim of a killed sweep: the same command (with or without --resume) starts in it
    assert Target.of(tmp_path / "x.nc", False, False).resume
    again = Target.of(tmp_path / "x.nc", True, False)
    s = again.open(GRID, "sid", {}, notes.append, claim=True)
    try:
        assert s.claimed and not again.resumed and "nothing was saved" in notes[-1]
        s.materialize()  # what a checkpoint does: the arrays, every chunk still to do
        good, corrupt = s.verify()
        assert not s.claimed and not good.any() and corrupt == []
        np.testing.assert_array_equal(s.grid.coords["omega"], [0.5, 1.0])
    finally:
        s.close()
    with pytest.raises(ParameterError, match="another sweep"):
        Target.of(tmp_path / "x.nc", True, False).open(GRID, "other", {}, notes.append,
                                                       claim=True)  # fmt: skip
