"""The closed forms the report's prose states (magswim.paper.report.claims).

Independent sources: the numerical supremum of the leading-order displacement (grid and
optimiser, magswim.paper.bound_check), a root of the numerical B(beta) by Brent's method, and the
spring's free length from magswim.design.spring (its own closed form and the numerical stiffness
of PreloadedSpring).
"""

import math

import numpy as np
import pytest
import sympy as sp
from scipy import optimize

from magswim.design.spring import l0_over_b_for_alpha
from magswim.model.spring_mechanism import PreloadedSpring
from magswim.paper import bound_check as bc
from magswim.paper.report import claims


@pytest.fixture(scope="module")
def c():
    return claims.bound_claims()


def test_bound_claims_match_the_numerics(c):
    sup = bc.leading_order_supremum()
    # the optimiser stops at D = 1e-12, where X differs from the limit by O(D): 1e-9
    assert float(c.sup) == pytest.approx(sup.value, abs=1e-9)
    assert float(c.sup_per_L) == pytest.approx(sup.per_L, abs=1e-9)
    assert float(c.sup_beta) == pytest.approx(sup.beta, abs=1e-4)
    assert float(c.case_I) == pytest.approx(sup.case_I, rel=1e-9)
    assert c.links == 2  # two links of length l


def test_crossings_are_the_roots_of_the_numerical_bound(c):
    b0 = bc.boundary_bound(0.0)
    root = optimize.brentq(lambda b: bc.boundary_bound(b) - b0, 0.3, 0.9, xtol=1e-14)
    assert [float(x) for x in c.crossings] == pytest.approx([0.0, root], abs=1e-12)
    assert c.exceeds_between and bc.boundary_bound(0.3) > b0


def test_latex_forms(c):
    assert claims.latex(c.case_I_per_L) == "\\frac{\\pi}{10}"
    assert claims.latex(c.sup_per_L) == "\\frac{\\pi}{8}"
    assert [claims.latex(x) for x in c.crossings] == ["0", "\\frac{3}{5}"]
    # B(beta) as printed in the prose equals the derived expression
    text = c.bound_latex
    assert text.startswith("\\frac{\\pi \\left(1 - \\beta^{2}\\right)}")
    b = sp.Symbol("beta", real=True)
    assert float(c.bound.subs(c.beta, 0.2)) == pytest.approx(
        math.pi * (1 - 0.04) / (5 * 0.04 - 1.2 + 5), rel=1e-14
    )
    assert b.name == c.beta.name


def test_spring_free_length_against_the_design_module():
    expr, (alpha, kappa) = claims.spring_free_length()
    f = sp.lambdify((alpha, kappa), expr)
    for a, k in ((-2.7, 0.25), (5.0, 1.0), (0.3, 0.05)):
        ratio = f(a, k)
        assert ratio == pytest.approx(l0_over_b_for_alpha(a, k), rel=1e-14)
        # and that spring has alpha = 16 k_eff/(b_x h2) with k~ = kappa, b = 1, b_x = h2 = 1
        s = PreloadedSpring(k, ratio, 1.0)
        assert 16 * s.effective_stiffness == pytest.approx(a, rel=1e-12, abs=1e-12)
    assert claims.latex(expr) == "2 + \\frac{\\alpha}{8 \\kappa}"


def test_experiments_eps_range():
    lo, hi = claims.experiments_eps_range()
    # the printed components: Pak et al. 10/9.5, Dreyfus et al. 10.3/8.9
    assert (lo, hi) == pytest.approx((10 / 9.5, 10.3 / 8.9), rel=1e-12)
    assert np.isfinite([lo, hi]).all()
