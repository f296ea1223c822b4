"""Property-based tests (Hypothesis) of the physics of the two-link swimmer.

Each property is a symmetry or an exact statement of the model (see docs/model.md), checked on
random parameter points: ``X(eps) = X(-eps)``; rotating the field and the initial state rotates
the trajectory; ``beta = 1`` and ``alpha = beta = 0`` give no drift; the force and torque
balances of eq. (1) vanish; the periodic solver agrees with time-marching from rest.

Examples are few (each needs an ODE solve) and derandomized, so CI runs the same points every
time; ``database=None`` keeps Hypothesis from writing an example database into the tree.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from magswim import (
    ChainModel,
    CustomField,
    OscillatingField,
    SolverStatus,
    Swimmer,
    march_gait,
    periodic_gait,
    simulate,
    theory,
)


def _settings(n: int):
    return settings(
        max_examples=n,
        deadline=None,
        derandomize=True,
        database=None,
        suppress_health_check=[HealthCheck.too_slow],
    )


# Stable, moderate parameters (dimensionless: l = t_m = b_x = h2 = 1), where both solvers are
# accurate and cheap; eq. (5) is imposed with assume().
alphas = st.floats(0.5, 20.0)
betas = st.floats(-0.5, 0.9)
epss = st.floats(0.05, 0.7)
omegas = st.floats(-1.0, 1.0).map(lambda e: 10.0**e)  # log-uniform in [0.1, 10]


def _two_link(alpha: float, beta: float) -> Swimmer:
    return Swimmer.from_dimensionless(alpha, beta)


@_settings(15)
@given(alpha=alphas, beta=betas, eps=epss, omega=omegas)
def test_X_is_even_in_eps(alpha, beta, eps, omega):
    """B with -eps equals B with +eps shifted by half a period (phase pi): same drift X."""
    assume(theory.is_stable(alpha=alpha, beta=beta))
    sw = _two_link(alpha, beta)
    plus = periodic_gait(ChainModel(sw, OscillatingField(1.0, eps, omega)))
    # phase = pi takes the generic N-link code path, an independent evaluation of eq. (3)
    minus = periodic_gait(ChainModel(sw, OscillatingField(1.0, eps, omega, phase=math.pi)))
    # -eps written directly as a user-defined field
    field = CustomField(
        lambda t: np.stack([np.ones_like(t), -eps * np.sin(omega * t)], axis=-1),
        period=2 * math.pi / omega,
    )
    custom = periodic_gait(ChainModel(sw, field))
    # both solves are spectrally converged (tail 1e-12, X to ~1e-12 relative): 1e-9 leaves
    # room for the conditioning of Newton's solve; |X| >= 1e-4 here, so no absolute floor
    assert minus.X == pytest.approx(plus.X, rel=1e-9)
    assert custom.X == pytest.approx(plus.X, rel=1e-9)
    assert abs(plus.X) > 0


@_settings(8)
@given(
    alpha=alphas,
    beta=betas,
    eps=epss,
    omega=st.floats(-0.3, 1.0).map(lambda e: 10.0**e),  # >= 0.5: short periods, cheap
    angle=st.floats(-math.pi, math.pi),
    q0=st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1)),
)
def test_rotating_the_problem_rotates_the_solution(alpha, beta, eps, omega, angle, q0):
    sw = _two_link(alpha, beta)
    q0 = np.array(q0)
    c, s = math.cos(angle), math.sin(angle)
    rot = np.array([[c, -s], [s, c]])
    q0_rot = np.concatenate([rot @ q0[:2], [q0[2] + angle, q0[3]]])
    t_end = 2 * math.pi / omega
    opts = dict(n_eval=21, method="DOP853", rtol=1e-11, atol=1e-13)
    ref = simulate(ChainModel(sw, OscillatingField(1.0, eps, omega)), t_end, q0, **opts)
    turned = simulate(
        ChainModel(sw, OscillatingField(1.0, eps, omega, rotation=angle)), t_end, q0_rot, **opts
    )
    # the two integrations take different steps; each is accurate to ~1e-10 over one period
    # (rtol 1e-11 on O(1) states), so 1e-8 is a safe bound on their difference
    np.testing.assert_allclose(turned.q[:, :2], ref.q[:, :2] @ rot.T, atol=1e-8)
    np.testing.assert_allclose(turned.q[:, 2], ref.q[:, 2] + angle, atol=1e-8)
    np.testing.assert_allclose(turned.q[:, 3], ref.q[:, 3], atol=1e-8)


@_settings(15)
@given(alpha=st.floats(0.0, 50.0), eps=epss, omega=omegas)
def test_equal_magnetizations_do_not_swim(alpha, eps, omega):
    """beta = 1 (h1 = h2): front-back symmetric, no drift at any eps (paper, eq. 8 and beyond)."""
    res = periodic_gait(ChainModel.dimensionless(alpha=alpha, beta=1.0, eps=eps, omega=omega))
    assert res.success
    # a moving swimmer at these eps, omega has |X| > 1e-5; the periodic solver's X is the mean of
    # O(eps) velocities at 1e-16 round-off, so an exact zero shows as |X| < 1e-13
    assert abs(res.X) < 1e-13
    # control: the same point with beta = 0.5 moves
    moving = periodic_gait(ChainModel.dimensionless(alpha=alpha, beta=0.5, eps=eps, omega=omega))
    assert abs(moving.X) > 1e-5


@_settings(6)
@given(eps=epss, omega=st.floats(-0.5, 0.5).map(lambda e: 10.0**e))
def test_free_joint_unmagnetized_rear_link_does_not_swim(eps, omega):
    """alpha = beta = 0: the rear link is dragged passively through a free joint; no drift."""
    model = ChainModel.dimensionless(alpha=0.0, beta=0.0, eps=eps, omega=omega)
    # D = 0: on the boundary of eq. (5), the periodic solver refuses (status, not NaN silently)
    res = periodic_gait(model, raise_on_failure=False)
    assert res.status is SolverStatus.UNSTABLE_PARAMETERS and math.isnan(res.X)
    # time-marching still settles: integration error on X is ~1e-11 at rtol 1e-10 (moving
    # swimmers here have |X| > 1e-3), as in tests/gait/test_marching.py
    assert abs(march_gait(model).X) < 1e-9


@_settings(30)
@given(
    alpha=st.floats(-20.0, 50.0),
    beta=st.floats(-2.0, 2.0),
    eps=st.floats(0.0, 1.0),
    omega=st.floats(1e-3, 1e3),
    drag_ratio=st.floats(0.5, 4.0),
    t=st.floats(0.0, 100.0),
    q=st.tuples(*[st.floats(-10.0, 10.0)] * 4),
)
def test_balance_residuals_vanish(alpha, beta, eps, omega, drag_ratio, t, q):
    model = ChainModel.dimensionless(
        alpha=alpha, beta=beta, eps=eps, omega=omega, drag_ratio=drag_ratio
    )
    q = np.array(q)
    qdot = model.rhs(t, q)
    res = model.balance_residuals(t, q, qdot)
    # torques are at most ~|h| |B| + |k phi| <= 2 + 3*10; round-off of a 4x4 SPD solve is
    # ~1e-15 relative to that scale
    scale = 1.0 + abs(beta) + abs(alpha) / 16 * abs(q[3])
    assert np.max(np.abs(res)) < 1e-12 * scale
    # not vacuous: a perturbed velocity violates the balances
    assert np.max(np.abs(model.balance_residuals(t, q, qdot + 1e-3))) > 1e-6


# five tight marches (DOP853 at rtol 1e-12 to X settled to 1e-11): about 100 s at load 10, in
# `make test-slow`; the same comparison (periodic_gait against march_gait at the same
# tolerances) runs fast in
# tests/gait/test_periodic_gait.py::test_physical_fig1_swimmer_matches_march, and the periodic
# X against a direct DOP853 integration on seven cases in
# tests/solvers/test_periodic.py::test_orbit_is_periodic_solution_and_X_matches_integration
@pytest.mark.slow
@_settings(5)
@given(
    alpha=st.floats(1.0, 20.0),
    beta=st.floats(0.0, 0.8),
    eps=st.floats(0.1, 0.6),
    omega=st.floats(-0.5, 0.5).map(lambda e: 10.0**e),
)
def test_periodic_solver_agrees_with_time_marching(alpha, beta, eps, omega):
    model = ChainModel.dimensionless(alpha=alpha, beta=beta, eps=eps, omega=omega)
    per = periodic_gait(model)
    ref = march_gait(model, rtol_X=1e-11, method="DOP853", rtol=1e-12, atol=1e-14)
    # marching's error: settling to 1e-11 plus DOP853 at rtol 1e-12 over the transient (the
    # same bound as tests/solvers/test_periodic.py); the periodic X is exact to ~1e-12
    assert per.X == pytest.approx(ref.X, rel=1e-9)
