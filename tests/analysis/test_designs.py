"""Optimal designs (SciPy) against the SymPy closed forms and the paper."""

from __future__ import annotations

import numpy as np
import pytest

from magswim.analysis import designs, theory
from magswim.analysis import symbolic as s
from magswim.errors import ParameterError

# The optimum of a smooth function is flat: an optimiser tolerance of 1e-10 on the objective
# gives the location to ~sqrt(1e-16/curvature) ~ 1e-7 relative; values agree to ~1e-12.
LOC = 1e-6
VAL = 1e-10


@pytest.mark.parametrize(
    "case, closed",
    [("I", s.case_I_optimum), ("II", s.case_II_optimum), ("III", s.case_III_optimum)],
)
def test_numerical_optimum_equals_symbolic_closed_form(case, closed):
    num = designs.optimal_design(case)
    ref = closed()
    assert num.alpha == pytest.approx(float(ref.alpha), rel=LOC, abs=LOC)
    assert num.beta == pytest.approx(float(ref.beta), rel=LOC, abs=LOC)
    assert num.omega_v == pytest.approx(float(ref.omega_v), rel=LOC)
    assert num.V_norm == pytest.approx(float(ref.V), rel=VAL)
    assert num.stable
    assert num.X_norm == pytest.approx(float(theory.X_norm(num.omega_v, num.alpha, num.beta)))


def test_optimal_designs_reproduce_paper_to_printed_precision():
    one, two, three = (designs.optimal_design(c) for c in ("I", "II", "III"))
    # case I: alpha = 5, omega_v = sqrt 5, V = 0.05 (printed to 2 decimals)
    assert round(one.alpha, 4) == 5.0 and round(one.omega_v, 4) == round(np.sqrt(5), 4)
    assert round(one.V_norm, 2) == 0.05
    # case II: beta = 1/3, omega_v = 4/sqrt 3, V = 0.08
    assert round(two.beta, 5) == round(1 / 3, 5) and round(two.omega_v, 4) == round(4 / 3**0.5, 4)
    assert round(two.V_norm, 2) == 0.08
    # case III: alpha ~ -2.7, beta ~ 0.45, omega_v ~ 1.82, V ~ 0.0873; destabilizing spring
    assert round(three.alpha, 1) == -2.7 and round(three.beta, 2) == 0.45
    assert round(three.omega_v, 2) == 1.82 and round(three.V_norm, 4) == 0.0873
    assert three.alpha < 0 and theory.is_stable(three.alpha, three.beta)
    # "60% increase" (II vs I) and "9% increase" (III vs II)
    assert round(100 * (two.V_norm / one.V_norm - 1)) == 60
    assert round(100 * (three.V_norm / two.V_norm - 1)) == 9


def test_case_III_is_the_maximum_over_a_grid_of_the_stable_region():
    best = designs.optimal_design("III")
    a, b = np.meshgrid(np.linspace(-6, 30, 721), np.linspace(-0.99, 0.99, 397))
    v = theory.V_max_norm(a, b, where_unstable=-np.inf)
    assert best.V_norm >= v.max() - 1e-12


def test_displacement_bound_case_I():
    bound = designs.displacement_bound_case_I()
    # independent: the SymPy limit is pi/5; paper prints ~0.63
    assert bound.value == pytest.approx(np.pi / 5, abs=10 * bound.error + 1e-12)
    assert round(bound.value, 2) == 0.63
    assert bound.monotone  # X(omega_x) decreases with alpha: the limit is the supremum
    assert bound.error < 1e-8


def test_table_one_row_reproduces_paper():
    row = designs.table_one_row()
    # printed 0.31, 0.15 and 0.29/t_m (two significant digits)
    assert round(row.X_star_norm, 2) == 0.31
    assert round(row.V_star_norm, 2) == 0.15
    assert round(row.f_v_t_m, 2) == 0.29
    # independent closed forms: X* = pi/10; V*/(L f_v) = pi V_III/omega_v
    ref = s.case_III_optimum()
    assert row.X_star_norm == pytest.approx(np.pi / 10, rel=1e-9)
    assert row.V_star_norm == pytest.approx(np.pi * float(ref.V) / float(ref.omega_v), rel=1e-6)


def test_bad_case_raises():
    with pytest.raises(ParameterError, match="case"):
        designs.optimal_design("IV")
    with pytest.raises(ParameterError, match="n"):
        designs.displacement_bound_case_I(1)
