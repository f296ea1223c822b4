"""Extreme but valid parameters, and numerical failure: a correct answer or a status, never NaN.

The issue's range: ``alpha`` up to ``1e4``, ``eps`` up to 1, ``omega`` from ``1e-3`` to ``1e3``
(dimensionless: ``l = t_m = b_x = h2 = 1``). Where a value is returned it is cross-checked by a
second method: leading-order theory (eq. 8) at small ``eps``, and an independent stiff
integration (Radau) of the full equations over one period from the orbit's state otherwise.
Failures (eq. 5 violated, a diverging Newton iteration, a failing integrator, an unsettled
transient) must come back as a :class:`~magswim.errors.SolverStatus` or a
:class:`~magswim.errors.NumericalError` carrying one.
"""

from __future__ import annotations

import itertools
import json
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from magswim import (
    ChainModel,
    NumericalError,
    ParameterError,
    SolverStatus,
    TransientNotSettledError,
    march_gait,
    measure_gait,
    periodic_gait,
    simulate,
    theory,
)
from magswim.cli.main import main
from magswim.solvers.periodic import periodic_orbit

ALPHAS = (1.0, 1e4)
OMEGAS = (1e-3, 1.0, 1e3)


# ------------------------------------------------------------------ periodic gait at the corners
@pytest.mark.parametrize(
    ("alpha", "beta", "omega"),
    [(a, b, w) for a, b, w in itertools.product(ALPHAS, (0.0, 0.5), OMEGAS)] + [(0.0, 0.5, 1.0)],
)
def test_small_eps_corners_match_leading_order(alpha, beta, omega):
    eps = 1e-3
    res = measure_gait(
        ChainModel.dimensionless(alpha=alpha, beta=beta, eps=eps, omega=omega), method="periodic"
    )
    assert res.success and math.isfinite(res.X)
    lead = theory.X_norm(omega=omega, alpha=alpha, beta=beta) * eps**2
    # X = X2 eps^2 (1 + (X4/X2) eps^2 + ...): with eps^2 = 1e-6 and |X4/X2| < 10 on this grid
    # (measured < 1), the relative difference from eq. (8) is below 1e-5
    assert res.X == pytest.approx(lead, rel=1e-5)


def _one_period_radau(alpha, beta, eps, omega):
    model = ChainModel.dimensionless(alpha=alpha, beta=beta, eps=eps, omega=omega)
    orb = periodic_orbit(model)
    assert orb.status is SolverStatus.SUCCESS
    assert np.max(np.abs(orb.floquet_multipliers)) < 1
    a0 = orb.shape_at(0.0)
    period = 2 * math.pi / omega
    sol = solve_ivp(
        model.ode, (0.0, period), np.array([0.0, 0.0, *a0]), method="Radau", rtol=1e-12,
        atol=1e-15,
    )  # fmt: skip
    assert sol.success
    return orb, a0, sol.y[:, -1]


CORNERS_FAST = [
    (1e4, 0.0, 0.4, 1e3),
    (1e4, 0.0, 1.0, 1e3),
    (1.0, 0.0, 1.0, 1e3),
    (1e4, 0.0, 1.0, 1),
]
CORNERS_SLOW = [
    c for c in itertools.product(ALPHAS, (0.0,), (0.4, 1.0), OMEGAS) if c not in CORNERS_FAST
]


def _check_corner(alpha, beta, eps, omega):
    orb, a0, q1 = _one_period_radau(alpha, beta, eps, omega)
    # the orbit is a periodic solution of the full equations: the shape returns to itself
    np.testing.assert_allclose(q1[2:], a0, atol=1e-10)
    # Radau at rtol 1e-12 measures X to ~1e-12 relative, except for alpha = 1e4 at omega = 1e-3
    # (|lambda| T ~ 1e7 stiff steps, X ~ 1e-7 << in-cycle excursion), measured 5e-7 there
    rel = 2e-6 if (alpha > 1 and omega < 1) else 1e-9
    assert q1[0] == pytest.approx(float(orb.X), rel=rel)


@pytest.mark.parametrize(("alpha", "beta", "eps", "omega"), CORNERS_FAST)
def test_large_eps_corners_match_direct_integration(alpha, beta, eps, omega):
    _check_corner(alpha, beta, eps, omega)


@pytest.mark.slow
@pytest.mark.parametrize(("alpha", "beta", "eps", "omega"), CORNERS_SLOW)
def test_large_eps_corners_match_direct_integration_slow(alpha, beta, eps, omega):
    _check_corner(alpha, beta, eps, omega)


def test_batched_corners_all_succeed_and_equal_single_points():
    a, e, w = np.meshgrid(ALPHAS, (1e-3, 0.4, 1.0), OMEGAS, indexing="ij")
    res = periodic_gait(ChainModel.dimensionless(alpha=a, beta=0.0, eps=e, omega=w))
    codes = np.asarray(res.extra["point_status"], dtype=object)
    assert all(s is SolverStatus.SUCCESS for s in codes.ravel())
    assert np.all(np.isfinite(res.X))
    for idx in [(0, 0, 0), (1, 2, 2), (1, 1, 0)]:
        single = periodic_gait(
            ChainModel.dimensionless(alpha=a[idx], beta=0.0, eps=e[idx], omega=w[idx])
        )
        # the batch and the single solve run the same adaptive algorithm: agree to ~1e-12
        assert res.X[idx] == pytest.approx(single.X, rel=1e-9)


# ------------------------------------------------------------------ CLI at the extremes
@pytest.mark.parametrize(
    ("alpha", "eps", "omega"),
    [(1e4, 1.0, 1e-3), (1e4, 1.0, 1e3), (1.0, 1.0, 1e-3), (1.0, 1e-3, 1e3)],
)
def test_cli_gait_periodic_at_extremes(alpha, eps, omega, capsys):
    argv = ["gait", "--alpha", str(alpha), "--beta", "0", "--eps", str(eps), "--omega", str(omega)]
    assert main([*argv, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "success" and out["method"] == "periodic"
    assert all(math.isfinite(out[k]) for k in ("X_l", "V_l_per_t_m", "X_norm", "V_norm"))
    ref = periodic_gait(ChainModel.dimensionless(alpha=alpha, beta=0.0, eps=eps, omega=omega))
    # the CLI divides by l = 1 and multiplies by t_m = 1, then prints 10 significant digits
    # (docs/output.md): agreement to the rounding, <= 5e-10 relative
    assert out["X_l"] == pytest.approx(ref.X, rel=6e-10)
    assert out["V_l_per_t_m"] == pytest.approx(omega * ref.X / (2 * math.pi), rel=6e-10)


def test_cli_gait_march_at_large_alpha_matches_periodic(capsys):
    # a stiff point (alpha = 1e4) where marching settles in few periods
    argv = ["gait", "--alpha", "1e4", "--beta", "0", "--eps", "0.4", "--omega", "1"]
    assert main([*argv, "--method", "march", "--json"]) == 0
    march = json.loads(capsys.readouterr().out)
    assert main([*argv, "--json"]) == 0
    per = json.loads(capsys.readouterr().out)
    assert march["status"] == per["status"] == "success"
    # LSODA at rtol 1e-10 from rest; X ~ 5e-5, settled to rtol_X = 1e-8: measured agreement
    # ~1e-6 (the integrator's error on a drift 1e-3 of the in-cycle excursion); allow 1e-5
    assert march["X_l"] == pytest.approx(per["X_l"], rel=1e-5)


# ------------------------------------------------------------------ theory at the extremes
def test_theory_is_finite_and_consistent_over_the_extreme_range():
    w = np.geomspace(1e-3, 1e3, 13)[:, None]
    a = np.array([0.0, 1.0, 1e2, 1e4])[None, :]
    b = 0.5
    X = theory.X_norm(omega=w, alpha=a, beta=b)
    V = theory.V_norm(omega=w, alpha=a, beta=b)
    assert np.all(np.isfinite(X)) and np.all(X > 0)
    # V = omega X/(2 pi) (paper, text before eq. 8), two separately coded closed forms
    np.testing.assert_allclose(V, w * X / (2 * np.pi), rtol=1e-13)
    # omega_x is the positive root of eq. (9): 3 w^4 + (T^2 - 2 D) w^2 - D^2 = 0
    wx = np.asarray(theory.omega_x(alpha=a, beta=b))
    tr, det = -theory.minus_trace(alpha=a, beta=b), theory.determinant(alpha=a, beta=b)
    resid = 3 * wx**4 + (tr**2 - 2 * det) * wx**2 - det**2
    assert np.all(np.abs(resid) <= 1e-12 * (3 * wx**4 + (tr**2 + 2 * det) * wx**2 + det**2))
    # X(omega_x) is the maximum: larger than at nearby frequencies
    xm = np.asarray(theory.X_max_norm(alpha=a, beta=b))
    for f in (0.9, 1.1):
        assert np.all(xm > theory.X_norm(omega=wx * f, alpha=a, beta=b))
    assert np.all(np.isfinite(theory.V_max_norm(alpha=a, beta=b)))


def test_theory_outside_stable_region_raises_or_fills():
    with pytest.raises(ParameterError, match="eq. \\(5\\)"):
        theory.X_norm(omega=1.0, alpha=-10.0, beta=0.0)
    with pytest.raises(ParameterError, match="eq. \\(5\\)"):
        theory.omega_v(alpha=0.0, beta=0.0)  # D = 0: the boundary counts as unstable
    filled = theory.V_norm(omega=1.0, alpha=np.array([-10.0, 5.0]), beta=0.0, where_unstable=np.nan)
    assert math.isnan(filled[0]) and math.isfinite(filled[1])
    # the stability tests themselves are defined everywhere
    assert not theory.is_stable(alpha=-10.0, beta=0.0)
    assert np.all(np.isfinite(theory.eigenvalues(alpha=-1e4, beta=2.0)))


# ------------------------------------------------------------------ failures come with a status
def test_unstable_parameters_status_for_one_point_and_a_batch():
    with pytest.raises(NumericalError, match="unstable") as exc:
        periodic_gait(ChainModel.dimensionless(alpha=-10.0, beta=0.0, eps=0.4, omega=1.0))
    assert exc.value.status is SolverStatus.UNSTABLE_PARAMETERS
    res = periodic_gait(
        ChainModel.dimensionless(alpha=np.array([-10.0, 5.0]), beta=0.0, eps=0.4, omega=1.0)
    )
    st = res.extra["point_status"]
    assert st[0] is SolverStatus.UNSTABLE_PARAMETERS and st[1] is SolverStatus.SUCCESS
    # NaN only where the status says why
    assert math.isnan(res.X[0]) and math.isfinite(res.X[1])


def test_diverging_newton_iteration_is_reported():
    # eps = 1e6: the field is essentially b_y sin(omega t), the straight-state linear guess is
    # useless and Newton leaves the physical orbit
    with pytest.raises(NumericalError) as exc:
        periodic_gait(ChainModel.dimensionless(alpha=1.0, beta=0.0, eps=1e6, omega=1.0))
    assert exc.value.status in (SolverStatus.DIVERGED, SolverStatus.NOT_CONVERGED)
    assert exc.value.status.message in str(exc.value)
    res = periodic_gait(
        ChainModel.dimensionless(
            alpha=np.array([1.0, 1.0]), beta=0.0, eps=np.array([1e6, 0.4]), omega=1.0
        )
    )
    st = res.extra["point_status"]
    assert not st[0].ok and math.isnan(res.X[0])
    assert st[1] is SolverStatus.SUCCESS and math.isfinite(res.X[1])


def test_failing_integrator_is_reported():
    model = ChainModel.dimensionless(alpha=5.0, beta=0.0, eps=0.4, omega=1.0)
    with pytest.raises(NumericalError) as exc:
        simulate(model, 10.0, max_nfev=20)
    assert exc.value.status is SolverStatus.INTEGRATION_FAILED
    traj = simulate(model, 10.0, max_nfev=20, raise_on_failure=False)
    assert traj.status is SolverStatus.INTEGRATION_FAILED and not traj.success
    assert traj.q.size == 0  # no partial NaN states presented as a result


def test_unsettled_transient_is_reported():
    # alpha = 1, omega = 1e3: the slow mode (rate 0.17/t_m) relaxes over ~1e3 periods of 6e-3;
    # 3 periods cannot settle to rtol_X = 1e-8
    with pytest.raises(TransientNotSettledError) as exc:
        march_gait(ChainModel.dimensionless(alpha=1.0, beta=0.0, eps=0.4, omega=1e3), max_periods=3)
    assert exc.value.status is SolverStatus.NOT_SETTLED


def test_runaway_outside_stable_region_is_reported_by_march():
    with pytest.raises(NumericalError) as exc:
        march_gait(
            ChainModel.dimensionless(alpha=-10.0, beta=0.0, eps=0.4, omega=1.0),
            max_nfev_per_period=5000,
        )
    # the joint angle passes marching.JOINT_ANGLE_LIMIT before the evaluation bound
    assert exc.value.status is SolverStatus.DIVERGED


# ------------------------------------------------------------------ sweeps at the extremes
def test_sweep_at_extremes_has_no_silent_nan():
    from magswim.sweeps import sweep

    ds = sweep(
        alpha=[-10.0, 1.0, 1e4], beta=0.0, eps=[1e-3, 1.0], omega=[1e-3, 1e3], n_workers=1,
        progress=False,
    )  # fmt: skip
    status = ds["status"].values
    X = ds["X"].values
    # NaN exactly where the status says why; the unstable alpha = -10 row is flagged
    assert np.array_equal(np.isnan(X), status != 0)
    assert np.all(ds["status"].sel(alpha=-10.0).values != 0)
    assert np.all(ds["status"].sel(alpha=[1.0, 1e4]).values == 0)
    # a stable corner equals the direct periodic solve
    pt = dict(alpha=1e4, beta=0.0, eps=1.0, omega=1e-3, drag_ratio=2.0)
    single = periodic_gait(ChainModel.dimensionless(alpha=1e4, beta=0.0, eps=1.0, omega=1e-3))
    assert float(ds["X"].sel(pt)) == pytest.approx(single.X, rel=1e-9)
