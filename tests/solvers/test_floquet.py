"""Floquet multipliers: Hill's method (the default) against the Magnus monodromy and Liouville."""

from __future__ import annotations

import numpy as np
import pytest

from magswim.errors import ParameterError, SolverStatus
from magswim.model.chain import ChainModel
from magswim.model.shape_dynamics import shape_dynamics
from magswim.solvers.periodic import periodic_orbit
from magswim.solvers.periodic._spectral import grid_for

# The held cases of the test suite: stable orbits (cases I-III), the unstable orbit near the
# eq. (5) boundary (tests/solvers/test_periodic.py), the stiff joint alpha = 1e4
# (tests/test_extremes.py) and small omega.
HELD = [
    pytest.param(5.0, 0.0, 0.4, np.sqrt(5.0), id="I-optimum"),
    pytest.param(5.0, 0.0, 0.4, 0.5, id="I-omega0.5"),
    pytest.param(-2.7, 0.45, 0.4, 1.82, id="III-optimum"),
    pytest.param(20.0, 0.0, 0.8, 10.0, id="I-eps0.8"),
    pytest.param(
        -3.305084745762712, 0.26271186440677974, 0.4, 0.17326312118865397, id="unstable-orbit"
    ),
    pytest.param(1e4, 0.0, 0.4, 1.0, id="stiff-alpha1e4"),
    pytest.param(1e4, 0.0, 1.0, 1e3, id="stiff-alpha1e4-omega1e3"),
    pytest.param(1.0, 0.0, 0.4, 0.1, id="small-omega"),
]


@pytest.mark.parametrize(("alpha", "beta", "eps", "omega"), HELD)
def test_hill_matches_magnus_monodromy(alpha, beta, eps, omega):
    """Hill's eigenvalues against the Magnus product with 8192 steps per period: the 4th-order
    scheme's error is ~1e-8 relative at the default 64-130 steps (measured), so ~1e-14 at 8192;
    Hill's agree to ~1e-13 (measured); 1e-9 leaves room for both."""
    model = ChainModel.dimensionless(alpha=alpha, beta=beta, eps=eps, omega=omega)
    hill = periodic_orbit(model)
    magnus = periodic_orbit(model, floquet="magnus", floquet_steps=8192)
    assert hill.floquet == "hill" and magnus.floquet == "magnus"
    assert hill.status is magnus.status
    assert hill.status in (SolverStatus.SUCCESS, SolverStatus.UNSTABLE_ORBIT)
    mh, mm = hill.floquet_multipliers, magnus.floquet_multipliers
    if abs(mm[0]) < 1e-100:  # underflowed (stiff: exp(-1e4 T)); Hill's is as small
        assert np.all(np.abs(mh) < 1e-90)
        return
    # the leading multiplier (it decides stability) to 1e-9 relative; the others to 1e-9 of
    # themselves plus the rounding of the monodromy product (1e-14 of its norm ~ |mu_1|): a
    # multiplier far below that (1e-163 at small omega) Magnus cannot see, Hill can (the
    # Liouville test checks it)
    assert abs(mh[0] - mm[0]) <= 1e-9 * abs(mm[0])
    np.testing.assert_allclose(mh[1:], mm[1:], rtol=1e-9, atol=1e-14 * abs(mm[0]))


@pytest.mark.parametrize(
    ("alpha", "beta", "eps", "omega"), [p for p in HELD if not p.id.startswith("stiff")]
)
def test_hill_product_is_liouville(alpha, beta, eps, omega):
    """Liouville's formula, independent of both methods: mu_1 mu_2 = exp(int_0^T tr J dt), the
    integral by the trapezoid rule on the orbit's nodes (spectrally exact). Relative 1e-9: the
    product of a multiplier near 1e-12 with one near 0.2 loses ~3 digits of the ~1e-13."""
    model = ChainModel.dimensionless(alpha=alpha, beta=beta, eps=eps, omega=omega)
    orb = periodic_orbit(model)
    dyn = shape_dynamics(model)
    grid = grid_for(int(orb.n_harmonics), True)
    a = grid.nodes_from(np.asarray(orb.coefficients)[None], np.zeros((1, 2)))
    jac = dyn.rates(grid.s[None], a, jacobian=True).jacobian[0]
    log_det = (2 * np.pi / omega) * np.mean(np.trace(jac, axis1=-2, axis2=-1))
    mu = orb.floquet_multipliers
    assert np.log(abs(mu[0] * mu[1])) == pytest.approx(log_det, rel=1e-9, abs=1e-9)


def test_reduced_hill_matrix_matches_the_full_one(monkeypatch):
    """The Hill matrix on K/2 harmonics (the default, an eighth of the eigenvalue cost) against
    the Newton matrix of all K harmonics (hill_harmonics in orbit.py): measured ~1e-13 here."""
    from magswim.solvers.periodic import orbit

    model = ChainModel.dimensionless(alpha=5.0, beta=0.0, eps=0.8, omega=1.0)
    reduced = periodic_orbit(model)
    assert reduced.n_harmonics >= 16  # so the default Hill matrix is the reduced one
    monkeypatch.setattr(orbit, "hill_harmonics", lambda k: k)
    full = periodic_orbit(model)
    np.testing.assert_allclose(
        np.abs(reduced.floquet_multipliers), np.abs(full.floquet_multipliers), rtol=1e-10
    )


def test_full_period_grid_hill_and_magnus_agree():
    """Without the half-wave symmetry (the whole period, all harmonics) both methods work too."""
    model = ChainModel.dimensionless(alpha=5.0, beta=0.0, eps=0.4, omega=0.5)
    hill = periodic_orbit(model, symmetry=False)
    magnus = periodic_orbit(model, symmetry=False, floquet="magnus", floquet_steps=8192)
    assert not hill.symmetric
    # as in test_hill_matches_magnus_monodromy
    assert abs(hill.floquet_multipliers[0] - magnus.floquet_multipliers[0]) <= 1e-9 * abs(
        magnus.floquet_multipliers[0]
    )


def test_floquet_method_is_validated():
    model = ChainModel.dimensionless(alpha=5.0, beta=0.0, eps=0.4, omega=1.0)
    with pytest.raises(ParameterError, match="floquet"):
        periodic_orbit(model, floquet="shooting")
