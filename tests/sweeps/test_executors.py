"""Per-point failure (a point the solver rejects gets its own status, the rest of its chunk is
kept) and the cap of local workers at the CPUs."""

from __future__ import annotations

import numpy as np

from magswim.errors import SolverStatus
from magswim.model.chain import ChainModel
from magswim.solvers.periodic import periodic_orbit
from magswim.sweeps import open_sweep, status_summary, sweep
from magswim.sweeps.executors import cpu_count, local_workers


def test_one_impossible_point_does_not_spoil_its_chunk(tmp_path):
    omega = np.array([1e-320, 0.3, 1.0, 2.5])
    out = tmp_path / "s.zarr"
    ds = sweep(alpha=[1.0, 5.0], beta=0.0, eps=0.4, omega=omega, out=out, n_workers=1)
    status = ds["status"].values[:, 0, 0, 0, :]
    assert np.all(status[:, 0] == SolverStatus.POINT_ERROR.code) and np.all(status[:, 1:] == 0)
    assert np.all(np.isnan(ds["X"].values[:, 0, 0, 0, 0]))
    assert status_summary(ds) == {"point_error": 2, "success": 6}
    assert "point_error" in ds["status"].attrs["flag_meanings"]
    # the valid points equal a direct batched solve of them alone (other batch: rounding only)
    al, om = np.meshgrid([1.0, 5.0], omega[1:], indexing="ij")
    orb = periodic_orbit(ChainModel.dimensionless(alpha=al, beta=0.0, eps=0.4, omega=om))
    np.testing.assert_allclose(ds["X"].values[:, 0, 0, 0, 1:], orb.X, rtol=1e-12)
    # every point of the chunk is saved, so resuming computes nothing again
    assert int(open_sweep(out)["done"].sum()) == 8
    again = sweep(alpha=[1.0, 5.0], beta=0.0, eps=0.4, omega=omega, out=out, resume=True)
    assert again.attrs["points_computed"] == 0


def test_workers_capped_at_the_cpus():
    cpus = cpu_count()
    assert local_workers(None)[0] == min(cpus, 8)
    n, note = local_workers(cpus + 38)
    assert n == cpus and note is not None and f"capped at {cpus}" in note
    assert local_workers(1) == (1, None)
