"""Batched Newton iteration on the collocation equations, and continuation in ``eps``.

The orbit is represented by its values at the ``M`` nodes ``s_j`` of a
:class:`~magswim.solvers.periodic._spectral.Grid` (the whole period, or the half period for the
half-wave symmetric orbits of the paper's field). The collocation equations
``omega (D (a - a_ref))_j - f(s_j/omega, a_j) = 0`` are solved by Newton's method with the
Jacobian ``omega I (x) D - [df/da(s_j, a_j)]`` (unknowns ordered component by component: the
``n x n`` blocks of ``omega D`` are diagonal and the node Jacobians sit on their diagonals): one
dense ``Mn x Mn`` system per parameter point, solved batched by LAPACK (``numpy.linalg.solve``),
in blocks of ``BLOCK`` points.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from magswim.errors import SolverStatus
from magswim.model.shape_contract import ShapeDynamics
from magswim.solvers.periodic._spectral import Grid, grid_for

#: Angles beyond this [rad] mean the Newton iteration left the physical orbit: ``DIVERGED``.
DIVERGENCE_BOUND = 50.0

#: Newton's quadratic regime: a step below this fraction of the orbit's amplitude leaves an error
#: of about ``step^3/previous_step^2`` (``e_{k+1} ~ C e_k^2`` with ``C ~ step/previous^2``).
QUADRATIC = 1e-9

#: Parameter points per block of the batched linear algebra.
BLOCK = 1024


def _ref(P: int, n: int, a_ref: np.ndarray | None) -> np.ndarray:
    return np.zeros((P, n)) if a_ref is None else np.asarray(a_ref, dtype=float).reshape(P, n)


def linear_guess(
    dyn: ShapeDynamics,
    m: int | Grid,
    a0_jac: np.ndarray,
    a_ref: np.ndarray | None = None,
    *,
    g_unit: np.ndarray | None = None,
) -> np.ndarray:
    """First-order (linear-response) orbit about the straight state ``a_ref`` (P, n; zeros by
    default): ``a_k = g_k/(i k omega - A)`` harmonic by harmonic, with ``A`` the Jacobian of the
    straight state and ``g(t) = f(t, a_ref)``. ``m`` is a :class:`Grid` or an odd number of
    nodes over the period. ``g_unit`` (P, n): the rates at ``a_ref`` in the unit field ``(0,
    1)`` when already known (two-link, paper's field)."""
    grid = m if isinstance(m, Grid) else grid_for((m - 1) // 2, False)
    P, n = dyn.size, dyn.n
    ref = _ref(P, n, a_ref)
    if dyn.paper_field:
        return _linear_guess_paper_field(dyn, grid, a0_jac, ref, g_unit)
    full = grid_for(grid.k, False)  # the forcing's harmonics over the whole period
    mf = full.m
    s = np.broadcast_to(full.s, (P, mf))
    g = dyn.rates(s, np.broadcast_to(ref[:, None, :], (P, mf, n)).copy(), velocities=False).rates
    gh = np.fft.rfft(g, axis=1)  # (P, K+1, n)
    kk = np.arange(gh.shape[1])
    lhs = 1j * kk[None, :, None, None] * dyn.omega[:, None, None, None] * np.eye(n) - a0_jac[
        :, None
    ].astype(complex)
    try:
        ah = np.linalg.solve(lhs, gh[..., None])[..., 0]
    except np.linalg.LinAlgError:
        return np.broadcast_to(ref[:, None, :], (P, grid.m, n)).copy()
    ah[~np.isfinite(ah)] = 0.0
    if grid.symmetric:  # the odd harmonics only (the forcing has no others)
        return grid.nodes_from(ah / mf, ref)
    return ref[:, None, :] + np.fft.irfft(ah, n=mf, axis=1)


def _linear_guess_paper_field(
    dyn: ShapeDynamics,
    grid: Grid,
    a0_jac: np.ndarray,
    ref: np.ndarray,
    g_unit: np.ndarray | None = None,
) -> np.ndarray:
    """:func:`linear_guess` in the paper's field, in closed form: the rates are linear in the
    field and vanish at the straight state in ``(b_x, 0)``, so ``f(t, a_ref) = b_x eps sin(s) g``
    with ``g = f(a_ref)`` in the unit field ``(0, 1)``, and the periodic response of ``da/dt = A a
    + b_x eps sin(s) g`` is ``b_x eps Im(c e^{is})``, ``(i omega - A) c = g``."""
    P, n = ref.shape
    g = g_unit
    if g is None:
        unit = (np.zeros((P, 1)), np.ones((P, 1)))
        g = dyn.rates(None, ref[:, None, :], velocities=False, field=unit).rates[:, 0]
    if P == 1 and n == 2:  # one point: Cramer's rule on Python complex numbers
        (j00, j01), (j10, j11) = a0_jac[0].tolist()
        g0, g1 = g[0].tolist()
        iw = 1j * float(dyn.omega[0])
        m00, m11 = iw - j00, iw - j11
        det = m00 * m11 - j01 * j10
        c0 = (m11 * g0 + j01 * g1) / det if det != 0 else 0j
        c1 = (m00 * g1 + j10 * g0) / det if det != 0 else 0j
        c = np.array([[c0, c1]])
    else:
        lhs = 1j * dyn.omega[:, None, None] * np.eye(n) - a0_jac
        try:
            c = np.linalg.solve(lhs, g[..., None].astype(complex))[..., 0]
        except np.linalg.LinAlgError:
            return np.broadcast_to(ref[:, None, :], (P, grid.m, n)).copy()
    c[~np.isfinite(c)] = 0.0
    amp = (dyn.b_x * dyn.eps)[:, None, None]
    sn, cs = grid.sin_s[None, :, None], grid.cos_s[None, :, None]
    return ref[:, None, :] + amp * (c.real[:, None, :] * sn + c.imag[:, None, :] * cs)


class _Operator:
    """The pieces of the Newton matrix that do not depend on the point: ``I (x) D``, and where
    the node Jacobians go in it (the diagonal of block ``(c, e)`` starts at flat position
    ``c M N + e M`` and has stride ``N + 1``, ``N = Mn``: a basic slice, no fancy indexing)."""

    def __init__(self, grid: Grid, n: int) -> None:
        m = grid.m
        self.m, self.n = m, n
        self.d = grid.diff
        self.dn = np.kron(np.eye(n), self.d)  # component-major: index c*m + j
        N = n * m
        self.starts = [(c, e, c * m * N + e * m) for c in range(n) for e in range(n)]


@lru_cache(maxsize=64)
def operator_for(k: int, symmetric: bool, n: int) -> _Operator:
    """The cached :class:`_Operator` of :func:`grid_for(k, symmetric) <grid_for>`."""
    return _Operator(grid_for(k, symmetric), n)


def newton_matrix(op: _Operator, omega: np.ndarray, jac: np.ndarray) -> np.ndarray:
    """``omega I (x) D - [J_j]`` (P, Mn, Mn) from the node Jacobians ``jac`` (P, M, n, n)."""
    P = jac.shape[0]
    N = op.n * op.m
    big = np.multiply(omega[:, None, None], op.dn)
    flat = big.reshape(P, N * N)
    for c, e, start in op.starts:
        flat[:, start : start + (op.m - 1) * (N + 1) + 1 : N + 1] -= jac[:, :, c, e]
    return big


def _in_blocks(  # noqa: ANN202
    dyn: ShapeDynamics,
    a: np.ndarray,
    max_iter: int,
    tol: float,
    grid: Grid,
    ref: np.ndarray,
):
    """:func:`newton` on blocks of :data:`BLOCK` points, results concatenated."""
    P = a.shape[0]
    parts = [
        newton(
            dyn.subset(np.arange(i, min(i + BLOCK, P))),
            a[i : i + BLOCK],
            max_iter=max_iter,
            tol=tol,
            grid=grid,
            a_ref=ref[i : i + BLOCK],
        )  # fmt: skip
        for i in range(0, P, BLOCK)
    ]
    return (
        np.concatenate([q[0] for q in parts]),
        np.concatenate([q[1] for q in parts]),
        np.concatenate([q[2] for q in parts]),
        np.concatenate([q[3] for q in parts]),
        sum(q[4] for q in parts),
    )


def _small(step: np.ndarray, prev: np.ndarray, size: np.ndarray, tol: float) -> np.ndarray:
    """Newton's stopping test (see :func:`newton`) on the step, the previous step and the
    orbit's amplitude ``size``."""
    amp = np.maximum(size, 1e-3)
    st1 = np.minimum(step, 1.0)
    left = st1 * (st1 / np.maximum(prev, 1e-300)) ** 2
    return (step <= tol * amp) | ((step <= QUADRATIC * amp) & (left <= tol * amp))


def _solve_each(big: np.ndarray, rhs: np.ndarray, bad: np.ndarray) -> np.ndarray:
    """``big^-1 rhs`` batched; where LAPACK fails on the batch, point by point, marking the
    singular points in ``bad`` (their step is zero)."""
    try:
        return np.linalg.solve(big, rhs)
    except np.linalg.LinAlgError:
        delta = np.zeros_like(rhs)
        for i in range(big.shape[0]):
            try:
                delta[i] = np.linalg.solve(big[i], rhs[i])
            except np.linalg.LinAlgError:
                bad[i] = True
        return delta


def newton(
    dyn: ShapeDynamics,
    a: np.ndarray,
    *,
    max_iter: int,
    tol: float,
    grid: Grid | None = None,
    a_ref: np.ndarray | None = None,
):  # noqa: ANN201
    """Batched Newton iteration on the collocation equations. Returns node values, a status
    array (SUCCESS / NOT_CONVERGED / DIVERGED / NON_FINITE), iterations, residual, nfev.

    ``grid`` defaults to the full-period grid of ``a.shape[1]`` (odd) nodes; ``a_ref`` (P, n) is
    the straight state the symmetric orbit is antisymmetric about (zeros by default)."""
    P, m, n = a.shape
    grid = grid_for((m - 1) // 2, False) if grid is None else grid
    ref = _ref(P, n, a_ref)
    if P > BLOCK:  # blocks keep the Newton matrices in cache (and memory bounded)
        return _in_blocks(dyn, a, max_iter, tol, grid, ref)
    op = operator_for(grid.k, grid.symmetric, n)
    if P == 1:
        return _newton_one(dyn, a, max_iter, tol, grid, op, ref)
    a = a.copy()
    status = np.full(P, SolverStatus.NOT_CONVERGED, dtype=object)
    if P == 0:
        return a, status, np.zeros(0, dtype=int), np.zeros(0), 0
    iters = np.zeros(P, dtype=int)
    resid = np.full(P, np.inf)
    active = np.arange(P)
    nfev = 0
    sub, aa, rr = dyn, a, ref
    s = np.broadcast_to(grid.s, (P, m))
    prev = np.full(P, np.inf)  # the previous step (none yet)
    for it in range(1, max_iter + 1):
        f, jac = sub.rates(s, aa, jacobian=True, velocities=False)[:2]
        nfev += active.size * m * (n + 1)
        om = sub.omega
        r = om[:, None, None] * (op.d @ (aa - rr[:, None, :])) - f
        rs = np.abs(r).max(axis=(1, 2))
        resid[active] = rs
        big = newton_matrix(op, om, jac)
        rhs = r.transpose(0, 2, 1).reshape(-1, n * m, 1)
        # NaN or inf anywhere makes the sums non-finite
        bad = ~(np.isfinite(rs) & np.isfinite(jac.reshape(jac.shape[0], -1).sum(axis=1)))
        if bad.any():
            big[bad] = np.eye(n * m)
            rhs[bad] = 0.0
        delta = _solve_each(big, rhs, bad).reshape(-1, n, m).transpose(0, 2, 1)
        step = np.max(np.abs(delta), axis=(1, 2))
        scale = np.where(step > 1.0, 1.0 / np.maximum(step, 1e-300), 1.0)  # trust region 1 rad
        aa = aa - scale[:, None, None] * delta
        a[active] = aa
        iters[active] = it
        size = np.max(np.abs(aa), axis=(1, 2))
        nonfinite = bad | ~np.isfinite(size)
        diverged = ~nonfinite & (size > DIVERGENCE_BOUND)
        # converged: the step is below tol, or in the quadratic regime (step <= QUADRATIC times
        # the amplitude) the error left after it, ~ step^3/previous^2, is (one step saved)
        converged = ~nonfinite & ~diverged & _small(step, prev, size, tol) & (scale == 1)
        done = nonfinite | diverged | converged
        if np.any(done):
            status[active[nonfinite]] = SolverStatus.NON_FINITE
            status[active[diverged]] = SolverStatus.DIVERGED
            status[active[converged]] = SolverStatus.SUCCESS
            keep = np.flatnonzero(~done)
            if keep.size == 0:
                break
            active = active[keep]
            sub, aa, rr, s = dyn.subset(active), aa[keep], rr[keep], s[keep]
            step, scale = step[keep], scale[keep]
        prev = np.where(scale == 1, step, np.inf)
    return a, status, iters, resid, nfev


def _newton_one(  # noqa: ANN202
    dyn: ShapeDynamics,
    a: np.ndarray,
    max_iter: int,
    tol: float,
    grid: Grid,
    op: _Operator,
    ref: np.ndarray,
):
    """:func:`newton` for one point (``P = 1``): the same iteration, step for step, with its
    bookkeeping (step sizes, the tests for convergence, divergence and non-finite values) on
    Python floats instead of length-1 arrays, which cost a NumPy call each."""
    _, m, n = a.shape
    a = a.copy()
    rr = ref[:, None, :]
    s = grid.s[None, :]
    om = dyn.omega
    om3 = om[:, None, None]
    status = SolverStatus.NOT_CONVERGED
    resid = math.inf
    prev = math.inf  # the previous step (none yet)
    nfev = 0
    it = 0
    while it < max_iter:
        it += 1
        f, jac = dyn.rates(s, a, jacobian=True, velocities=False)[:2]
        nfev += m * (n + 1)
        r = om3 * (op.d @ (a - rr)) - f
        resid = float(np.abs(r).max())
        big = newton_matrix(op, om, jac)
        rhs = r.transpose(0, 2, 1).reshape(1, n * m, 1)
        # NaN or inf anywhere makes the sum non-finite
        bad = not (math.isfinite(resid) and math.isfinite(float(jac.sum())))
        if bad:
            big[0] = np.eye(n * m)
            rhs[:] = 0.0
        try:
            delta = np.linalg.solve(big, rhs)
        except np.linalg.LinAlgError:
            delta = np.zeros_like(rhs)
            bad = True
        delta = delta.reshape(1, n, m).transpose(0, 2, 1)
        step = float(np.abs(delta).max())
        if step > 1.0:  # trust region 1 rad
            scale = 1.0 / max(step, 1e-300)
            a = a - scale * delta
        else:
            scale = 1.0
            a = a - delta
        size = float(np.abs(a).max())
        nonfinite = bad or not math.isfinite(size)
        diverged = not nonfinite and size > DIVERGENCE_BOUND
        # converged: as in newton()
        amp = max(size, 1e-3)
        st1 = min(step, 1.0)
        left = st1 * (st1 / max(prev, 1e-300)) ** 2
        small = (step <= tol * amp) or ((step <= QUADRATIC * amp) and (left <= tol * amp))
        if nonfinite:
            status = SolverStatus.NON_FINITE
            break
        if diverged:
            status = SolverStatus.DIVERGED
            break
        if small and scale == 1.0:
            status = SolverStatus.SUCCESS
            break
        prev = step if scale == 1.0 else math.inf
    out = np.empty(1, dtype=object)
    out[0] = status
    return a, out, np.array([it]), np.array([resid]), nfev


def continuation(
    dyn: ShapeDynamics,
    m: int | Grid,
    a0_jac: np.ndarray,
    max_iter: int,
    tol: float,
    a_ref: np.ndarray | None = None,
):  # noqa: ANN201
    """Newton by continuation in ``eps`` (``eps/4, eps/2, 3 eps/4, eps``) for failed points."""
    grid = m if isinstance(m, Grid) else grid_for((m - 1) // 2, False)
    ref = _ref(dyn.size, dyn.n, a_ref)[:, None, :]
    eps_full = dyn.eps
    a = None
    nfev = 0
    prev = 1.0
    for frac in (0.25, 0.5, 0.75, 1.0):
        d = dyn.with_eps(eps_full * frac)
        a0 = linear_guess(d, grid, a0_jac, a_ref) if a is None else ref + (a - ref) * (frac / prev)
        a, st, it, rs, nf = newton(d, a0, max_iter=max_iter, tol=tol, grid=grid, a_ref=a_ref)
        nfev += nf
        prev = frac
        a = np.where((st == SolverStatus.SUCCESS)[:, None, None], a, a0)
    return a, st, it, rs, nfev
