"""magswim.design.optimum: leading-order optima (SciPy) against the SymPy closed forms and the
paper; exact finite-eps optima against the leading order."""

from __future__ import annotations

import numpy as np
import pytest

from magswim import theory
from magswim.design import optimum as designs
from magswim.errors import ParameterError
from magswim.model.chain import ChainModel
from magswim.solvers.periodic import periodic_orbit
from magswim.theory import symbolic as s

# The optimum of a smooth function is flat: an optimiser tolerance of 1e-10 on the objective
# gives the location to ~sqrt(1e-16/curvature) ~ 1e-7 relative; values agree to ~1e-12.
LOC = 1e-6
VAL = 1e-10


@pytest.mark.parametrize(
    "case, closed",
    [("I", s.case_I_optimum), ("II", s.case_II_optimum), ("III", s.case_III_optimum)],
)
def test_numerical_optimum_equals_symbolic_closed_form(case, closed):
    num = designs.leading_order_optimum(case)
    ref = closed()
    assert num.alpha == pytest.approx(float(ref.alpha), rel=LOC, abs=LOC)
    assert num.beta == pytest.approx(float(ref.beta), rel=LOC, abs=LOC)
    assert num.omega == pytest.approx(float(ref.omega_v), rel=LOC)
    assert num.V_norm == pytest.approx(float(ref.V), rel=VAL)
    assert num.stable
    assert num.X_norm == pytest.approx(
        float(theory.X_norm(omega=num.omega, alpha=num.alpha, beta=num.beta))
    )


def test_optimal_designs_reproduce_paper_to_printed_precision():
    one, two, three = (designs.leading_order_optimum(c) for c in ("I", "II", "III"))
    # case I: alpha = 5, omega_v = sqrt 5, V = 0.05 (printed to 2 decimals)
    assert round(one.alpha, 4) == 5.0 and round(one.omega, 4) == round(np.sqrt(5), 4)
    assert round(one.V_norm, 2) == 0.05
    # case II: beta = 1/3, omega_v = 4/sqrt 3, V = 0.08
    assert round(two.beta, 5) == round(1 / 3, 5) and round(two.omega, 4) == round(4 / 3**0.5, 4)
    assert round(two.V_norm, 2) == 0.08
    # case III: alpha ~ -2.7, beta ~ 0.45, omega_v ~ 1.82, V ~ 0.0873; destabilizing spring
    assert round(three.alpha, 1) == -2.7 and round(three.beta, 2) == 0.45
    assert round(three.omega, 2) == 1.82 and round(three.V_norm, 4) == 0.0873
    assert three.alpha < 0 and theory.is_stable(alpha=three.alpha, beta=three.beta)
    # "60% increase" (II vs I) and "9% increase" (III vs II)
    assert round(100 * (two.V_norm / one.V_norm - 1)) == 60
    assert round(100 * (three.V_norm / two.V_norm - 1)) == 9


def test_case_III_is_the_maximum_over_a_grid_of_the_stable_region():
    best = designs.leading_order_optimum("III")
    a, b = np.meshgrid(np.linspace(-6, 30, 721), np.linspace(-0.99, 0.99, 397))
    v = theory.V_max_norm(alpha=a, beta=b, where_unstable=-np.inf)
    assert best.V_norm >= v.max() - 1e-12


def test_displacement_bound_case_I():
    bound = designs.displacement_bound_case_I()
    # independent: the SymPy limit is pi/5; paper prints ~0.63
    assert bound.value == pytest.approx(np.pi / 5, abs=10 * bound.error + 1e-12)
    assert round(bound.value, 2) == 0.63
    assert bound.monotone  # X(omega_x) decreases with alpha: the limit is the supremum
    assert bound.error < 1e-8


def test_leading_order_optimum_starts_nowhere_near_the_paper_answer_and_finds_it():
    # the case III optimiser starts from generic points of the stable region; its result is
    # independent of the paper's printed (-2.7, 0.45): the SymPy closed form is the reference
    three = designs.leading_order_optimum("III")
    ref = s.case_III_optimum()
    assert three.evaluations > 0 and three.eps == 0.0
    assert three.alpha == pytest.approx(float(ref.alpha), rel=1e-6)


def test_design_point_evaluates_the_leading_order():
    d = designs.design_point(alpha=5.0, beta=0.0, omega=np.sqrt(5))
    # independent: the case I closed form V = 1/20 at alpha = 5, omega = sqrt 5
    assert d.V_norm == pytest.approx(1 / 20, rel=1e-12)
    assert d.evaluations == 0 and d.stable


def test_bad_case_raises():
    with pytest.raises(ParameterError, match="case"):
        designs.leading_order_optimum("IV")
    with pytest.raises(ParameterError, match="n"):
        designs.displacement_bound_case_I(1)


# ---------------------------------------------------------------------- exact optimum
def _v(alpha, beta, eps, omega):
    return (
        float(
            periodic_orbit(ChainModel.dimensionless(alpha=alpha, beta=beta, eps=eps, omega=omega)).V
        )
        / eps**2
    )


@pytest.mark.parametrize("case", ["I", "III"])
def test_exact_optimum_is_a_local_maximum_and_moves_order_eps2(case):
    eps = 0.4
    lo = designs.leading_order_optimum(case)
    ex = designs.exact_optimum(case, eps, start=lo)
    # a maximum of the exact V: 1 % steps in each free parameter do not increase it
    for name in ("alpha", "omega") if case == "I" else ("alpha", "beta", "omega"):
        for f in (0.99, 1.01):
            p = dict(alpha=ex.alpha, beta=ex.beta, omega=ex.omega)
            p[name] *= f
            assert _v(p["alpha"], p["beta"], eps, p["omega"]) <= ex.V_norm * (1 + 1e-12)
    # the exact speed is below the leading order (paper: eq. 8 slightly over-estimates), by a
    # relative amount of order eps^2 = 0.16
    assert 0 < 1 - ex.V_norm / lo.V_norm < 0.16
    assert theory.is_stable(alpha=ex.alpha, beta=ex.beta)


def test_small_eps_optimum_close_to_leading_order():
    lo = designs.leading_order_optimum("II")
    ex = designs.exact_optimum("II", 0.1, start=lo)
    # O(eps^2) = 1e-2 relative shifts (measured: beta +0.3 %, omega +0.4 %, V -0.3 %)
    assert ex.beta == pytest.approx(lo.beta, rel=2e-2)
    assert ex.omega == pytest.approx(lo.omega, rel=2e-2)
    assert ex.V_norm == pytest.approx(lo.V_norm, rel=1e-2)


def test_bad_case_and_eps():
    with pytest.raises(ParameterError, match="case"):
        designs.exact_optimum("IV", 0.4)
    with pytest.raises(ParameterError, match="eps"):
        designs.exact_optimum("I", 1.5)


@pytest.mark.parametrize("case", ["I", "II", "III"])
def test_adjoint_gradient_optimum_agrees_with_derivative_free_simplex(case):
    # two independent optimisers of the same exact V: quasi-Newton on the adjoint gradient and
    # Nelder-Mead on values only. V is flat at its maximum, so the simplex (fatol 1e-13) locates
    # the parameters to ~sqrt(1e-13/V'') ~ 1e-6 (measured 2e-8..8e-7) and V itself to ~1e-13.
    grad = designs.exact_optimum(case, 0.4)
    simplex = designs.exact_optimum(case, 0.4, method="nelder-mead")
    assert grad.V_norm == pytest.approx(simplex.V_norm, rel=1e-11)
    for name in ("alpha", "beta", "omega"):
        assert getattr(grad, name) == pytest.approx(getattr(simplex, name), rel=1e-5, abs=1e-6)
    # the gradient method needs far fewer solves (measured 9-17 against 88-162)
    assert grad.evaluations < simplex.evaluations
    with pytest.raises(ParameterError, match="method"):
        designs.exact_optimum(case, 0.4, method="newton")
