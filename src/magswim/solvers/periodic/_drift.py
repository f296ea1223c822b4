"""Displacement per cycle, its error estimate and the Floquet multipliers of solved orbits.

For :func:`~magswim.solvers.periodic.orbit.periodic_orbit`: the drift ``X`` of each accepted
orbit (a line integral of the closed-form gain, or the mean of ``xdot``), a second solve where
the drift is a small difference, the statuses ``INACCURATE``, ``NON_FINITE`` and
``UNSTABLE_ORBIT``, and the multipliers by Hill's method or a Magnus integration.
"""

from __future__ import annotations

import numpy as np

from magswim.errors import SolverStatus
from magswim.model.shape_contract import ShapeDynamics
from magswim.solvers.periodic._floquet import hill_multipliers, magnus_multipliers
from magswim.solvers.periodic._levels import Work, subset
from magswim.solvers.periodic._newton import newton, newton_matrix, operator_for
from magswim.solvers.periodic._spectral import Grid, grid_for

#: Stated accuracy of ``X``: a point whose error estimate exceeds
#: ``max(X_RTOL |X|, X_ATOL eps^2 l)`` gets ``SolverStatus.INACCURATE`` (``docs/reliability.md``).
X_RTOL = 1e-6
X_ATOL = 1e-14

#: Cancellation ratio ``|X|/(T mean|integrand|)`` below which the error of ``X`` is estimated by
#: a second solve on another set of nodes (the rounding noise of the orbit differs between the
#: two; elsewhere it is far below ``X_RTOL``).
CHECK_RATIO = 1e-3


def _drift(sub: ShapeDynamics, grid: Grid, a: np.ndarray, a_ref: np.ndarray, period: np.ndarray):  # noqa: ANN202
    """Displacements ``X, Y`` per cycle of orbits ``a`` (P, M, n), the scale ``T mean|integrand|``
    of the mean that gives ``X`` (for the cancellation test), the rounding error of ``X`` (machine
    epsilon times the sizes of the terms that cancel) and the Jacobian at the nodes.

    With a closed-form gain (``gain_form``): ``X = oint (G_x(a) - G_x(a_ref)) . da`` with the
    spectral derivative (see :meth:`~magswim.model.shape_contract.ShapeDynamics.
    lab_velocity_gain`): no O(eps) oscillation to cancel. Otherwise ``X = T mean_j xdot_j``
    (trapezoid rule, spectrally exact). On a half-wave symmetric grid the integrand is the same
    on both halves (``xdot`` is mirror-invariant), so the mean over the half period is the mean
    over the period, and ``Y = 0`` exactly (``ydot`` changes sign).
    """
    s = grid.s[None, :] if a.shape[0] == 1 else np.broadcast_to(grid.s, (a.shape[0], grid.m))
    if sub.gain_form:
        r = sub.rates(s, a, jacobian=True, velocities=False, gains="x" if grid.symmetric else True)
        jac, gain_x = r.jacobian, r.gain_x
        adot = sub.omega[:, None, None] * (grid.diff @ (a - a_ref[:, None, :]))
        if grid.symmetric:  # G(a_ref) = 0 and Y = 0: X alone, component by component
            ad = [adot[..., c] for c in range(adot.shape[-1])]
            xd = gain_x[0] * ad[0]
            size = np.abs(gain_x[0]) * np.abs(ad[0])
            for gc, adc in zip(gain_x[1:], ad[1:], strict=True):
                xd = xd + gc * adc
                size = size + np.abs(gc) * np.abs(adc)
            mean = np.add.reduce  # np.mean's sum, without its Python wrapper; / M below
            X = period * (mean(xd, 1) / grid.m)
            rounding = period * (mean(size, 1) / grid.m)
            scale = period * (mean(np.abs(xd), 1) / grid.m)
            return X, np.zeros_like(X), scale, np.finfo(float).eps * rounding, jac
        # G(a_ref) is not 0 off the mirror symmetry of the straight state: subtracted
        gx0, gy0 = sub.lab_velocity_gain(np.asarray(a_ref)[:, None, :])
        gx = np.stack(gain_x, axis=-1) - gx0
        gy = np.stack(r.gain_y, axis=-1) - gy0
        xd = np.sum(gx * adot, axis=-1)
        yd = np.sum(gy * adot, axis=-1)
        rounding = period * np.mean(np.sum(np.abs(gx) * np.abs(adot), axis=-1), axis=1)
    else:
        _, jac, xd, yd = sub.rates(s, a, jacobian=True)[:4]
        rounding = period * np.mean(np.abs(xd), axis=1)
    X = period * np.mean(xd, axis=1)
    Y = np.zeros_like(X) if grid.symmetric else period * np.mean(yd, axis=1)
    scale = period * np.mean(np.abs(xd), axis=1)
    return X, Y, scale, np.finfo(float).eps * rounding, jac


def hill_harmonics(k: int) -> int:
    """Harmonics of the Hill matrix for an orbit resolved with ``k``: ``max(8, k/2)``.

    The central Floquet exponents are eigenvalues of the Galerkin truncation of Hill's operator;
    their error is of second order in the truncated part of the eigenvector, whose harmonics
    decay like the orbit's. At ``k/2`` those are about ``sqrt(tail_tol) ~ 1e-6`` of the largest
    (the orbit's spectrum decays geometrically and reaches ``tail_tol`` at ``k``), so the
    exponents are accurate to about ``tail_tol``: measured ``<= 1e-11`` relative in the
    multipliers on the test suite's cases (``tests/solvers/test_floquet.py``), at an eighth of
    the cost of the eigenvalues of the full matrix."""
    return max(min(8, k), k // 2)


def _second_solve(  # noqa: PLR0913
    sub: ShapeDynamics,
    work: Work,
    k: int,
    grid: Grid,
    a: np.ndarray,
    ref: np.ndarray,
    Xp: np.ndarray,  # noqa: N803
    period: np.ndarray,
    check_pts: np.ndarray,
    newton_tol: float,
    max_iter: int,
) -> np.ndarray:
    """``|X - X'|`` of the points ``check_pts`` of level ``k`` (on ``grid``), ``X'`` solved
    again with 4 more harmonics
    (``inf`` where that solve fails): the error estimate of a drift that is a small
    difference."""
    sub2 = sub.subset(check_pts)
    grid2 = grid_for(k + 4, work.symmetric)
    ref2 = ref[check_pts]
    a2, st2, _, _, nf2 = newton(
        sub2,
        grid.resample(a[check_pts], ref2, grid2),
        max_iter=max_iter,
        tol=newton_tol,
        grid=grid2,
        a_ref=ref2,
    )
    work.nfev += nf2
    X2 = _drift(sub2, grid2, a2, ref2, period[check_pts])[0]  # noqa: N806
    return np.where(st2 == SolverStatus.SUCCESS, np.abs(X2 - Xp[check_pts]), np.inf)


def _multipliers(  # noqa: PLR0913
    sub: ShapeDynamics,
    work: Work,
    grid: Grid,
    a: np.ndarray,
    ref: np.ndarray,
    jac: np.ndarray,
    floquet: str,
    floquet_steps: int | None,
) -> np.ndarray:
    """Floquet multipliers (P, n) of the orbits ``a`` on ``grid`` with node Jacobians ``jac``:
    Hill's method on ``hill_harmonics(K)`` harmonics, or a Magnus integration."""
    n = work.n
    if floquet == "hill":
        gh = grid_for(hill_harmonics(grid.k), work.symmetric)
        jh = jac
        if gh.symmetric and gh.k < grid.k and grid.m % gh.m == 0:
            # the coarse nodes are every (m/m_h)-th node: J there is known exactly
            jh = jac[:, :: grid.m // gh.m]
        elif gh.k < grid.k:
            ah = grid.resample(a, ref, gh)
            sh = np.broadcast_to(gh.s, (a.shape[0], gh.m))
            jh = sub.rates(sh, ah, jacobian=True).jacobian
            work.nfev += a.shape[0] * gh.m * (n + 1)
        big = newton_matrix(operator_for(gh.k, gh.symmetric, n), sub.omega, jh)
        return hill_multipliers(big, sub.omega, gh)
    full = 2 * grid.k + 1
    steps = floquet_steps if floquet_steps is not None else max(4 * full, 64)
    return magnus_multipliers(jac, sub.omega, grid, steps)


def drift_and_stability(  # noqa: ANN202
    dyn: ShapeDynamics,
    work: Work,
    floquet: str,
    floquet_steps: int | None,
    newton_tol: float,
    max_iter: int,
):
    """Displacements per cycle, Fourier coefficients and Floquet multipliers of the accepted
    orbits (grouped by their number of harmonics); marks unstable, non-finite and inaccurate
    orbits. Where the drift is a small difference (``|X| < CHECK_RATIO T mean|integrand|``,
    e.g. ``omega -> 0`` or ``omega -> infinity``) the orbit is solved again with 4 more
    harmonics and ``|X - X'|`` is the error estimate; above ``max(X_RTOL |X|, X_ATOL eps^2 l)``
    the point is ``INACCURATE``."""
    P, n = work.P, work.n
    period = 2 * np.pi / dyn.omega
    X = np.full(P, np.nan)
    Y = np.full(P, np.nan)
    coeffs = np.zeros((P, work.k_max + 1, n), dtype=complex)
    mult = np.full((P, n), np.nan + 0j)
    lscale = dyn.length_scale()
    by_level: dict[int, list[int]] = {}
    for i in work.nodes:
        by_level.setdefault(int(work.n_harmonics[i]), []).append(i)
    for k, pts in by_level.items():
        pts_a = np.array(sorted(pts))
        grid = grid_for(k, work.symmetric)
        if pts_a.size == 1:
            a = work.nodes[int(pts_a[0])][None]
        else:
            a = np.stack([work.nodes[int(i)] for i in pts_a])
        ref = work.a_ref[pts_a]
        sub = subset(dyn, pts_a)
        Xp, Yp, scale, rounding, jac = _drift(sub, grid, a, ref, period[pts_a])
        X[pts_a], Y[pts_a] = Xp, Yp
        work.nfev += pts_a.size * grid.m * (n + 1)
        finite_err = bool(np.isfinite(rounding).all())
        err = rounding.copy() if finite_err else np.nan_to_num(rounding, nan=np.inf)
        check_pts = np.flatnonzero(np.abs(Xp) < CHECK_RATIO * scale)
        if check_pts.size:
            d = _second_solve(
                sub, work, k, grid, a, ref, Xp, period[pts_a], check_pts, newton_tol, max_iter
            )
            err[check_pts] = np.maximum(err[check_pts], d)
        work.X_error[pts_a] = err
        inaccurate = ~(err <= np.maximum(X_RTOL * np.abs(Xp), X_ATOL * lscale[pts_a]))
        if pts_a.size == 1:
            coeffs[pts_a, : grid.k + 1] = work.coefs[int(pts_a[0])]
        else:
            coeffs[pts_a, : grid.k + 1] = np.stack([work.coefs[int(i)] for i in pts_a])
        mu = _multipliers(sub, work, grid, a, ref, jac, floquet, floquet_steps)
        mult[pts_a] = mu
        finite = np.all(np.isfinite(mu), axis=-1) & np.isfinite(X[pts_a])
        work.status[pts_a[finite & inaccurate]] = SolverStatus.INACCURATE
        work.status[pts_a[~finite]] = SolverStatus.NON_FINITE
        work.status[pts_a[finite & (np.abs(mu[:, 0]) >= 1.0)]] = SolverStatus.UNSTABLE_ORBIT
    failed = np.array([not s.ok for s in work.status], dtype=bool)
    X[failed] = np.nan
    Y[failed] = np.nan
    return X, Y, period, coeffs, mult
