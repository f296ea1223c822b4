"""The public collocation tools: the periodic solver's orbit satisfies their equations."""

from __future__ import annotations

import numpy as np

from magswim import ChainModel, periodic_orbit
from magswim.model.shape_dynamics import shape_dynamics
from magswim.solvers.periodic.collocation import (
    collocation_matrix,
    diff_matrix,
    nodes_from_coefficients,
    phases,
)


def test_diff_matrix_is_exact_on_the_resolved_harmonics():
    s = phases(8)
    f = np.sin(3 * s) + np.cos(8 * s)
    # d/ds of a trigonometric polynomial of degree <= K is exact to rounding
    assert np.abs(diff_matrix(8) @ f - (3 * np.cos(3 * s) - 8 * np.sin(8 * s))).max() < 1e-12


def test_the_solvers_orbit_solves_the_collocation_equations():
    model = ChainModel.dimensionless(alpha=-2.46, beta=0.186, eps=0.2, omega=0.24174366589426918)
    orbit = periodic_orbit(model)
    k = 24
    a = nodes_from_coefficients(orbit.coefficients, k)
    dyn = shape_dynamics(model)
    r = dyn.rates(phases(k)[None], a[None], jacobian=True, velocities=False)
    omega = float(dyn.omega[0])
    res = omega * (diff_matrix(k) @ a) - r.rates[0]
    assert np.abs(res).max() < 1e-12  # the solver's Newton tolerance 1e-13 of the amplitude
    # the Newton matrix is the derivative of that residual (a finite difference, 1e-6 step:
    # error O(h) ~ 1e-6 of the second derivative)
    big = collocation_matrix(k, omega, r.jacobian[0])
    da = np.random.default_rng(0).normal(size=a.shape) * 1e-6
    r2 = dyn.rates(phases(k)[None], (a + da)[None], velocities=False).rates[0]
    res2 = omega * (diff_matrix(k) @ (a + da)) - r2
    lin = big @ da.T.ravel()
    assert np.abs((res2 - res).T.ravel() - lin).max() < 1e-10
