"""The SymPy derivation (magswim.theory.symbolic) against the numeric core and the paper's print.

Where a test compares with the paper, the printed formula is transcribed here (and only here) as
the independent reference; exact SymPy equality is required (no tolerance) unless stated.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import printed_formulas as printed
from magswim.model import equations as eq
from magswim.theory import symbolic as s

a, b, w = s.alpha, s.beta, s.omega


def _num_R_F(q, B, alpha, beta):
    lengths = np.ones(2)
    mags = np.array([beta, 1.0])
    R = eq.resistance_matrix(q, lengths, 0.75, 1.5)
    F = eq.generalized_forces(q, B, mags, np.array([-alpha / 16 * q[3]]))
    return R, F


def test_symbolic_equations_equal_numeric_core_at_random_states():
    # two independent constructions of R(q) and F(q, B); equal to rounding (1e-12 abs, entries O(1))
    rng = np.random.default_rng(1)
    eqs = s.rft_equations()
    fR = sp.lambdify((s.theta, s.phi, s.alpha, s.beta), eqs.R)
    fF = sp.lambdify((s.theta, s.phi, s.B_x, s.B_y, s.alpha, s.beta), eqs.F)
    for _ in range(5):
        th, ph, bx, by, al, be = rng.uniform(-2, 2, 6)
        q = np.array([rng.normal(), rng.normal(), th, ph])
        R, F = _num_R_F(q, np.array([bx, by]), al, be)
        np.testing.assert_allclose(np.array(fR(th, ph, al, be), float), R, atol=1e-12)
        np.testing.assert_allclose(
            np.array(fF(th, ph, bx, by, al, be), float).ravel(), F, atol=1e-12
        )


def test_expansion_matches_exact_velocities_to_fifth_order():
    # sum_{n<=4} eps^n f_n must differ from the exact qdot(eps Q, eps S) by O(eps^5): halving eps
    # divides the remainder by ~32 (accept 25..40: the eps^6 term perturbs it by ~eps)
    f = s.expanded_vector_field(4)
    Q = (0.7, -0.4, 0.9)  # Theta, Phi, S
    al, be = 3.0, 0.3
    subs = {s.Theta: Q[0], s.Phi: Q[1], s.S: Q[2], s.alpha: al, s.beta: be}
    fn = [np.array(fi.subs(subs), float).ravel() for fi in f]
    rem = []
    for e in (0.02, 0.01):
        q = np.array([0.0, 0.0, e * Q[0], e * Q[1]])
        R, F = _num_R_F(q, np.array([1.0, e * Q[2]]), al, be)
        exact = np.linalg.solve(R, F)
        series = sum(e ** (n + 1) * fn[n] for n in range(4))
        rem.append(np.max(np.abs(exact - series)))
    assert 25 < rem[0] / rem[1] < 40


def test_eq4_matrix_and_forcing_equal_print():
    A, bb = s.linear_system()
    printed_A = sp.Matrix([[-5 * b + 3, a / 2 + 3], [8 * b - 8, -a - 8]])
    printed_b = sp.Matrix([5 * b - 3, -8 * b + 8])
    assert sp.simplify(A - printed_A) == sp.zeros(2, 2)
    assert sp.simplify(bb - printed_b) == sp.zeros(2, 1)


def test_first_and_second_order_structure():
    # text before eq. (6): x_1' = 0; the angles have no second-order forcing (so x_3' = 0)
    assert s.first_order_translation()[0] == 0
    assert s.second_order_angles() == sp.zeros(2, 1)
    f3 = s.expanded_vector_field(3)[2]
    assert sp.expand(f3[0]) == 0  # x_3' = 0 identically


def test_eq5_stability_conditions_equal_print():
    c1, c2 = s.stability_conditions()
    assert sp.expand(c1 - (a + 5 * b + 5)) == 0
    assert sp.expand(c2 - (a + 16 * b + a * b)) == 0


def test_eigenvalues_are_those_of_A():
    A, _ = s.linear_system()
    lam = s.eigenvalues()
    vals = {a: 2.0, b: 0.3}
    got = sorted(complex(sp.N(x.subs(vals))).real for x in lam)
    ref = sorted(np.linalg.eigvals(np.array(A.subs(vals), float)).real)
    np.testing.assert_allclose(got, ref, rtol=1e-12)


def test_eq6_equals_print():
    Th, Ph, S = s.Theta, s.Phi, s.S
    printed = sp.Rational(1, 2) * (
        -(b + 1) * Th**2
        - (a / 4 + 3) * Ph**2
        + (b - 4) * Th * Ph
        + ((b + 1) * Th + (-b + 3) * Ph) * S
    )
    assert sp.expand(s.x2_rate() - printed) == 0


def test_first_order_steady_state_solves_eq4():
    A, bb = s.linear_system()
    av, cv = s.first_order_steady_state()
    assert (w * av - A * cv).applyfunc(sp.simplify) == sp.zeros(2, 1)
    assert (-w * cv - A * av - bb).applyfunc(sp.simplify) == sp.zeros(2, 1)


def test_eq7_only_mean_and_second_harmonic():
    ss = s.x2_steady_state()
    assert ss.remainder == 0
    assert ss.amplitude_squared.has(w)


def test_eq8_speed_and_psi_equal_print():
    num, psi = s.speed_parts()
    printed_num = w**2 * printed.numerator(a, b)
    printed_psi = printed.psi(w, a, b)
    assert sp.expand(num - printed_num) == 0
    assert sp.expand(psi - printed_psi) == 0
    assert sp.expand(s.psi_trace_det() - psi) == 0
    X = s.displacement()
    assert sp.simplify(X - printed.x_norm(w, a, b, sp.pi)) == 0


def test_bad_order_raises():
    from magswim.errors import ParameterError

    with pytest.raises(ParameterError, match="order"):
        s.expanded_vector_field(0)
