"""Exact design optima (cases I, II, III) against the leading order and the paper."""

from __future__ import annotations

import numpy as np
import pytest

from magswim.analysis import theory
from magswim.analysis.exact_optimum import exact_optimum, leading_order_optimum
from magswim.errors import ParameterError
from magswim.model.chain import ChainModel
from magswim.solvers.periodic import periodic_orbit


def test_leading_order_optima_match_paper():
    # paper: case I alpha = 5, omega_v = sqrt 5, V = 0.05; case II beta = 1/3, omega_v = 4/sqrt 3,
    # V = 0.08; case III alpha ~ -2.7, beta ~ 0.45, omega ~ 1.82, V ~ 0.0873 (printed to 2-3
    # digits, hence the tolerances); the optimiser's xatol is 1e-7
    one = leading_order_optimum("I")
    assert (one.alpha, one.omega, one.V_norm) == pytest.approx((5, np.sqrt(5), 0.05), rel=1e-5)
    two = leading_order_optimum("II")
    assert (two.beta, two.omega, two.V_norm) == pytest.approx(
        (1 / 3, 4 / np.sqrt(3), 0.08), rel=1e-5
    )
    three = leading_order_optimum("III")
    assert three.alpha == pytest.approx(-2.7, abs=0.05)
    assert three.beta == pytest.approx(0.45, abs=0.005)
    assert three.omega == pytest.approx(1.82, abs=0.005)
    assert three.V_norm == pytest.approx(0.0873, abs=5e-5)
    assert theory.is_stable(three.alpha, three.beta)


def _v(alpha, beta, eps, omega):
    return float(periodic_orbit(ChainModel.dimensionless(alpha, beta, eps, omega)).V) / eps**2


@pytest.mark.parametrize("case", ["I", "III"])
def test_exact_optimum_is_a_local_maximum_and_moves_order_eps2(case):
    eps = 0.4
    lo = leading_order_optimum(case)
    ex = exact_optimum(case, eps, start=lo)
    # a maximum of the exact V: 1 % steps in each free parameter do not increase it
    for name in ("alpha", "omega") if case == "I" else ("alpha", "beta", "omega"):
        for f in (0.99, 1.01):
            p = dict(alpha=ex.alpha, beta=ex.beta, omega=ex.omega)
            p[name] *= f
            assert _v(p["alpha"], p["beta"], eps, p["omega"]) <= ex.V_norm * (1 + 1e-12)
    # the exact speed is below the leading order (paper: eq. 8 slightly over-estimates), by a
    # relative amount of order eps^2 = 0.16
    assert 0 < 1 - ex.V_norm / lo.V_norm < 0.16
    assert theory.is_stable(ex.alpha, ex.beta)


def test_small_eps_optimum_close_to_leading_order():
    lo = leading_order_optimum("II")
    ex = exact_optimum("II", 0.1, start=lo)
    # O(eps^2) = 1e-2 relative shifts (measured: beta +0.3 %, omega +0.4 %, V -0.3 %)
    assert ex.beta == pytest.approx(lo.beta, rel=2e-2)
    assert ex.omega == pytest.approx(lo.omega, rel=2e-2)
    assert ex.V_norm == pytest.approx(lo.V_norm, rel=1e-2)


def test_bad_case_and_eps():
    with pytest.raises(ParameterError, match="case"):
        exact_optimum("IV", 0.4)
    with pytest.raises(ParameterError, match="eps"):
        exact_optimum("I", 1.5)
