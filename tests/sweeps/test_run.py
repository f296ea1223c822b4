"""Parameter sweeps: values, NetCDF round trip, executors (local processes, Dask LocalCluster)."""

from __future__ import annotations

import concurrent.futures as cf

import numpy as np
import pytest
import xarray as xr

import printed_formulas as printed
from magswim.errors import ParameterError
from magswim.model.chain import ChainModel
from magswim.solvers.periodic import periodic_orbit
from magswim.sweeps import open_sweep, status_summary, sweep

OMEGA = np.geomspace(0.05, 20, 12)


def eq8_x_norm(omega, alpha, beta):
    """The paper's printed eq. (8), X/(eps^2 l): an independent source for the leading order."""
    return printed.x_norm(omega, alpha, beta, np.pi)


@pytest.fixture(scope="module")
def reference():
    return sweep(alpha=[1.0, 5.0], beta=[0.0, 0.3], eps=0.4, omega=OMEGA, n_workers=1)


def test_values_equal_direct_solver(reference):
    ds = reference
    assert ds["X"].dims == ("alpha", "beta", "eps", "drag_ratio", "omega")
    al, be, om = np.meshgrid([1.0, 5.0], [0.0, 0.3], OMEGA, indexing="ij")
    orb = periodic_orbit(ChainModel.dimensionless(alpha=al, beta=be, eps=0.4, omega=om))
    x = ds["X"].values[:, :, 0, 0, :]
    np.testing.assert_array_equal(x, orb.X)  # same batched computation
    np.testing.assert_allclose(ds["X_norm"].values[:, :, 0, 0, :], orb.X / 0.16, rtol=1e-15)
    # dimensionless quantities: pint-readable units "1", the unit of measure in in_units_of
    assert ds["X"].attrs["units"] == "1" and ds["X"].attrs["in_units_of"] == "l"
    assert ds["V"].attrs["in_units_of"] == "l/t_m" and ds["omega"].attrs["in_units_of"] == "1/t_m"
    assert "long_name" in ds["X_norm"].attrs
    assert status_summary(ds) == {"success": x.size}
    assert int(ds["done"].sum()) == x.size


def test_leading_order_beside_exact(reference):
    ds = reference
    al, be, om = np.meshgrid([1.0, 5.0], [0.0, 0.3], OMEGA, indexing="ij")
    np.testing.assert_allclose(
        ds["X_norm_leading"].values[:, :, 0, 0, :], eq8_x_norm(om, al, be), rtol=1e-12
    )
    # exact and leading order differ by O(eps^2) relative (eps = 0.4): within 30 %
    np.testing.assert_allclose(ds["X_norm"], ds["X_norm_leading"], rtol=0.3)


def test_small_eps_approaches_eq8():
    ds = sweep(alpha=5.0, beta=0.0, eps=0.01, omega=OMEGA, n_workers=1)
    # the correction is O(eps^2) = 1e-4 relative; 1e-3 leaves a factor 10 for its coefficient
    np.testing.assert_allclose(ds["X_norm"].values.ravel(), eq8_x_norm(OMEGA, 5.0, 0.0), rtol=1e-3)


def test_netcdf_round_trip(tmp_path, reference):
    out = tmp_path / "s.nc"
    ds = sweep(alpha=[1.0, 5.0], beta=[0.0, 0.3], eps=0.4, omega=OMEGA, out=out, n_workers=1)
    back = open_sweep(out)
    for name in ("X", "V", "X_norm", "V_norm", "status", "n_harmonics", "done", "floquet_max"):
        np.testing.assert_array_equal(back[name].values, ds[name].values)
        assert back[name].attrs.get("units") == ds[name].attrs.get("units")
    assert back.attrs["sweep_id"] == ds.attrs["sweep_id"]
    xr.testing.assert_identical(back["X"], ds["X"])


def test_process_pool_and_chunks_equal_inline(reference):
    with cf.ProcessPoolExecutor(max_workers=2) as pool:
        ds = sweep(
            alpha=[1.0, 5.0], beta=[0.0, 0.3], eps=0.4, omega=OMEGA, executor=pool, chunk_size=7
        )
    # chunks solve different batches: same equations, rounding-level differences only
    np.testing.assert_allclose(ds["X"], reference["X"], rtol=1e-12)
    np.testing.assert_array_equal(ds["status"], reference["status"])


def test_dask_local_cluster_equals_local(reference):
    distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(
            n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        ds = sweep(
            alpha=[1.0, 5.0], beta=[0.0, 0.3], eps=0.4, omega=OMEGA, client=client, chunk_size=10
        )
    np.testing.assert_allclose(ds["X"], reference["X"], rtol=1e-12)
    np.testing.assert_array_equal(ds["status"], reference["status"])


def test_physical_sweep_scales_dimensionless():
    """Physical parameters -> (alpha, beta, omega t_m): X_physical = l X(dimensionless)."""
    l, c_t, k, h2, b_x = 2.0, 0.5, 0.1, 1.5, 0.8
    ds = sweep(
        physical=dict(
            length=l, c_t=c_t, stiffness=k, h1=0.0, h2=h2, b_x=b_x, eps=0.4, omega=[0.3, 1.0]
        ),
        n_workers=1,
    )
    t_m = 4 * c_t * l**3 / (3 * b_x * h2)
    alpha = 16 * k / (b_x * h2)
    orb = periodic_orbit(
        ChainModel.dimensionless(alpha=alpha, beta=0.0, eps=0.4, omega=np.array([0.3, 1.0]) * t_m)
    )
    np.testing.assert_allclose(ds["X_physical"].values.ravel(), l * orb.X, rtol=1e-12)
    np.testing.assert_allclose(
        ds["V_physical"].values.ravel(),
        l * orb.X / (2 * np.pi / np.array([0.3, 1.0])),
        rtol=1e-12,
    )


def test_unstable_points_are_flagged_not_nan_silently():
    ds = sweep(alpha=[-1.0, 5.0], beta=0.0, eps=0.4, omega=1.0, n_workers=1)
    st = ds["status"].values.ravel()
    assert st[0] != 0 and st[1] == 0
    assert np.isnan(ds["X"].values.ravel()[0])
    assert "unstable_parameters" in ds["status"].attrs["flag_meanings"]


def test_errors(tmp_path):
    out = tmp_path / "a.nc"
    sweep(alpha=5.0, omega=[1.0, 2.0], out=out, n_workers=1)
    with pytest.raises(ParameterError, match="exists"):
        sweep(alpha=5.0, omega=[1.0, 2.0], out=out, n_workers=1)
    with pytest.raises(ParameterError, match="another sweep"):
        sweep(alpha=5.0, omega=[1.0, 3.0], out=out, resume=True, n_workers=1)
    bad = tmp_path / "bad.nc"
    bad.write_bytes(b"CDF\x01 truncated garbage")
    with pytest.raises(ParameterError, match="corrupt"):
        sweep(alpha=5.0, omega=[1.0, 2.0], out=bad, resume=True)
    with pytest.raises(ParameterError, match="omega"):
        sweep(alpha=5.0, omega=[])
    with pytest.raises(ParameterError, match="omega"):
        sweep(alpha=5.0, omega=[-1.0])
    with pytest.raises(ParameterError, match="out"):
        sweep(alpha=5.0, omega=1.0, out=tmp_path / "missing" / "x.nc")


NC_KW = dict(alpha=[1.0, 5.0, 20.0], beta=0.0, eps=0.4, omega=[0.5, 1.0, 2.0], chunk_size=3,
             n_workers=1)  # fmt: skip


def _count_writes(monkeypatch) -> list[int]:
    from magswim.sweeps import store

    written: list[int] = []
    real = store.Store.write

    def write(self, k, values):  # noqa: ANN001, ANN202
        written.append(k)
        return real(self, k, values)

    monkeypatch.setattr(store.Store, "write", write)
    return written


def test_a_short_netcdf_sweep_writes_no_store_chunk(tmp_path, monkeypatch):
    written = _count_writes(monkeypatch)
    ds = sweep(out=tmp_path / "s.nc", **NC_KW)
    assert written == []  # shorter than CHECKPOINT_S: the NetCDF file only
    np.testing.assert_array_equal(ds["X"].values, sweep(**NC_KW)["X"].values)
    assert [p.name for p in tmp_path.iterdir()] == ["s.nc"]


def test_a_netcdf_sweep_saves_its_chunks_after_the_checkpoint(tmp_path, monkeypatch):
    from magswim.sweeps import run

    monkeypatch.setattr(run, "CHECKPOINT_S", 0.0)  # from the first chunk on
    written = _count_writes(monkeypatch)
    ds = sweep(out=tmp_path / "s.nc", **NC_KW)
    assert sorted(written) == [0, 1, 2]
    np.testing.assert_array_equal(ds["X"].values, sweep(**NC_KW)["X"].values)


def test_an_interrupted_netcdf_sweep_saves_what_it_computed(tmp_path, monkeypatch):
    import signal

    from magswim.sweeps import tasks
    from magswim.sweeps.interrupt import SweepInterrupted

    real = tasks.solve_chunk

    def solve(grid, k, options):  # noqa: ANN001, ANN202
        if k == 2:
            signal.raise_signal(signal.SIGINT)  # Ctrl-C while the third chunk is solved
        return real(grid, k, options)

    monkeypatch.setattr(tasks, "solve_chunk", solve)
    out = tmp_path / "s.nc"
    with pytest.raises(SweepInterrupted) as info:
        sweep(out=out, **NC_KW)
    monkeypatch.undo()
    store = tmp_path / "s.nc.zarr"
    assert info.value.where == str(store) and "6 of 9 points saved" in str(info.value)
    assert int(open_sweep(store)["done"].sum()) == 6  # the two chunks of the NetCDF file only
    resumed = sweep(out=out, resume=True, **NC_KW)
    assert resumed.attrs["points_computed"] == 3
    np.testing.assert_array_equal(resumed["X"].values, sweep(**NC_KW)["X"].values)
