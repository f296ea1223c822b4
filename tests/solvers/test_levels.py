"""The adaptive solve level by level and the straight state (magswim.solvers.periodic._levels)."""

from __future__ import annotations

import numpy as np
import pytest

from magswim.errors import SolverStatus
from magswim.model.chain import ChainModel
from magswim.solvers.periodic import periodic_orbit


def test_convergence_in_number_of_harmonics():
    """Fixed K: the error decays geometrically (analytic orbit) and the adaptive K is reported."""
    model = ChainModel.dimensionless(alpha=5.0, beta=0.0, eps=0.8, omega=1.0)
    ref = periodic_orbit(model, n_harmonics=64).X
    errs = [abs(periodic_orbit(model, n_harmonics=k).X - ref) / abs(ref) for k in (4, 8, 12, 16)]
    assert errs[0] > 1e-6  # 4 harmonics do not resolve eps = 0.8
    for e0, e1 in zip(errs, errs[1:], strict=False):
        assert e1 < 0.1 * e0 or e1 < 1e-13
    adaptive = periodic_orbit(model)
    assert adaptive.n_harmonics in (16, 24, 32)
    assert adaptive.spectral_tail <= 1e-12
    assert abs(adaptive.X - ref) <= 1e-12 * abs(ref)


def test_unstable_parameters_status():
    """alpha < 0 in case I violates eq. (5) (alpha + 16 beta + alpha beta > 0): no orbit."""
    model = ChainModel.dimensionless(alpha=-1.0, beta=0.0, eps=0.4, omega=1.0)
    orb = periodic_orbit(model)
    assert orb.status is SolverStatus.UNSTABLE_PARAMETERS
    assert np.isnan(orb.X)
    assert "eq. (5)" in orb.summary()


def test_straight_state_stability_agrees_with_eq5():
    """The numerically linearised straight state is stable exactly where eq. (5) holds."""
    al, be = np.meshgrid(np.linspace(-8, 8, 41), np.linspace(-0.9, 0.95, 38), indexing="ij")
    eq5 = (al + 5 * be + 5 > 0) & (al + 16 * be + al * be > 0)
    # keep away from the boundary itself, where the sign of a ~0 eigenvalue is rounding
    margin = np.minimum(np.abs(al + 5 * be + 5), np.abs(al + 16 * be + al * be)) > 1e-6
    orb = periodic_orbit(ChainModel.dimensionless(alpha=al, beta=be, eps=0.0, omega=1.0))
    flagged = orb.status == SolverStatus.UNSTABLE_PARAMETERS
    np.testing.assert_array_equal(flagged[margin], ~eq5[margin])


def test_small_batches_start_at_sixteen_harmonics_and_agree_with_large_ones():
    """A one-point solve starts at 16 harmonics (per-call overhead), a large batch at 8 with a
    predicted jump: different levels, the same X (both have tails below 1e-12)."""
    from magswim.solvers.periodic.orbit import SMALL_BATCH

    omega = np.geomspace(0.3, 5.0, SMALL_BATCH + 4)
    batch = periodic_orbit(ChainModel.dimensionless(alpha=5.0, beta=0.2, eps=0.2, omega=omega))
    assert batch.all_ok and np.min(batch.n_harmonics) < 16
    for i in (0, omega.size - 1):
        one = periodic_orbit(ChainModel.dimensionless(alpha=5.0, beta=0.2, eps=0.2, omega=omega[i]))
        assert one.n_harmonics >= 16
        assert one.X == pytest.approx(batch.X[i], rel=1e-11)
