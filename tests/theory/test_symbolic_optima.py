"""The closed-form optima of the SymPy derivation (``symbolic_optima``) against the print."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import printed_formulas as printed
from magswim.theory import symbolic as s

a, b, w = s.alpha, s.beta, s.omega


def test_eq9_and_eq10_equal_print():
    c, d = printed.eq9_coefficients(a, b)
    assert sp.expand(s.omega_x_condition() - (3 * w**4 + c * w**2 - d)) == 0
    assert sp.expand(s.omega_v_condition() - (w**4 - d)) == 0
    # eq. (10): omega_v = sqrt(alpha + 16 beta + alpha beta)
    assert sp.expand(s.omega_v_squared() - (a + 16 * b + a * b)) == 0


def test_speed_at_omega_v_closed_form():
    expected = (1 - b) * (a + 16 * b + a * b) / (a + 5 * b + 5) ** 2
    assert sp.simplify(s.speed_at_omega_v() - expected) == 0


def test_omega_x_for_alpha_5_is_not_the_printed_0523():
    # Paper: omega_x = 0.523 for alpha = 5, beta = 0. The printed eq. (9) itself gives 0.5246
    # (numpy root of the printed biquadratic, an independent evaluation); docs/paper-errata.md.
    roots = np.roots([3, 0, 90, 0, -25])
    printed_eq9_root = max(r.real for r in roots if abs(r.imag) < 1e-12)
    derived = float(sp.sqrt(s.omega_x_squared()).subs({a: 5, b: 0}).evalf())
    assert derived == pytest.approx(printed_eq9_root, rel=1e-12)
    assert round(derived, 3) == 0.525 and round(derived, 3) != 0.523


def test_case_I_and_II_closed_forms_equal_paper():
    one = s.case_I_optimum()
    assert (one.alpha, one.beta) == (5, 0)
    assert sp.simplify(one.omega_v - sp.sqrt(5)) == 0
    assert one.V == sp.Rational(1, 20)  # paper: 0.05
    two = s.case_II_optimum()
    assert (two.alpha, two.beta) == (0, sp.Rational(1, 3))
    assert sp.simplify(two.omega_v - 4 / sp.sqrt(3)) == 0
    assert two.V == sp.Rational(2, 25)  # paper: 0.08
    # "an increase of 60%": V_II/V_I = 1.6 exactly
    assert two.V / one.V == sp.Rational(8, 5)


def test_case_III_closed_form_reproduces_printed_values():
    a_of_b, poly = s.case_III_stationarity()
    assert sp.expand(poly - (5 * b**3 - 17 * b**2 + 31 * b - 11)) == 0
    assert sp.simplify(a_of_b - (5 * b**2 - 22 * b + 5) / (b + 1)) == 0
    o = s.case_III_optimum()
    # printed: alpha ~ -2.7, beta ~ 0.45, omega_v ~ 1.82, V ~ 0.0873 (to the printed digits)
    assert round(float(o.alpha), 1) == -2.7
    assert round(float(o.beta), 2) == 0.45
    assert round(float(o.omega_v), 2) == 1.82
    assert round(float(o.V), 4) == 0.0873
    # "a significant (9%) increase in swimming speed compared to case II"
    assert round(100 * (float(o.V) / 0.08 - 1)) == 9


def test_displacement_bound_is_pi_over_5():
    # paper: X(omega_x) ~ 0.63 l eps^2 as alpha -> 0 (beta = 0)
    bound = s.displacement_bound_case_I()
    assert sp.simplify(bound - sp.pi / 5) == 0
    assert round(float(bound), 2) == 0.63
