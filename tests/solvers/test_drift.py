"""Drift, its error and the Floquet multipliers of solved orbits (``periodic/_drift.py``)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from magswim.errors import SolverStatus
from magswim.model.chain import ChainModel
from magswim.solvers.periodic import periodic_orbit


def one_period(model: ChainModel, q0: np.ndarray, period: float) -> np.ndarray:
    """State after one period from q0 with a tight DOP853 integration (independent of HB)."""
    res = solve_ivp(model.ode, (0.0, period), q0, method="DOP853", rtol=1e-13, atol=1e-15)
    assert res.status == 0
    return res.y[:, -1]


def test_unstable_orbit_status_confirmed_by_integration():
    """Near the eq. (5) boundary at eps = 0.4 the orbit itself is unstable (|mu| > 1); the
    growth of a perturbation over one period, integrated directly, confirms the multiplier."""
    alpha, beta, eps, omega = -3.305084745762712, 0.26271186440677974, 0.4, 0.17326312118865397
    model = ChainModel.dimensionless(alpha=alpha, beta=beta, eps=eps, omega=omega)
    orb = periodic_orbit(model)
    assert orb.status is SolverStatus.UNSTABLE_ORBIT
    assert np.isnan(orb.X)
    mu = orb.floquet_multipliers
    assert abs(mu[0]) > 1
    # monodromy by finite differences of the flow map (independent of the Magnus product)
    period = 2 * np.pi / omega
    a0 = orb.shape_at(0.0)
    h = 1e-6
    cols = []
    base = one_period(model, np.array([0, 0, *a0]), period)[2:]
    for c in range(2):
        da = np.zeros(2)
        da[c] = h
        cols.append((one_period(model, np.array([0, 0, *(a0 + da)]), period)[2:] - base) / h)
    mono = np.column_stack(cols)
    mu_fd = np.sort(np.abs(np.linalg.eigvals(mono)))[::-1]
    # FD step 1e-6 on an O(1) map: ~1e-5 relative accuracy
    assert abs(mu[0]) == pytest.approx(mu_fd[0], rel=1e-4)


def test_floquet_multipliers_match_finite_difference_monodromy():
    alpha, beta, eps, omega = 5.0, 0.0, 0.4, 0.5
    model = ChainModel.dimensionless(alpha=alpha, beta=beta, eps=eps, omega=omega)
    orb = periodic_orbit(model)
    period = 2 * np.pi / omega
    a0 = orb.shape_at(0.0)
    base = one_period(model, np.array([0, 0, *a0]), period)[2:]
    h = 1e-6
    cols = []
    for c in range(2):
        da = np.zeros(2)
        da[c] = h
        cols.append((one_period(model, np.array([0, 0, *(a0 + da)]), period)[2:] - base) / h)
    mu_fd = np.sort(np.abs(np.linalg.eigvals(np.column_stack(cols))))[::-1]
    # the leading multiplier is O(0.01-1): FD with h = 1e-6 gives ~1e-5 relative
    assert abs(orb.floquet_multipliers[0]) == pytest.approx(mu_fd[0], rel=1e-4, abs=1e-8)


def test_zero_amplitude_gives_zero_drift():
    orb = periodic_orbit(ChainModel.dimensionless(alpha=5.0, beta=0.0, eps=0.0, omega=1.0))
    assert orb.status is SolverStatus.SUCCESS
    assert orb.X == 0.0
