"""``magswim.solvers.periodic.result``: the periodic orbit's statuses, summary and shape."""

from __future__ import annotations

import numpy as np
import pytest

from magswim import ChainModel
from magswim.errors import NumericalError, SolverStatus
from magswim.solvers.periodic import periodic_orbit
from magswim.solvers.periodic.result import raise_for_status


def test_statuses_as_codes_success_and_summary():
    # alpha = -5, beta = 0 violates eq. (5) (a destabilising spring alone): no orbit
    orb = periodic_orbit(ChainModel.dimensionless(alpha=[5.0, -5.0], beta=0.0, eps=0.4, omega=1.0))
    assert orb.status_codes.tolist() == [0, SolverStatus.UNSTABLE_PARAMETERS.code]
    assert orb.status_codes.dtype == np.int8 and orb.success.tolist() == [True, False]
    assert not orb.all_ok
    assert orb.summary() == (
        "1 converged; 1 unstable_parameters (" + SolverStatus.UNSTABLE_PARAMETERS.message + ")"
    )
    with pytest.raises(NumericalError) as err:
        raise_for_status(orb)
    assert err.value.status is SolverStatus.UNSTABLE_PARAMETERS


def test_shape_at_interpolates_the_nodes_and_is_periodic():
    orb = periodic_orbit(ChainModel.dimensionless(alpha=5.0, beta=0.2, eps=0.4, omega=2.0))
    raise_for_status(orb)  # success: no error
    T = float(orb.period)
    t = np.linspace(0, T, 9)
    a = orb.shape_at(t)
    assert a.shape == (9, 2)
    # the Fourier series is T-periodic: to rounding of its O(0.1-1) terms
    np.testing.assert_allclose(orb.shape_at(t + T), a, atol=1e-13)
    np.testing.assert_allclose(a[0], a[-1], atol=1e-13)
