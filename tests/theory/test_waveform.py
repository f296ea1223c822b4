"""The leading-order quadratic form of a waveform: its SymPy derivation, the NumPy form, and the
exact solver at small amplitude."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from magswim import ChainModel, FourierField, periodic_orbit, theory
from magswim.errors import ParameterError
from magswim.theory import symbolic
from magswim.theory import waveform as wf


@pytest.fixture(scope="module")
def form():
    return wf.derive_quadratic_form()


def test_derivation_is_diagonal_and_ignores_bx(form):
    # per harmonic: exactly (c^2 + s^2) g(nu); a b_x oscillation enters neither the first-order
    # shape rates nor the second-order x rate
    assert form.remainder == 0
    assert all(e == 0 for e in form.first_order_bx)
    assert form.second_order_bx == 0
    # the first-order system is eq. (4) as the independent derivation of theory.symbolic has it
    A, b = symbolic.linear_system()
    assert sp.simplify(form.linear_matrix - A) == sp.zeros(2, 2)
    assert sp.simplify(form.forcing - b) == sp.zeros(2, 1)


def test_weight_is_eq8_at_the_harmonic_frequency(form):
    nu = sp.Symbol("nu", positive=True)
    g = sp.lambdify([nu, symbolic.alpha, symbolic.beta], form.weight)
    rng = np.random.default_rng(3)
    for _ in range(20):
        a, b = rng.uniform(0, 20), rng.uniform(0.0, 0.9)  # inside eq. (5)
        w = rng.uniform(0.05, 20.0)
        # rational expressions evaluated two ways: agree to rounding
        np.testing.assert_allclose(g(w, a, b), theory.V_norm(alpha=a, beta=b, omega=w), rtol=1e-12)
    weights = wf.harmonic_weights(alpha=5.0, beta=0.0, omega=1.3, harmonics=4)
    np.testing.assert_allclose(weights, [g(1.3 * n, 5.0, 0.0) for n in range(1, 5)], rtol=1e-12)


def _relative_errors(with_bx: bool) -> list[float]:
    c = np.array([0.3, -0.5, 0.2])
    s = np.array([0.8, 0.4, -0.3])
    xc, xs = np.array([0.5, 0.2, 0.0]), np.array([0.0, -0.4, 0.3])
    k = 1.0 if with_bx else 0.0
    w = 1.1
    errors = []
    for eps in (0.02, 0.01):
        field = FourierField(1.0, w, by_cos=eps * c, by_sin=eps * s, bx_cos=k * eps * xc,
                             bx_sin=k * eps * xs)  # fmt: skip
        v = float(periodic_orbit(ChainModel.dimensionless(alpha=5.0, beta=0.2, field=field)).V)
        v_lo = wf.leading_order_speed(alpha=5.0, beta=0.2, omega=w, by_cos=eps * c,
                                      by_sin=eps * s)  # fmt: skip
        errors.append(abs(v / v_lo - 1))
    return errors


def test_exact_speed_at_small_amplitude_is_the_quadratic_form():
    # a three-harmonic waveform of b_y: the cross terms between harmonics must vanish at leading
    # order. With b_x constant the next order is O(eps^4) (the equations are odd under
    # y, theta, phi, b_y -> -y, -theta, -phi, -b_y), so the relative error of V/eps^2 falls
    # like eps^2: 4x smaller when eps halves (3 to 5 allows the O(eps^4) remainder).
    errors = _relative_errors(with_bx=False)
    assert errors[1] < 1e-4
    assert 3.0 < errors[0] / errors[1] < 5.0


def test_bx_oscillation_enters_one_order_later():
    # an oscillating b_x does not enter at O(eps^2) but at O(eps^3) (no symmetry forbids a mean
    # of U Theta W): the relative error then falls like eps, 2x when eps halves
    errors = _relative_errors(with_bx=True)
    assert errors[1] < 2e-3
    assert 1.7 < errors[0] / errors[1] < 2.3


def test_single_sinusoid_is_eq8():
    v = wf.leading_order_speed(alpha=-2.7, beta=0.45, omega=1.8, by_cos=[0.0], by_sin=[1.0])
    assert v == pytest.approx(theory.V_norm(alpha=-2.7, beta=0.45, omega=1.8), rel=1e-14)
    # the phase of a harmonic does not matter (time-shift invariance)
    v2 = wf.leading_order_speed(alpha=-2.7, beta=0.45, omega=1.8, by_cos=[0.6], by_sin=[0.8])
    assert v2 == pytest.approx(v, rel=1e-14)


def test_bad_input():
    with pytest.raises(ParameterError, match="harmonics"):
        wf.harmonic_weights(alpha=5.0, beta=0.0, omega=1.0, harmonics=0)
    with pytest.raises(ParameterError, match="alpha"):
        wf.harmonic_weights(alpha=-10.0, beta=0.0, omega=1.0, harmonics=2)
