"""Periodic steady state of the forced shape dynamics, found directly (no transient marching).

The velocities of eq. (3) do not depend on the position ``(x, y)``: the *shape* coordinates
``a = (theta, phi_1, ..., phi_{N-1})`` obey a closed, ``T``-periodically forced ODE
``da/dt = f(t, a)`` (``T = 2 pi/omega``), and ``x`` is slaved to it. So the swimmer's periodic
steady state is the ``T``-periodic orbit ``a*(t)`` of that ODE, and the displacement per cycle is
the integral of ``xdot(t, a*(t))`` over one period; ``V = X/T = omega X/(2 pi)``.

Method: harmonic balance by Fourier collocation, solved with Newton's method
-------------------------------------------------------------------------------
The orbit is represented by its values at ``M = 2K + 1`` equispaced phases ``s_j = 2 pi j/M``
(``K`` harmonics). The collocation equations are

    omega (D a)_j - f(s_j/omega, a_j) = 0,   j = 0..M-1,

with ``D`` the exact spectral differentiation matrix of trigonometric interpolation. Newton's
method solves them with the Jacobian ``omega D (x) I - blockdiag(df/da(s_j, a_j))`` (one dense
``Mn x Mn`` system per parameter point, solved batched by LAPACK through ``numpy.linalg.solve``).
Harmonic balance is implicit in time, so its cost does not grow with stiffness (``alpha`` up to
``1e4``, ``omega`` down to ``1e-3`` gives ``|lambda| T ~ 1e7``, hopeless for explicit shooting),
it needs no ODE integrator, and the whole batch advances in lock step with array operations --
the reasons it was chosen over shooting (see ``docs/performance.md`` for the measurements).
The drift ``X = T mean_j xdot(s_j, a_j)`` is the trapezoid rule on a periodic analytic
integrand: spectrally exact. For the two-link swimmer the Jacobian ``df/da`` is the closed-form
derivative (:meth:`~magswim.model.two_link.TwoLinkShapeDynamics.rates`);
Newton stops when its step is below ``newton_tol`` or, in the quadratic regime, when the error
left after the step (``~ step^3/previous^2``) is.

Half-wave symmetry: in the paper's field ``B = b_x (1, eps sin omega t)`` the shift by half a
period is the mirror image ``y -> -y`` of the field, so the orbit about the straight state is
antisymmetric, ``a(t + T/2) - a_ref = -(a(t) - a_ref)``: only odd harmonics. It is then solved
on ``M = K`` nodes of the half period (:class:`~magswim.solvers.periodic._spectral.Grid`): half
the unknowns, an eighth of the LU cost, and ``Y = 0`` exactly. Waveform fields and N-link chains
use the whole period (``symmetry=False`` forces it).

Adaptivity: after Newton converges at ``K`` harmonics, the spectrum of the orbit is inspected;
when the two highest harmonics are not below ``tail_tol`` times the largest one, the point is
re-solved with more harmonics (``HARMONIC_LEVELS``), warm-started from the interpolated orbit: from
the first level, at the level where the tail extrapolated geometrically from the coarse spectrum
falls below ``tail_tol`` (``_predict_level``), then one level at a time. The ``K`` finally used
is reported per point (``n_harmonics``). A batch of at most ``SMALL_BATCH`` points starts at
``SMALL_START`` harmonics (its cost is call overhead, not size).

Stability: before solving, the straight aligned state (``a = 0`` in the constant field) is
linearised; an eigenvalue with ``Re >= 0`` means the parameters violate the stability conditions
of eq. (5) and the point gets ``SolverStatus.UNSTABLE_PARAMETERS`` (no orbit is computed). After
solving, the Floquet multipliers of the orbit decide whether the orbit itself is stable
(``UNSTABLE_ORBIT`` when ``max |mu| >= 1``). By default they come from Hill's method: the
exponents are eigenvalues of (minus) the harmonic-balance Newton matrix, taken in the strip of
the physical ones, ``mu = exp(lambda T)`` (on ``hill_harmonics(K)`` harmonics); ``floquet=
"magnus"`` integrates the monodromy matrix of the variational equation with a 4th-order Magnus
scheme instead (exact for frozen coefficients and so stable for stiff problems). The tests check
the two against each other and against Liouville's formula.

Layout: the solver sees the model through the shape-dynamics contract alone
(:class:`~magswim.model.shape_contract.ShapeDynamics`, chosen by
:func:`magswim.model.shape_dynamics.shape_dynamics`); here are the spectral tools
(``_spectral``), the batched Newton iteration and its continuation (``_newton``), the Floquet
multipliers (``_floquet``), the result (:mod:`~magswim.solvers.periodic.result`) and this driver.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass, field

import numpy as np

from magswim import _validation as check
from magswim.errors import ParameterError, SolverStatus
from magswim.model.chain import ChainModel
from magswim.model.shape_contract import ShapeDynamics
from magswim.model.shape_dynamics import (
    linearly_stable,
    shape_dynamics,
    straight_state_eigenvalues,
)
from magswim.solvers.periodic._floquet import hill_multipliers, magnus_multipliers
from magswim.solvers.periodic._newton import continuation as eps_continuation
from magswim.solvers.periodic._newton import linear_guess, newton, newton_matrix, operator_for
from magswim.solvers.periodic._spectral import Grid, grid_for
from magswim.solvers.periodic.result import PeriodicOrbit

#: Numbers of harmonics ``K`` tried by the adaptive solver (``M = 2K + 1`` nodes, or ``M = K``
#: nodes of the half period for the half-wave symmetric orbits of the paper's field).
HARMONIC_LEVELS = (8, 12, 16, 24, 32, 48, 64)

#: Floquet methods: ``"hill"`` (eigenvalues of the harmonic-balance Newton matrix) and
#: ``"magnus"`` (monodromy matrix by a 4th-order Magnus integration of the variational equation).
FLOQUET_METHODS = ("hill", "magnus")

#: Stated accuracy of ``X``: a point whose error estimate exceeds
#: ``max(X_RTOL |X|, X_ATOL eps^2 l)`` gets ``SolverStatus.INACCURATE`` (``docs/reliability.md``).
X_RTOL = 1e-6
X_ATOL = 1e-14

#: Cancellation ratio ``|X|/(T mean|integrand|)`` below which the error of ``X`` is estimated by
#: a second solve on another set of nodes (the rounding noise of the orbit differs between the
#: two; elsewhere it is far below ``X_RTOL``).
CHECK_RATIO = 1e-3

#: A batch of at most ``SMALL_BATCH`` points starts the adaptive solve at ``SMALL_START``
#: harmonics: for so few points an iteration costs its Python and NumPy call overhead, whatever
#: its size, and the analytic orbits of the paper's range mostly need 12-24 harmonics, so
#: starting at 16 saves the iterations of a coarser level (measured in
#: ``benchmarks/bench_one_point.py``).
SMALL_BATCH = 4
SMALL_START = 16

#: Batches of at least this many points run their LAPACK calls with one BLAS thread: the
#: matrices are small (``Mn <= 100``), so OpenBLAS's threads only add synchronisation, which
#: costs ~30 % of the Fig. 3 grid's CPU time on a loaded 2-core machine (measured).
BLAS_SINGLE_THREAD_FROM = 64

#: Safety factor of the predicted number of harmonics: a point that is not resolved at the first
#: level jumps to the first level whose tail, extrapolated geometrically from the coarse
#: spectrum, is below ``PREDICT_SAFETY * tail_tol`` (then checked there as usual).
PREDICT_SAFETY = 0.1


@dataclass
class _Work:
    """Per-point arrays filled in by the steps of :func:`periodic_orbit` (flat, ``P`` points)."""

    P: int
    n: int
    k_max: int
    symmetric: bool = False
    status: np.ndarray = field(init=False)
    n_harmonics: np.ndarray = field(init=False)
    tail: np.ndarray = field(init=False)
    iterations: np.ndarray = field(init=False)
    residual: np.ndarray = field(init=False)
    nodes: dict[int, np.ndarray] = field(default_factory=dict)
    coefs: dict[int, np.ndarray] = field(default_factory=dict)
    nfev: int = 0
    a_ref: np.ndarray = field(init=False)
    X_error: np.ndarray = field(init=False)
    #: rates of the straight state in the unit field ``(0, 1)`` (P, n), when known
    g_unit: np.ndarray | None = None

    def __post_init__(self) -> None:
        self.status = np.full(self.P, SolverStatus.NOT_CONVERGED, dtype=object)
        self.n_harmonics = np.zeros(self.P, dtype=int)
        self.tail = np.full(self.P, np.nan)
        self.iterations = np.zeros(self.P, dtype=int)
        self.residual = np.full(self.P, np.nan)
        self.a_ref = np.zeros((self.P, self.n))
        self.X_error = np.full(self.P, np.nan)


def _levels(n_harmonics: int | None, max_harmonics: int) -> tuple[int, ...]:
    if n_harmonics is not None:
        return (check.integer("n_harmonics", n_harmonics, minimum=1),)
    max_harmonics = check.integer("max_harmonics", max_harmonics, minimum=HARMONIC_LEVELS[0])
    return tuple(k for k in HARMONIC_LEVELS if k <= max_harmonics)


_blas_controller = None


def _single_blas_thread(points: int) -> contextlib.AbstractContextManager:
    """A context limiting BLAS to one thread for a batch of ``points`` points (see
    :data:`BLAS_SINGLE_THREAD_FROM`); a no-op for small batches or without ``threadpoolctl``."""
    global _blas_controller
    if points < BLAS_SINGLE_THREAD_FROM:
        return contextlib.nullcontext()
    if _blas_controller is None:
        try:
            from threadpoolctl import ThreadpoolController
        except ImportError:  # pragma: no cover - a declared dependency
            return contextlib.nullcontext()
        _blas_controller = ThreadpoolController()
    return _blas_controller.limit(limits=1, user_api="blas")


def _subset(dyn, idx: np.ndarray):  # noqa: ANN001, ANN202
    """``dyn.subset(idx)``, or ``dyn`` itself when ``idx`` is all its points in order (keeps its
    cached parameter combinations)."""
    if idx.size == dyn.size and (idx.size == 1 or np.all(np.diff(idx) == 1)) and idx[0] == 0:
        return dyn
    return dyn.subset(idx)


def _half_wave_symmetric(dyn: ShapeDynamics) -> bool:
    """Whether the orbits have the half-wave symmetry ``a(s + pi) - a_ref = -(a(s) - a_ref)``.

    In the paper's field ``B = b_x (1, eps sin s)`` the phase shift ``s -> s + pi`` is the mirror
    image ``y -> -y`` of the field, under which ``(theta, phi) -> -(theta, phi)`` (``theta``
    modulo ``2 pi``) and ``f(s + pi, -a) = -f(s, a)``: the orbit that continues the straight
    state (``a_ref = 0`` or ``(pi, 0)``, both mirror-invariant) is antisymmetric. Waveform fields
    and N-link chains (any joint law) use the full period (``paper_field`` is ``False``)."""
    return dyn.paper_field


def _straight_state(dyn: ShapeDynamics, work: _Work) -> tuple[np.ndarray, np.ndarray]:
    """Linearise about the straight state: the unstable points (eq. 5 violated) and the
    Jacobian ``A`` per point, which the linear-response guess uses.

    An evaluator with a closed form at ``a = 0`` in the paper's field
    (:meth:`~magswim.model.shape_contract.ShapeDynamics.straight_state`) gives both ``A`` and the
    unit-field rates ``g`` of the linear-response guess (kept in ``work.g_unit``); where a point
    is not stable about ``a = 0`` the general path below runs."""
    closed = dyn.straight_state() if dyn.paper_field and np.all(dyn.b_x > 0) else None
    if closed is not None:
        P = work.P
        a0_jac, g_unit = closed
        if np.all(linearly_stable(None, a0_jac)):
            work.g_unit = g_unit
            work.nfev += P * (work.n + 1)
            return np.zeros(P, dtype=bool), a0_jac
    lin = straight_state_eigenvalues(dyn, eigenvalues=work.n != 2)
    if lin is not None:
        eigs, a0_jac = lin
        stable = linearly_stable(eigs, a0_jac)
        if not np.all(stable):
            # the other aligned state, theta = pi: stable where the net magnetic moment points
            # against b_x (e.g. h2 < 0); the orbit is then solved about it
            flip = np.zeros((work.P, work.n))
            flip[:, 0] = np.pi
            eigs_pi, jac_pi = straight_state_eigenvalues(  # type: ignore[misc]
                dyn, flip, eigenvalues=work.n != 2
            )
            use = ~stable & linearly_stable(eigs_pi, jac_pi)
            work.a_ref[use] = flip[use]
            a0_jac = np.where(use[:, None, None], jac_pi, a0_jac)
            stable = stable | use
            work.nfev += work.P * (work.n + 1)
        unstable = ~stable
    else:
        unstable = np.zeros(work.P, dtype=bool)
        zeros = np.zeros((work.P, 1, work.n))
        a0_jac = dyn.rates(np.zeros((work.P, 1)), zeros, jacobian=True).jacobian[:, 0]
    work.nfev += work.P * (work.n + 1)
    work.status[unstable] = SolverStatus.UNSTABLE_PARAMETERS
    return unstable, a0_jac


def _predict_level(c: np.ndarray, li: int, levels: tuple[int, ...], tail_tol: float) -> np.ndarray:
    """Index of the level to go to (P,) for orbits not resolved at level ``li``, from their
    coefficients ``c`` (P, K + 1, n): the tail extrapolated with the geometric decay rate
    measured between the middle and the top of the spectrum (the orbit is analytic, its
    harmonics decay geometrically); at least the next level."""
    e = np.max(np.abs(c), axis=-1)[:, 1:]  # (P, K): harmonics 1..K
    k = e.shape[1]
    km = k // 2
    top = np.max(e, axis=1)
    tail = np.max(e[:, -2:], axis=1)
    mid = np.max(e[:, km - 2 : km], axis=1)
    nxt = np.full(c.shape[0], li + 1)
    with np.errstate(all="ignore"):
        rate = (tail / mid) ** (1.0 / (k - km))
        ok = np.isfinite(rate) & (rate < 1) & (top > 0)
        target = PREDICT_SAFETY * tail_tol
        choice = np.full(c.shape[0], len(levels) - 1)
        for j in range(len(levels) - 1, li, -1):
            pred = tail / top * rate ** (levels[j] - levels[li])
            choice = np.where(pred <= target, j, choice)
    return np.where(ok, np.maximum(choice, li + 1), nxt)


def _solve_levels(
    dyn: ShapeDynamics,
    work: _Work,
    todo: np.ndarray,
    a0_jac: np.ndarray,
    levels: tuple[int, ...],
    *,
    guess: np.ndarray | None,
    adaptive: bool,
    tail_tol: float,
    newton_tol: float,
    max_iter: int,
    continuation: bool,
) -> None:
    """Newton at the first number of harmonics; a point is accepted at the first level whose
    spectral tail is below ``tail_tol`` (its nodes go into ``work.nodes``). A point not resolved
    at the first level jumps to the level predicted from its spectrum (:func:`_predict_level`),
    warm-started from its orbit; one not resolved there goes up one level at a time."""
    batched = dyn.eps is not None  # per-point amplitudes: continuation in eps
    sym = work.symmetric
    # pending[level index] = list of (point indices, coefficients or None for a linear guess)
    pending: dict[int, list[tuple[np.ndarray, np.ndarray | None]]] = {0: [(todo, None)]}
    for li, k in enumerate(levels):
        chunks = pending.pop(li, [])
        if not chunks:
            continue
        grid = grid_for(k, sym)
        todo = chunks[0][0] if len(chunks) == 1 else np.concatenate([c[0] for c in chunks])
        if todo.size == 0:
            continue
        sub = _subset(dyn, todo)
        ref = work.a_ref[todo]
        parts = []
        for idx, coef in chunks:
            if coef is not None:
                parts.append(grid.nodes_from(coef, work.a_ref[idx]))
            elif li == 0 and guess is not None:  # warm-start coefficients (P, K' + 1, n)
                parts.append(grid.nodes_from(guess[idx], work.a_ref[idx]))
            else:
                g = None if work.g_unit is None else work.g_unit[idx]
                parts.append(
                    linear_guess(_subset(dyn, idx), grid, a0_jac[idx], work.a_ref[idx], g_unit=g)
                )
        a0 = parts[0] if len(parts) == 1 else np.concatenate(parts)
        a, st, it, rs, nf = newton(sub, a0, max_iter=max_iter, tol=newton_tol, grid=grid, a_ref=ref)
        work.nfev += nf
        ok = np.fromiter((x is SolverStatus.SUCCESS for x in st), bool, st.size)
        if continuation and li == 0 and batched and not ok.all():
            fail = np.flatnonzero(~ok)
            if fail.size:
                a_c, st_c, it_c, rs_c, nf_c = eps_continuation(
                    sub.subset(fail), grid, a0_jac[todo[fail]], max_iter, newton_tol, ref[fail]
                )
                work.nfev += nf_c
                a[fail], st[fail], it[fail], rs[fail] = a_c, st_c, it_c, rs_c
                ok = np.fromiter((x is SolverStatus.SUCCESS for x in st), bool, st.size)
        coef = grid.coefficients(a, ref)
        if ok.all():
            tl = grid.tail_of(coef)
        else:
            tl = np.full(todo.size, np.inf)
            tl[ok] = grid.tail_of(coef[ok])
        last = li == len(levels) - 1
        accept = ok & ((tl <= tail_tol) | last)
        idx = todo[accept]
        for j, i in zip(np.flatnonzero(accept), idx, strict=True):
            work.nodes[int(i)] = a[j]
            work.coefs[int(i)] = coef[j]
        work.n_harmonics[idx] = grid.k
        work.tail[idx] = tl[accept]
        work.iterations[todo] = it
        work.residual[todo] = rs
        work.status[todo] = st
        work.status[idx] = SolverStatus.SUCCESS
        if last and adaptive:
            # accepted at the finest level but the tail is still too large: not converged
            work.status[idx[tl[accept] > tail_tol]] = SolverStatus.NOT_CONVERGED
        if last:
            break
        # converged with too large a tail: to the predicted level (from the first level) or
        # the next, from their orbit; failed: the next level from the linear guess
        up = np.flatnonzero(ok & ~accept)
        if up.size:
            target = (
                _predict_level(coef[up], li, levels, tail_tol)
                if li == 0
                else np.full(up.size, li + 1)
            )
            for lj in np.unique(target):
                sel = up[target == lj]
                pending.setdefault(int(lj), []).append((todo[sel], coef[sel]))
        failed = np.flatnonzero(~ok)
        if failed.size:
            pending.setdefault(li + 1, []).append((todo[failed], None))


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
        r = sub.rates(s, a, jacobian=True, velocities=False, gains=True)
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


def _drift_and_stability(  # noqa: ANN202
    dyn: ShapeDynamics,
    work: _Work,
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
        sub = _subset(dyn, pts_a)
        Xp, Yp, scale, rounding, jac = _drift(sub, grid, a, ref, period[pts_a])
        X[pts_a], Y[pts_a] = Xp, Yp
        work.nfev += pts_a.size * grid.m * (n + 1)
        finite_err = bool(np.isfinite(rounding).all())
        err = rounding.copy() if finite_err else np.nan_to_num(rounding, nan=np.inf)
        check_pts = np.flatnonzero(np.abs(Xp) < CHECK_RATIO * scale)
        if check_pts.size:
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
            X2 = _drift(sub2, grid2, a2, ref2, period[pts_a[check_pts]])[0]
            d = np.where(st2 == SolverStatus.SUCCESS, np.abs(X2 - Xp[check_pts]), np.inf)
            err[check_pts] = np.maximum(err[check_pts], d)
        work.X_error[pts_a] = err
        inaccurate = ~(err <= np.maximum(X_RTOL * np.abs(Xp), X_ATOL * lscale[pts_a]))
        if pts_a.size == 1:
            coeffs[pts_a, : grid.k + 1] = work.coefs[int(pts_a[0])]
        else:
            coeffs[pts_a, : grid.k + 1] = np.stack([work.coefs[int(i)] for i in pts_a])
        if floquet == "hill":
            gh = grid_for(hill_harmonics(grid.k), work.symmetric)
            jh = jac
            if gh.symmetric and gh.k < grid.k and grid.m % gh.m == 0:
                # the coarse nodes are every (m/m_h)-th node: J there is known exactly
                jh = jac[:, :: grid.m // gh.m]
            elif gh.k < grid.k:
                ah = grid.resample(a, ref, gh)
                sh = np.broadcast_to(gh.s, (pts_a.size, gh.m))
                jh = sub.rates(sh, ah, jacobian=True).jacobian
                work.nfev += pts_a.size * gh.m * (n + 1)
            big = newton_matrix(operator_for(gh.k, gh.symmetric, n), sub.omega, jh)
            mu = hill_multipliers(big, sub.omega, gh)
        else:
            full = 2 * grid.k + 1
            steps = floquet_steps if floquet_steps is not None else max(4 * full, 64)
            mu = magnus_multipliers(jac, sub.omega, grid, steps)
        mult[pts_a] = mu
        finite = np.all(np.isfinite(mu), axis=-1) & np.isfinite(X[pts_a])
        work.status[pts_a[finite & inaccurate]] = SolverStatus.INACCURATE
        work.status[pts_a[~finite]] = SolverStatus.NON_FINITE
        work.status[pts_a[finite & (np.abs(mu[:, 0]) >= 1.0)]] = SolverStatus.UNSTABLE_ORBIT
    failed = np.array([not s.ok for s in work.status], dtype=bool)
    X[failed] = np.nan
    Y[failed] = np.nan
    return X, Y, period, coeffs, mult


def periodic_orbit(
    model: ChainModel,
    *,
    n_harmonics: int | None = None,
    tail_tol: float = 1e-12,
    newton_tol: float = 1e-13,
    max_iter: int = 40,
    max_harmonics: int = HARMONIC_LEVELS[-1],
    guess: PeriodicOrbit | None = None,
    continuation: bool = True,
    fast: bool = True,
    floquet: str = "hill",
    floquet_steps: int | None = None,
    symmetry: bool = True,
) -> PeriodicOrbit:
    """Periodic steady state of ``model`` by harmonic balance and Newton's method.

    Parameters
    ----------
    model
        A :class:`ChainModel` with a periodic field: one point (any N, joint laws, field), or a
        batch from :meth:`ChainModel.dimensionless` with array parameters (thousands of points are
        solved together).
    n_harmonics
        Fixed number of harmonics ``K`` (no adaptivity); by default adaptive over
        :data:`HARMONIC_LEVELS` up to ``max_harmonics``.
    tail_tol
        Adaptive criterion: the two highest harmonics must be below ``tail_tol`` times the largest
        (``1e-12`` keeps the relative error of ``X`` near ``1e-12``, well inside ``1e-9``).
    newton_tol
        Newton stops when the update is below ``newton_tol`` times the orbit's amplitude.
    max_iter
        Newton iterations per number of harmonics.
    guess
        Warm start (e.g. the orbit of a neighbouring point of a sweep, same batch shape); by
        default the linear-response orbit about the straight state.
    continuation
        For batched two-link models, retry points whose Newton iteration failed by continuation
        in ``eps`` (from ``eps/4`` up).
    fast
        Use the closed-form two-link shape dynamics when the model allows it.
    floquet
        How the Floquet multipliers are computed: ``"hill"`` (default: Hill's method, the
        eigenvalues ``lambda`` of the harmonic-balance Newton matrix in the strip of the
        physical exponents, ``mu = exp(lambda T)``) or ``"magnus"`` (the monodromy matrix by a
        4th-order Magnus integration of the variational equation).
    floquet_steps
        Magnus steps per period for ``floquet="magnus"`` (default ``max(4 (2K + 1), 64)``).
    symmetry
        Use the half-wave symmetry of the paper's field (odd harmonics on the half period: half
        the unknowns) where it applies; ``False`` solves on the whole period.

    Returns
    -------
    PeriodicOrbit
        Per point ``X, Y, V``, the orbit, ``n_harmonics``, Floquet multipliers and a status:
        ``SUCCESS``, ``UNSTABLE_PARAMETERS`` (eq. 5 violated: no orbit computed),
        ``UNSTABLE_ORBIT``, ``NOT_CONVERGED``, ``DIVERGED``, ``NON_FINITE`` or ``INACCURATE``
        (the error estimate ``X_error`` exceeds ``max(X_RTOL |X|, X_ATOL eps^2 l)``); ``X`` is NaN
        exactly where the status is not ``SUCCESS``.

    Examples
    --------
    >>> import numpy as np
    >>> from magswim import ChainModel, periodic_orbit
    >>> model = ChainModel.dimensionless(alpha=5.0, beta=0.0, eps=0.4, omega=np.sqrt(5))
    >>> orbit = periodic_orbit(model)
    >>> orbit.status.label, round(float(orbit.X) / 0.4**2, 6)
    ('success', 0.134124)
    >>> batch = ChainModel.dimensionless(alpha=[1.0, 5.0], beta=0.0, eps=0.4, omega=1.0)
    >>> np.round(periodic_orbit(batch).X / 0.4**2, 6)
    array([0.155089, 0.254054])
    """
    tail_tol = check.in_range("tail_tol", tail_tol, 1e-16, 1e-2)
    newton_tol = check.in_range("newton_tol", newton_tol, 1e-16, 1e-3)
    max_iter = check.integer("max_iter", max_iter, minimum=1)
    if floquet not in FLOQUET_METHODS:
        raise ParameterError("floquet", floquet, f"one of {FLOQUET_METHODS}")
    levels = _levels(n_harmonics, max_harmonics)
    dyn = shape_dynamics(model, fast=fast)
    if n_harmonics is None and dyn.size <= SMALL_BATCH:
        levels = tuple(k for k in levels if k >= SMALL_START) or levels[-1:]
    sym = bool(symmetry) and _half_wave_symmetric(dyn)
    k_max = max(grid_for(k, sym).k for k in levels)
    gc = None
    if guess is not None:
        gc = np.asarray(guess.coefficients).reshape((-1,) + guess.coefficients.shape[-2:])
        if gc.shape[0] != dyn.size or gc.shape[-1] != dyn.n:
            batch = f"an orbit of the same batch ({dyn.size} points)"
            raise ParameterError("guess", gc.shape, batch)
    options = dict(
        levels=levels,
        k_max=k_max,
        sym=sym,
        adaptive=n_harmonics is None,
        tail_tol=tail_tol,
        newton_tol=newton_tol,
        max_iter=max_iter,
        continuation=continuation,
        floquet=floquet,
        floquet_steps=floquet_steps,
    )
    with _single_blas_thread(dyn.size):
        flat = _solve_flat(dyn, gc, **options)
    batch_shape = model.batch_shape

    def shaped(arr: np.ndarray) -> np.ndarray:
        out = arr.reshape(batch_shape)
        return out[()] if out.ndim == 0 else out

    X, period, coeffs = flat["X"], flat["period"], flat["coefficients"]
    return PeriodicOrbit(
        X=shaped(X),
        Y=shaped(flat["Y"]),
        V=shaped(X / period),
        period=shaped(period),
        coefficients=coeffs.reshape(batch_shape + coeffs.shape[1:]),
        n_harmonics=shaped(flat["n_harmonics"]),
        spectral_tail=shaped(flat["tail"]),
        floquet_multipliers=flat["mult"].reshape(batch_shape + (dyn.n,)),
        status=shaped(flat["status"]),
        iterations=shaped(flat["iterations"]),
        residual=shaped(flat["residual"]),
        nfev=int(flat["nfev"]),
        X_error=shaped(flat["X_error"]),
        floquet=floquet,
        symmetric=sym,
    )


def _solve_flat(
    dyn: ShapeDynamics,
    gc: np.ndarray | None,
    *,
    levels: tuple[int, ...],
    k_max: int,
    sym: bool,
    adaptive: bool,
    tail_tol: float,
    newton_tol: float,
    max_iter: int,
    continuation: bool,
    floquet: str,
    floquet_steps: int | None,
) -> dict[str, np.ndarray]:
    """The solve of :func:`periodic_orbit` on the flat points of ``dyn`` (warm-start
    coefficients ``gc`` or ``None``): per-point result arrays by name."""
    work = _Work(dyn.size, dyn.n, k_max, sym)
    # overflow in a runaway shows as a status, not a warning (errstate is per thread)
    with np.errstate(all="ignore"):
        unstable, a0_jac = _straight_state(dyn, work)
        _solve_levels(
            dyn,
            work,
            np.flatnonzero(~unstable),
            a0_jac,
            levels,
            guess=gc,
            adaptive=adaptive,
            tail_tol=tail_tol,
            newton_tol=newton_tol,
            max_iter=max_iter,
            continuation=continuation,
        )
        X, Y, period, coeffs, mult = _drift_and_stability(
            dyn, work, floquet, floquet_steps, newton_tol, max_iter
        )
    return dict(
        X=X,
        Y=Y,
        period=period,
        coefficients=coeffs,
        mult=mult,
        n_harmonics=work.n_harmonics,
        tail=work.tail,
        status=work.status,
        iterations=work.iterations,
        residual=work.residual,
        X_error=work.X_error,
        nfev=np.int64(work.nfev),
    )


__all__ = ["FLOQUET_METHODS", "HARMONIC_LEVELS", "periodic_orbit"]
