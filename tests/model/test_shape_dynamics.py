"""magswim.model.shape_dynamics: the closed-form two-link evaluator against the generic core."""

from __future__ import annotations

import numpy as np

from magswim.model.chain import ChainModel
from magswim.model.shape_dynamics import (
    GenericShapeDynamics,
    TwoLinkShapeDynamics,
    shape_dynamics,
    straight_state_eigenvalues,
)
from magswim.theory import linear_matrix
from two_link_points import random_two_link


def test_fast_two_link_matches_generic_core():
    rng = np.random.default_rng(1)
    p = 6
    params = random_two_link(rng, p)
    fast, generic = TwoLinkShapeDynamics(**params), GenericShapeDynamics(params=params)
    s = rng.uniform(0, 2 * np.pi, (p, 9))
    a = rng.uniform(-2, 2, (p, 9, 2))
    for u, v in zip(fast.evaluate(s, a), generic.evaluate(s, a), strict=True):
        # the same linear algebra in two arrangements: agreement to rounding (1e-12 absolute on
        # O(1) rates)
        np.testing.assert_allclose(u, v, rtol=0, atol=1e-12)


def test_straight_state_jacobian_is_eq4():
    # independent: the first-order matrix A of eq. (4), printed in the paper and derived by
    # SymPy in magswim.theory; forward differences with step 1e-7 give ~1e-6 absolute accuracy
    alpha, beta = np.array([5.0, -2.7, 0.0]), np.array([0.0, 0.45, 1 / 3])
    dyn = shape_dynamics(ChainModel.dimensionless(alpha=alpha, beta=beta, eps=0.4, omega=1.0))
    eigs, jac = straight_state_eigenvalues(dyn)
    np.testing.assert_allclose(jac, linear_matrix(alpha=alpha, beta=beta), atol=1e-5)
    assert eigs.shape == (3, 2)


# ---------------------------------------------------------------- Fourier-series fields
def test_fourier_waveform_closed_form_agrees_with_generic_core_and_paper_field():
    from magswim.model.shape_dynamics import GenericShapeDynamics, shape_dynamics
    from magswim.parameters.field import FourierField

    field = FourierField(1.0, 1.3, by_sin=[0.3, 0.1], by_cos=[0.0, 0.05], bx_cos=[0.0, 0.08])
    model = ChainModel.dimensionless(alpha=4.0, beta=0.3, field=field)
    fast = shape_dynamics(model)
    generic = GenericShapeDynamics(model)
    rng = np.random.default_rng(3)
    s = rng.uniform(0, 2 * np.pi, (1, 9))
    a = rng.normal(0, 0.5, (1, 9, 2))
    # two independent derivations of the same velocities (closed form vs the generic core)
    for u, v in zip(fast.evaluate(s, a), generic.evaluate(s, a), strict=True):
        np.testing.assert_allclose(u, v, rtol=1e-11, atol=1e-13)
    # the paper's field written as a one-harmonic series is the default closed form exactly
    paper = ChainModel.dimensionless(alpha=4.0, beta=0.3, eps=0.4, omega=1.3)
    as_series = ChainModel.dimensionless(
        alpha=4.0, beta=0.3, field=FourierField(1.0, 1.3, by_sin=[0.4])
    )
    for u, v in zip(
        shape_dynamics(paper).evaluate(s, a), shape_dynamics(as_series).evaluate(s, a), strict=True
    ):
        np.testing.assert_allclose(u, v, rtol=1e-14, atol=1e-15)


def test_analytic_jacobian_matches_complex_step():
    """The closed-form df/da (rates(jacobian=True), used by the Newton solver) against
    complex-step differentiation of the rates (exact to rounding, an independent derivative)."""
    from magswim.parameters.field import FourierField

    rng = np.random.default_rng(2)
    p = 5
    params = random_two_link(rng, p)
    waveform = ChainModel.dimensionless(
        alpha=4.0, beta=0.3, field=FourierField(1.0, 1.3, by_sin=[0.3, 0.1], bx_cos=[0.0, 0.08])
    )
    for dyn in (TwoLinkShapeDynamics(**params), shape_dynamics(waveform)):
        s = rng.uniform(0, 2 * np.pi, (dyn.size, 7))
        a = rng.uniform(-2, 2, (dyn.size, 7, 2))
        f, jac, xd, yd = dyn.rates(s, a, jacobian=True)[:4]
        for u, v in zip((f, xd, yd), dyn.evaluate(s, a), strict=True):
            np.testing.assert_array_equal(u, v)
        h = 1e-30
        for j in range(2):
            z = a.astype(complex)
            z[..., j] += 1j * h
            cs = dyn.evaluate(s, z)[0].imag / h
            # two exact derivatives of the same function: rounding of O(10) entries
            np.testing.assert_allclose(jac[..., j], cs, rtol=1e-12, atol=1e-12)


def _random_two_link(rng: np.random.Generator, p: int) -> TwoLinkShapeDynamics:
    return TwoLinkShapeDynamics(**random_two_link(rng, p))


def test_complex_step_and_closed_form_schur_derivatives_agree(monkeypatch):
    """Small batches take dS/dphi by a complex step, large ones in closed form: two exact
    derivatives of the same Schur complement, equal to rounding; the rates themselves do not
    depend on the path (the real parts of the complex step are the real computation)."""
    from magswim.model import two_link_geometry as sd

    rng = np.random.default_rng(5)
    dyn = _random_two_link(rng, 5)
    s = rng.uniform(0, 2 * np.pi, (5, 7))
    a = rng.uniform(-2, 2, (5, 7, 2))
    assert a[..., 0].size <= sd.COMPLEX_STEP_MAX_NODES  # this batch takes the complex step
    g_cs = sd.geometry(dyn._constants(), a, derivative=True)
    f_cs, j_cs, x_cs, y_cs = dyn.rates(s, a, jacobian=True)[:4]
    monkeypatch.setattr(sd, "COMPLEX_STEP_MAX_NODES", 0)
    closed = _random_two_link(np.random.default_rng(5), 5)  # fresh caches
    g_cf = sd.geometry(closed._constants(), a, derivative=True)
    f_cf, j_cf, x_cf, y_cf = closed.rates(s, a, jacobian=True)[:4]
    for u, v in zip(g_cs[:11], g_cf[:11], strict=True):
        np.testing.assert_allclose(u, v, rtol=1e-14, atol=1e-14)
    for u, v in zip(g_cs[11:], g_cf[11:], strict=True):
        # entries O(1-10): rounding of two formulas of ~20 terms
        np.testing.assert_allclose(u, v, rtol=1e-12, atol=1e-12)
    for u, v in zip((f_cs, x_cs, y_cs), (f_cf, x_cf, y_cf), strict=True):
        np.testing.assert_allclose(u, v, rtol=1e-14, atol=1e-14)
    np.testing.assert_allclose(j_cs, j_cf, rtol=1e-12, atol=1e-12)


def test_closed_form_straight_state_matches_the_rates():
    """TwoLinkShapeDynamics.straight_state (closed form at a = 0) against the general rates and
    their Jacobian evaluated at a = 0 in the fields (b_x, 0) and (0, 1), one point and a batch."""
    from magswim.model.shape_dynamics import straight_state_jacobian

    rng = np.random.default_rng(8)
    for p in (1, 6):
        dyn = _random_two_link(rng, p)
        jac, g = dyn.straight_state()
        ref = dyn.rates(None, np.zeros((p, 1, 2)), field=(np.zeros((p, 1)), np.ones((p, 1))))
        # the same terms summed in another order: rounding
        np.testing.assert_allclose(jac, straight_state_jacobian(dyn), rtol=1e-13, atol=1e-14)
        np.testing.assert_allclose(g, ref[0][:, 0], rtol=1e-13, atol=1e-14)
