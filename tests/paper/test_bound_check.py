"""The displacement bound over all designs (magswim.paper.bound_check)."""

import math

import numpy as np
import pytest

from magswim import theory
from magswim.paper import bound_check as bc


def test_supremum_over_the_stable_region_is_pi_over_4_per_link():
    s = bc.leading_order_supremum()
    # independent source: the closed form pi/4 at beta = 1/3 on D -> 0 (derived by hand and by
    # SymPy below); the optimiser stops at D = 1e-12 where X differs from the limit by O(D)
    assert s.value == pytest.approx(math.pi / 4, abs=1e-9)
    assert s.per_L == pytest.approx(math.pi / 8, abs=1e-9)
    assert s.beta == pytest.approx(1 / 3, abs=1e-4) and s.alpha == pytest.approx(-4, abs=1e-3)
    assert s.D < 1e-9
    # the grid (no optimiser) stays below the supremum and close to it
    assert s.value - 1e-4 < s.grid_max <= s.value + 1e-12
    # case I (the paper's 0.63 per l) is lower
    assert s.case_I == pytest.approx(math.pi / 5, rel=1e-9) and s.case_I < s.value


def test_boundary_formula_against_the_theory_near_the_boundary():
    # B(beta) is the limit D -> 0+ of X(omega_x): X at D = 1e-9 agrees to O(D)
    for b in (-0.5, 0.0, 0.2, 1 / 3, 0.6, 0.9):
        a = (1e-9 - 16 * b) / (1 + b)
        assert theory.X_max_norm(alpha=a, beta=b) == pytest.approx(bc.boundary_bound(b), abs=1e-7)
    # and the paper's pi/5 is exceeded exactly for 0 < beta < 3/5
    bs = np.linspace(-0.99, 1, 400)
    above = bc.boundary_bound(bs) > math.pi / 5 + 1e-12
    assert np.array_equal(above, (bs > 0) & (bs < 0.6))


def test_unrestricted_beta_gives_the_same_magnitude_backwards():
    s = bc.leading_order_supremum(beta_max=20.0)
    assert s.value == pytest.approx(math.pi / 4, abs=1e-8)
    assert s.beta == pytest.approx(3, abs=1e-3) and s.alpha == pytest.approx(-12, abs=1e-2)
    assert theory.X_max_norm(alpha=s.alpha, beta=s.beta) < 0  # swims backwards


def test_symbolic_closed_form():
    import sympy as sp

    bound, crit = bc.symbolic_supremum()
    b = sp.Symbol("beta", real=True)
    assert sp.simplify(bound - sp.pi * (1 - b**2) / (5 * b**2 - 6 * b + 5)) == 0
    assert dict(crit) == {sp.Rational(1, 3): sp.pi / 4, sp.Integer(3): -sp.pi / 4}


def test_exact_model_exceeds_the_printed_bound_near_the_supremum():
    pts = bc.exact_check(eps=0.4, D_values=(0.3,))
    near, case_i = pts
    assert near.status == "success" and case_i.status == "success"
    # exact X/(eps^2 L) at eps = 0.4 above the paper's 0.31 (measured 0.355; the margin 0.02 is
    # far above the optimiser tolerance 1e-4 in log omega)
    assert near.X_exact / 2 > bc.PRINTED_X_STAR_PER_L + 0.02
    # and the finite-eps value is below its leading order here (O(eps^2) correction)
    assert near.X_exact < near.X_leading


def test_body_length_in_links():
    # the paper's swimmer: two links of equal length l, so L = 2 l
    assert bc.body_length_in_links() == 2
    assert bc.leading_order_supremum(n=51).per_L == pytest.approx(
        bc.leading_order_supremum(n=51).value / 2, rel=1e-15
    )
