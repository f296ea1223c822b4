"""The batched Newton iteration and its guesses (magswim.solvers.periodic._newton)."""

from __future__ import annotations

import numpy as np

from magswim.errors import SolverStatus
from magswim.model.chain import ChainModel
from magswim.model.shape_dynamics import shape_dynamics
from magswim.solvers.periodic import periodic_orbit


def test_not_converged_status_with_too_few_iterations():
    orb = periodic_orbit(
        ChainModel.dimensionless(alpha=5.0, beta=0.0, eps=0.8, omega=1.0), max_iter=1
    )
    assert orb.status is SolverStatus.NOT_CONVERGED
    assert np.isnan(orb.X)


def test_closed_form_linear_guess_matches_fft_guess():
    """The paper-field shortcut of the linear-response guess against the generic one (FFT of
    f(t, a_ref) over the period, through the generic core): the same first harmonic, to
    rounding."""
    from magswim.model.shape_dynamics import straight_state_jacobian
    from magswim.solvers.periodic._newton import linear_guess
    from magswim.solvers.periodic._spectral import Grid

    model = ChainModel.dimensionless(
        alpha=np.array([5.0, -2.7, 3.0]), beta=np.array([0.0, 0.45, -0.1]), eps=0.4, omega=1.3
    )
    fast, generic = shape_dynamics(model), shape_dynamics(model, fast=False)
    jac = straight_state_jacobian(fast)
    for grid in (Grid(16, True), Grid(12, False)):
        np.testing.assert_allclose(
            linear_guess(fast, grid, jac), linear_guess(generic, grid, jac), atol=1e-13
        )
