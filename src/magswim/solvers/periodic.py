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
integrand: spectrally exact.

Adaptivity: after Newton converges at ``K`` harmonics, the spectrum of the orbit is inspected;
when the two highest harmonics are not below ``tail_tol`` times the largest one, the point is
re-solved with more harmonics (``HARMONIC_LEVELS``), warm-started from the interpolated orbit.
The ``K`` finally used is reported per point (``n_harmonics``).

Stability: before solving, the straight aligned state (``a = 0`` in the constant field) is
linearised numerically; an eigenvalue with ``Re >= 0`` means the parameters violate the
stability conditions of eq. (5) and the point gets ``SolverStatus.UNSTABLE_PARAMETERS`` (no
orbit is computed). After solving, the Floquet multipliers of the orbit (eigenvalues of the
monodromy matrix of the variational equation, integrated with a 4th-order Magnus scheme, which is
exact for frozen coefficients and so stable for stiff problems) decide whether the orbit itself
is stable (``UNSTABLE_ORBIT`` when ``max |mu| >= 1``).

Fast path: for the two-link swimmer in the paper's field (:class:`OscillatingField`, or a batched
:meth:`ChainModel.dimensionless` model) the shape dynamics is evaluated by a closed-form
elimination in link 1's body frame (:class:`TwoLinkShapeDynamics`), several times faster than
the generic N-link core; the tests check the two agree to rounding. Every other model (N links,
any joint law, any periodic field) goes through the generic core of
:mod:`magswim.model.equations`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from magswim import _validation as check
from magswim.errors import NumericalError, ParameterError, SolverStatus
from magswim.model import equations as eq
from magswim.model.chain import ChainModel
from magswim.parameters.field import OscillatingField

#: Numbers of harmonics ``K`` tried in turn by the adaptive solver (``M = 2K + 1`` nodes).
HARMONIC_LEVELS = (8, 12, 16, 24, 32, 48, 64)

#: Angles beyond this [rad] mean the Newton iteration left the physical orbit: ``DIVERGED``.
_DIVERGENCE_BOUND = 50.0

#: Parameter points per block of the batched linear algebra.
_BLOCK = 1024

#: Integer codes of statuses, for arrays and files (index into this tuple).
STATUS_CODES: tuple[SolverStatus, ...] = tuple(SolverStatus)


def status_code(status: SolverStatus) -> int:
    """Integer code of ``status`` (its index in :data:`STATUS_CODES`)."""
    return STATUS_CODES.index(status)


# ---------------------------------------------------------------------------- shape dynamics
class TwoLinkShapeDynamics:
    """Closed-form shape dynamics of the two-link swimmer in ``B = b_x (1, eps sin(omega t))``.

    Derivation (independent of :mod:`magswim.model.equations`, which it is tested against): use
    link 1's body frame, quasi-velocities ``w = (u, v, thetadot, phidot)`` with ``(xdot, ydot) =
    Rot(theta) (u, v)``. Then link 1 has axial/normal velocity ``(u, v)``, link 2 (``c = cos
    phi``, ``s = sin phi``) has axial ``u c + v s + (l1/2) s thetadot`` and normal ``-u s + v c +
    (l1 c/2 + l2/2) thetadot + (l2/2) phidot``, and the resistance matrix ``R_b = T^T R T`` is the
    sum of the outer products of these rows weighted by ``c_t l_i`` and ``c_n l_i``, plus the
    rotational drag ``c_n l_i^3/12``. The generalised forces are ``(0, 0, tau1 + tau2, tau2 -
    k phi)`` with ``tau_i = h_i z.(t_i x B)`` evaluated with the body-frame field. The force rows
    vanish, so a Schur complement gives the shape rates ``(Raa - Rap Rpp^-1 Rpa) adot = F_a``
    and ``(u, v) = -Rpp^-1 Rpa adot``.

    All parameters are 1-D arrays of length ``P`` (the number of parameter points).
    """

    n = 2

    def __init__(self, **params: np.ndarray) -> None:
        names = ("l1", "l2", "c_t", "c_n", "h1", "h2", "k", "b_x", "eps", "omega")
        arrs = np.broadcast_arrays(*[np.asarray(params[k], dtype=float).ravel() for k in names])
        self.p = dict(zip(names, arrs, strict=True))
        self.omega = self.p["omega"]
        self.size = self.omega.size

    def subset(self, idx: np.ndarray) -> TwoLinkShapeDynamics:
        return TwoLinkShapeDynamics(**{k: v[idx] for k, v in self.p.items()})

    def with_eps(self, eps: np.ndarray) -> TwoLinkShapeDynamics:
        return TwoLinkShapeDynamics(**{**self.p, "eps": eps})

    def evaluate(self, s: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Shape rates ``adot`` (P, M, 2) and lab velocities ``xdot, ydot`` (P, M) at phases
        ``s = omega t`` (P, M) and shape states ``a`` (P, M, 2)."""
        p = {k: v[:, None] for k, v in self.p.items()}
        l1, l2, ct, cn = p["l1"], p["l2"], p["c_t"], p["c_n"]
        th, ph = a[..., 0], a[..., 1]
        c, sn = np.cos(ph), np.sin(ph)
        cth, sth = np.cos(th), np.sin(th)
        bx = p["b_x"]
        by = bx * p["eps"] * np.sin(s)
        bbx = cth * bx + sth * by  # field in link 1's body frame
        bby = -sth * bx + cth * by
        tau1 = p["h1"] * bby
        tau2 = p["h2"] * (c * bby - sn * bbx)
        f_th = tau1 + tau2
        f_ph = tau2 - p["k"] * ph
        # link-2 rows: axial a2 = (c, sn | l1 sn/2, 0), normal b2 = (-sn, c | q, l2/2)
        q = 0.5 * (l1 * c + l2)
        h = 0.5 * l2
        wt, wn = ct * l2, cn * l2
        a2t = 0.5 * l1 * sn
        rxx = ct * l1 + wt * c * c + wn * sn * sn
        rxy = (wt - wn) * c * sn
        ryy = cn * l1 + wt * sn * sn + wn * c * c
        rxt = wt * c * a2t - wn * sn * q
        rxp = -wn * sn * h
        ryt = wt * sn * a2t + wn * c * q
        ryp = wn * c * h
        rot = cn / 12.0
        rtt = wt * a2t * a2t + wn * q * q + rot * (l1**3 + l2**3)
        rtp = wn * q * h + rot * l2**3
        rpp = wn * h * h + rot * l2**3
        det_p = rxx * ryy - rxy * rxy
        # W = Rpp^-1 Rpa
        wxt = (ryy * rxt - rxy * ryt) / det_p
        wxp = (ryy * rxp - rxy * ryp) / det_p
        wyt = (rxx * ryt - rxy * rxt) / det_p
        wyp = (rxx * ryp - rxy * rxp) / det_p
        stt = rtt - (rxt * wxt + ryt * wyt)
        stp = rtp - (rxt * wxp + ryt * wyp)
        spp = rpp - (rxp * wxp + ryp * wyp)
        det_s = stt * spp - stp * stp
        thd = (spp * f_th - stp * f_ph) / det_s
        phd = (stt * f_ph - stp * f_th) / det_s
        u = -(wxt * thd + wxp * phd)
        v = -(wyt * thd + wyp * phd)
        xd = cth * u - sth * v
        yd = sth * u + cth * v
        return np.stack([thd, phd], axis=-1), xd, yd


class GenericShapeDynamics:
    """Shape dynamics from the generic N-link core (:func:`magswim.model.equations.velocities`).

    Either one unbatched :class:`ChainModel` (any N, joint laws and periodic field), or per-point
    two-link parameters (``P`` points) in the paper's field.
    """

    def __init__(
        self,
        model: ChainModel | None = None,
        *,
        params: dict[str, np.ndarray] | None = None,
    ) -> None:
        self.model = model
        if model is not None:
            period = model.period
            self.n = model.n_links
            self.omega = np.array([2 * np.pi / float(period)])
            self.size = 1
            self.params = None
        else:
            assert params is not None
            self.params = {k: np.asarray(v, dtype=float).ravel() for k, v in params.items()}
            self.n = 2
            self.omega = self.params["omega"]
            self.size = self.omega.size

    def subset(self, idx: np.ndarray) -> GenericShapeDynamics:
        if self.model is not None:
            return self
        return GenericShapeDynamics(params={k: v[idx] for k, v in self.params.items()})

    def with_eps(self, eps: np.ndarray) -> GenericShapeDynamics:
        if self.model is not None:
            raise NumericalError("eps continuation needs a parameter batch")
        return GenericShapeDynamics(params={**self.params, "eps": eps})

    def evaluate(self, s: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        q = np.concatenate([np.zeros(a.shape[:-1] + (2,)), a], axis=-1)
        if self.model is not None:
            m = self.model
            t = s / self.omega[:, None]
            B = m.B(t)
            qd = eq.velocities(q, B, m.lengths, m.magnetizations, m.c_t, m.c_n, m.joint_torques(q))
        else:
            p = {k: v[:, None] for k, v in self.params.items()}
            by = p["b_x"] * p["eps"] * np.sin(s)
            B = np.stack([np.broadcast_to(p["b_x"], by.shape), by], axis=-1)
            lengths = np.stack(np.broadcast_arrays(p["l1"], p["l2"]), axis=-1)
            mags = np.stack(np.broadcast_arrays(p["h1"], p["h2"]), axis=-1)
            jt = (-p["k"] * a[..., 1])[..., None]
            qd = eq.velocities(q, B, lengths, mags, p["c_t"], p["c_n"], jt)
        return qd[..., 2:], qd[..., 0], qd[..., 1]


def _shape_jacobian(dyn, s: np.ndarray, a: np.ndarray):
    """``f``, ``xdot``, ``ydot`` and the forward-difference Jacobian ``df/da`` (P, M, n, n)."""
    f, xd, yd = dyn.evaluate(s, a)
    n = a.shape[-1]
    jac = np.empty(a.shape + (n,))
    for c in range(n):
        h = 1e-7 * (1.0 + np.abs(a[..., c]))
        ap = a.copy()
        ap[..., c] += h
        jac[..., c] = (dyn.evaluate(s, ap)[0] - f) / h[..., None]
    return f, xd, yd, jac


# ---------------------------------------------------------------------------- spectral tools
def fourier_diff_matrix(m: int) -> np.ndarray:
    """Spectral differentiation matrix ``d/ds`` on ``m`` (odd) equispaced nodes of ``[0, 2 pi)``.

    ``D[j, k] = (-1)^(j-k) / (2 sin((j-k) pi/m))`` off the diagonal, 0 on it (Trefethen,
    *Spectral Methods in MATLAB*, ch. 3, odd number of points).
    """
    if m % 2 != 1:
        raise ParameterError("m", m, "an odd number of nodes")
    j = np.arange(m)
    diff = j[:, None] - j[None, :]
    with np.errstate(divide="ignore"):
        d = 0.5 * (-1.0) ** diff / np.sin(diff * np.pi / m)
    d[diff == 0] = 0.0
    return d


def _resample(a: np.ndarray, m_new: int) -> np.ndarray:
    """Trigonometric interpolation of node values (P, M, n) onto ``m_new`` (odd) nodes."""
    m_old = a.shape[1]
    c = np.fft.rfft(a, axis=1) / m_old
    k_new = (m_new - 1) // 2
    out = np.zeros((a.shape[0], k_new + 1) + a.shape[2:], dtype=complex)
    k = min(k_new, c.shape[1] - 1)
    out[:, : k + 1] = c[:, : k + 1]
    return np.fft.irfft(out * m_new, n=m_new, axis=1)


def _spectral_tail(a: np.ndarray) -> np.ndarray:
    """Size of the two highest harmonics relative to the largest one, per point (P,)."""
    c = np.abs(np.fft.rfft(a, axis=1))[:, 1:]  # (P, K, n)
    top = np.max(c, axis=(1, 2))
    tail = np.max(c[:, -2:], axis=(1, 2))
    with np.errstate(invalid="ignore", divide="ignore"):
        r = np.where(top > 0, tail / np.where(top > 0, top, 1.0), 0.0)
    return r


# ---------------------------------------------------------------------------- result
@dataclass
class PeriodicOrbit:
    """Periodic steady state(s) of the swimmer, one per parameter point.

    Arrays have the model's ``batch_shape`` as leading shape (``()`` for one point).

    Attributes
    ----------
    X, Y
        Net displacement per cycle along ``x`` and ``y`` [length]; NaN where ``status`` is not
        success (the status says why).
    V
        Mean speed ``X/T = omega X/(2 pi)`` [length/time].
    period
        Field period ``T`` [time].
    coefficients
        Complex Fourier coefficients of the shape orbit, shape ``batch + (K_max + 1, n)``: the
        orbit is ``a(t) = Re sum_k w_k c_k exp(i k omega t)`` with ``w_0 = 1``, ``w_k = 2``.
    n_harmonics
        Number of harmonics ``K`` used per point (adaptive).
    spectral_tail
        Relative size of the two highest harmonics (the truncation error estimate).
    floquet_multipliers
        Eigenvalues of the orbit's monodromy matrix, ``batch + (n,)``, by decreasing modulus.
    status
        :class:`SolverStatus` per point (object array; a scalar for one point).
    iterations
        Newton iterations at the final number of harmonics.
    residual
        Max collocation residual at the solution [rad/time].
    nfev
        Number of right-hand side evaluations (per node, per point).
    """

    X: np.ndarray
    Y: np.ndarray
    V: np.ndarray
    period: np.ndarray
    coefficients: np.ndarray
    n_harmonics: np.ndarray
    spectral_tail: np.ndarray
    floquet_multipliers: np.ndarray
    status: np.ndarray
    iterations: np.ndarray
    residual: np.ndarray
    nfev: int = 0
    extra: dict = field(default_factory=dict, repr=False)

    @property
    def status_codes(self) -> np.ndarray:
        """Statuses as integers (indices into :data:`STATUS_CODES`)."""
        return np.vectorize(status_code, otypes=[np.int8])(self.status)

    @property
    def success(self) -> np.ndarray:
        """Boolean array: the point converged to a stable orbit."""
        return np.vectorize(lambda s: s.ok, otypes=[bool])(self.status)

    @property
    def all_ok(self) -> bool:
        return bool(np.all(self.success))

    def summary(self) -> str:
        """One readable line: counts of each status, with their messages."""
        flat = np.asarray(self.status, dtype=object).ravel()
        parts = []
        for st in STATUS_CODES:
            n = int(sum(1 for s in flat if s is st))
            if n:
                parts.append(f"{n} {st.value} ({st.message})" if not st.ok else f"{n} converged")
        return "; ".join(parts)

    def shape_at(self, t: np.ndarray | float) -> np.ndarray:
        """Shape coordinates ``(theta, phi...)`` [rad] of the orbit at times ``t`` (of one
        unbatched orbit, or broadcasting against the batch): ``batch + np.shape(t) + (n,)``."""
        t = np.asarray(t, dtype=float)
        c = np.asarray(self.coefficients)
        bshape = c.shape[:-2]
        omega = (2 * np.pi / np.asarray(self.period, dtype=float)).reshape(bshape + (1,) * t.ndim)
        k = np.arange(c.shape[-2])
        w = np.where(k == 0, 1.0, 2.0)
        powers = np.exp(1j * (omega * t)[..., None] * k)  # batch + t + (K+1,)
        cw = (c * w[:, None]).reshape(bshape + (1,) * t.ndim + c.shape[-2:])
        return np.real(np.sum(powers[..., None] * cw, axis=-2))


# ---------------------------------------------------------------------------- Newton solver
def _linear_guess(dyn, m: int, a0_jac: np.ndarray) -> np.ndarray:
    """First-order (linear-response) orbit: ``a_k = g_k/(i k omega - A)`` harmonic by harmonic,
    with ``A`` the Jacobian of the straight state and ``g(t) = f(t, 0)``."""
    P, n = dyn.size, dyn.n
    s = np.broadcast_to(2 * np.pi * np.arange(m) / m, (P, m))
    g = dyn.evaluate(s, np.zeros((P, m, n)))[0]
    gh = np.fft.rfft(g, axis=1)  # (P, K+1, n)
    kk = np.arange(gh.shape[1])
    lhs = 1j * kk[None, :, None, None] * dyn.omega[:, None, None, None] * np.eye(n) - a0_jac[
        :, None
    ].astype(complex)
    try:
        ah = np.linalg.solve(lhs, gh[..., None])[..., 0]
    except np.linalg.LinAlgError:
        return np.zeros((P, m, n))
    ah[~np.isfinite(ah)] = 0.0
    return np.fft.irfft(ah, n=m, axis=1)


def _newton(dyn, a: np.ndarray, *, max_iter: int, tol: float):
    """Batched Newton iteration on the collocation equations. Returns node values, a status
    array (SUCCESS / NOT_CONVERGED / DIVERGED / NON_FINITE), iterations, residual, nfev."""
    P, m, n = a.shape
    if P > _BLOCK:  # blocks keep the Newton matrices in cache (and memory bounded)
        parts = [
            _newton(
                dyn.subset(np.arange(i, min(i + _BLOCK, P))),
                a[i : i + _BLOCK],
                max_iter=max_iter,
                tol=tol,
            )  # fmt: skip
            for i in range(0, P, _BLOCK)
        ]
        return (
            np.concatenate([q[0] for q in parts]),
            np.concatenate([q[1] for q in parts]),
            np.concatenate([q[2] for q in parts]),
            np.concatenate([q[3] for q in parts]),
            sum(q[4] for q in parts),
        )
    s_nodes = 2 * np.pi * np.arange(m) / m
    d = fourier_diff_matrix(m)
    dn = np.kron(d, np.eye(n))
    a = a.copy()
    status = np.full(P, SolverStatus.NOT_CONVERGED, dtype=object)
    iters = np.zeros(P, dtype=int)
    resid = np.full(P, np.inf)
    active = np.arange(P)
    nfev = 0
    blk = np.arange(m)[:, None] * n + np.arange(n)[None, :]  # (m, n) indices
    rows = blk[:, :, None]
    cols = blk[:, None, :]
    for it in range(1, max_iter + 1):
        if active.size == 0:
            break
        sub = dyn.subset(active)
        aa = a[active]
        s = np.broadcast_to(s_nodes, (active.size, m))
        f, _, _, jac = _shape_jacobian(sub, s, aa)
        nfev += active.size * m * (n + 1)
        om = sub.omega[:, None, None]
        r = om * np.einsum("jk,pkc->pjc", d, aa) - f
        resid[active] = np.max(np.abs(r), axis=(1, 2))
        big = om * dn[None]
        big = np.array(np.broadcast_to(big, (active.size,) + dn.shape))
        big[:, rows, cols] -= jac
        bad = ~np.all(np.isfinite(big), axis=(1, 2)) | ~np.all(np.isfinite(r), axis=(1, 2))
        delta = np.zeros_like(r)
        ok = ~bad
        if np.any(ok):
            try:
                delta[ok] = np.linalg.solve(big[ok], r[ok].reshape(-1, m * n, 1)).reshape(-1, m, n)
            except np.linalg.LinAlgError:
                for i in np.flatnonzero(ok):
                    try:
                        delta[i] = np.linalg.solve(big[i], r[i].ravel()).reshape(m, n)
                    except np.linalg.LinAlgError:
                        bad[i] = True
        step = np.max(np.abs(delta), axis=(1, 2))
        scale = np.where(step > 1.0, 1.0 / np.maximum(step, 1e-300), 1.0)  # trust region 1 rad
        aa = aa - scale[:, None, None] * delta
        a[active] = aa
        iters[active] = it
        size = np.max(np.abs(aa), axis=(1, 2))
        nonfinite = bad | ~np.all(np.isfinite(aa), axis=(1, 2))
        diverged = ~nonfinite & (size > _DIVERGENCE_BOUND)
        converged = ~nonfinite & ~diverged & (step <= tol * np.maximum(size, 1e-3)) & (scale == 1)
        status[active[nonfinite]] = SolverStatus.NON_FINITE
        status[active[diverged]] = SolverStatus.DIVERGED
        status[active[converged]] = SolverStatus.SUCCESS
        active = active[~(nonfinite | diverged | converged)]
    return a, status, iters, resid, nfev


def _monodromy(jac_nodes: np.ndarray, omega: np.ndarray, n_steps: int) -> np.ndarray:
    """Monodromy matrix of ``da/dt = J(t) a`` over one period, (P, n, n).

    ``J`` is known at the collocation nodes (P, M, n, n) and trigonometrically interpolated to the
    two Gauss points of each of ``n_steps`` steps; each step is the 4th-order Magnus exponential
    ``exp(h/2 (J1 + J2) + sqrt(3) h^2/12 [J2, J1])`` (exact for constant J: stable when stiff).
    """
    P, m, n, _ = jac_nodes.shape
    if P > _BLOCK:
        return np.concatenate(
            [
                _monodromy(jac_nodes[i : i + _BLOCK], omega[i : i + _BLOCK], n_steps)
                for i in range(0, P, _BLOCK)
            ]
        )
    jh = np.fft.rfft(jac_nodes, axis=1) / m  # (P, K+1, n, n)
    kk = np.arange(jh.shape[1])
    w = np.where(kk == 0, 1.0, 2.0)
    h = 2 * np.pi / n_steps  # in phase s = omega t
    g = 0.5 / math.sqrt(3.0)
    centres = (np.arange(n_steps) + 0.5) * h
    pts = np.stack([centres - g * h, centres + g * h], axis=-1).ravel()  # (2L,)
    e = np.exp(1j * np.outer(pts, kk)) * w  # (2L, K+1)
    jq = np.real(np.einsum("qk,pkab->pqab", e, jh)).reshape(P, n_steps, 2, n, n)
    jq = jq / omega[:, None, None, None, None]  # d/ds = J/omega
    j1, j2 = jq[:, :, 0], jq[:, :, 1]
    comm = j2 @ j1 - j1 @ j2
    big_omega = 0.5 * h * (j1 + j2) + (math.sqrt(3.0) * h * h / 12.0) * comm
    steps = _expm(big_omega)  # (P, L, n, n)
    phi = np.broadcast_to(np.eye(n), (P, n, n)).copy()
    for i in range(n_steps):
        phi = steps[:, i] @ phi
    return phi


def _expm(a: np.ndarray) -> np.ndarray:
    """Matrix exponential of a stack of real matrices (closed form for 2 x 2)."""
    if a.shape[-1] != 2:
        return scipy.linalg.expm(a)
    tr = 0.5 * (a[..., 0, 0] + a[..., 1, 1])
    dl = a - tr[..., None, None] * np.eye(2)
    d2 = dl[..., 0, 0] ** 2 + dl[..., 0, 1] * dl[..., 1, 0]  # eigenvalues tr +- sqrt(d2)
    d = np.sqrt(np.abs(d2))
    with np.errstate(over="ignore", under="ignore", invalid="ignore", divide="ignore"):
        # d2 >= 0: e^tr (cosh d I + sinh d / d Dl) written without overflowing cosh
        ep, em = np.exp(tr + d), np.exp(tr - d)
        sinhc = np.where(d > 1e-8, 0.5 * (ep - em) / np.where(d > 1e-8, d, 1.0), np.exp(tr))
        coshp = 0.5 * (ep + em)
        # d2 < 0: e^tr (cos d I + sin d / d Dl)
        et = np.exp(tr)
        sinc = np.where(d > 1e-8, np.sin(d) / np.where(d > 1e-8, d, 1.0), 1.0) * et
        cosp = np.cos(d) * et
    pos = d2 >= 0
    c0 = np.where(pos, coshp, cosp)
    c1 = np.where(pos, sinhc, sinc)
    return c0[..., None, None] * np.eye(2) + c1[..., None, None] * dl


# ---------------------------------------------------------------------------- public API
def shape_dynamics(model: ChainModel, *, fast: bool = True):
    """The shape-dynamics evaluator of ``model`` (fast two-link path when possible)."""
    if not isinstance(model, ChainModel):
        raise ParameterError("model", model, "a magswim ChainModel")
    if model.period is None:
        raise ParameterError("field.period", None, "a periodic field")
    if model.batch_shape:
        f = model.field
        lengths = np.broadcast_to(model.lengths, model.batch_shape + (2,))
        mags = np.broadcast_to(model.magnetizations, model.batch_shape + (2,))
        params = dict(
            l1=lengths[..., 0],
            l2=lengths[..., 1],
            c_t=np.broadcast_to(model.c_t, model.batch_shape),
            c_n=np.broadcast_to(model.c_n, model.batch_shape),
            h1=mags[..., 0],
            h2=mags[..., 1],
            k=np.broadcast_to(model._linear_k[..., 0], model.batch_shape),
            b_x=np.ones(model.batch_shape),
            eps=np.broadcast_to(f.eps, model.batch_shape),
            omega=np.broadcast_to(f.omega, model.batch_shape),
        )
        if fast:
            return TwoLinkShapeDynamics(**params)
        return GenericShapeDynamics(params=params)
    f = model.field
    if (
        fast
        and model.n_links == 2
        and model._linear_k is not None
        and isinstance(f, OscillatingField)
        and f.phase == 0.0
        and f.rotation == 0.0
    ):
        return TwoLinkShapeDynamics(
            l1=model.lengths[0],
            l2=model.lengths[1],
            c_t=model.c_t,
            c_n=model.c_n,
            h1=model.magnetizations[0],
            h2=model.magnetizations[1],
            k=model._linear_k[0],
            b_x=f.b_x,
            eps=f.eps,
            omega=f.omega,
        )
    return GenericShapeDynamics(model)


def straight_state_eigenvalues(dyn) -> np.ndarray | None:
    """Eigenvalues (P, n) of the linearisation about the straight, aligned state ``a = 0`` in the
    constant field (``B = (b_x, 0)``): eq. (5) holds iff all have negative real part. ``None``
    when the field is not the paper's (no straight equilibrium to test)."""
    if isinstance(dyn, GenericShapeDynamics) and dyn.model is not None:
        f = dyn.model.field
        if not (isinstance(f, OscillatingField) and f.phase == 0.0 and f.rotation == 0.0):
            return None
    zero = np.zeros((dyn.size, 1, dyn.n))
    jac = _shape_jacobian(dyn, np.zeros((dyn.size, 1)), zero)[3][:, 0]
    return np.linalg.eigvals(jac), jac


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
    floquet_steps: int | None = None,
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
    floquet_steps
        Magnus steps for the monodromy matrix (default ``max(4 M, 64)``).

    Returns
    -------
    PeriodicOrbit
        Per point ``X, Y, V``, the orbit, ``n_harmonics``, Floquet multipliers and a status:
        ``SUCCESS``, ``UNSTABLE_PARAMETERS`` (eq. 5 violated: no orbit computed),
        ``UNSTABLE_ORBIT``, ``NOT_CONVERGED``, ``DIVERGED`` or ``NON_FINITE``; ``X`` is NaN
        exactly where the status is not ``SUCCESS``.
    """
    tail_tol = check.in_range("tail_tol", tail_tol, 1e-16, 1e-2)
    newton_tol = check.in_range("newton_tol", newton_tol, 1e-16, 1e-3)
    if not isinstance(max_iter, int | np.integer) or max_iter < 1:
        raise ParameterError("max_iter", max_iter, "an integer >= 1")
    if n_harmonics is not None:
        if not isinstance(n_harmonics, int | np.integer) or n_harmonics < 1:
            raise ParameterError("n_harmonics", n_harmonics, "an integer >= 1")
        levels = (int(n_harmonics),)
    else:
        if not isinstance(max_harmonics, int | np.integer) or max_harmonics < HARMONIC_LEVELS[0]:
            raise ParameterError("max_harmonics", max_harmonics, f">= {HARMONIC_LEVELS[0]}")
        levels = tuple(k for k in HARMONIC_LEVELS if k <= max_harmonics)
    dyn = shape_dynamics(model, fast=fast)
    batch_shape = model.batch_shape
    P, n = dyn.size, dyn.n
    k_max = levels[-1]
    omega = dyn.omega
    period = 2 * np.pi / omega

    status = np.full(P, SolverStatus.NOT_CONVERGED, dtype=object)
    coeffs = np.zeros((P, k_max + 1, n), dtype=complex)
    nh = np.zeros(P, dtype=int)
    tail = np.full(P, np.nan)
    iters = np.zeros(P, dtype=int)
    resid = np.full(P, np.nan)
    X = np.full(P, np.nan)
    Y = np.full(P, np.nan)
    mult = np.full((P, n), np.nan + 0j)
    nfev = 0

    lin = straight_state_eigenvalues(dyn)
    if lin is not None:
        eigs, a0_jac = lin
        scale = np.max(np.abs(eigs), axis=-1)
        unstable = np.max(eigs.real, axis=-1) >= -1e-12 * np.maximum(scale, 1.0)
    else:
        unstable = np.zeros(P, dtype=bool)
        a0_jac = _shape_jacobian(dyn, np.zeros((P, 1)), np.zeros((P, 1, n)))[3][:, 0]
    nfev += P * (n + 1)
    status[unstable] = SolverStatus.UNSTABLE_PARAMETERS

    guess_nodes: np.ndarray | None = None
    if guess is not None:
        gc = np.asarray(guess.coefficients).reshape((-1,) + guess.coefficients.shape[-2:])
        if gc.shape[0] != P or gc.shape[-1] != n:
            raise ParameterError("guess", gc.shape, f"an orbit of the same batch ({P} points)")
        guess_nodes = gc

    todo = np.flatnonzero(~unstable)
    a_final: dict[int, np.ndarray] = {}
    prev_nodes = np.zeros((0, 1, n))
    for li, k in enumerate(levels):
        if todo.size == 0:
            break
        m = 2 * k + 1
        sub = dyn.subset(todo)
        if li == 0:
            if guess_nodes is not None:
                gcs = guess_nodes[todo]
                kk = min(gcs.shape[1] - 1, k)
                c = np.zeros((todo.size, k + 1, n), dtype=complex)
                c[:, : kk + 1] = gcs[:, : kk + 1]
                a0 = np.fft.irfft(c * m, n=m, axis=1)
            else:
                a0 = _linear_guess(sub, m, a0_jac[todo])
        else:
            a0 = _resample(prev_nodes, m)
        a, st, it, rs, nf = _newton(sub, a0, max_iter=max_iter, tol=newton_tol)
        nfev += nf
        batched = isinstance(dyn, TwoLinkShapeDynamics) or dyn.model is None
        if continuation and li == 0 and batched:
            fail = np.flatnonzero(st != SolverStatus.SUCCESS)
            if fail.size:
                a_c, st_c, it_c, rs_c, nf_c = _continuation(
                    sub.subset(fail), m, a0_jac[todo[fail]], max_iter, newton_tol
                )
                nfev += nf_c
                a[fail], st[fail], it[fail], rs[fail] = a_c, st_c, it_c, rs_c
        ok = st == SolverStatus.SUCCESS
        tl = np.full(todo.size, np.inf)
        tl[ok] = _spectral_tail(a[ok])
        last = li == len(levels) - 1
        accept = ok & ((tl <= tail_tol) | last)
        idx = todo[accept]
        for j, i in zip(np.flatnonzero(accept), idx, strict=True):
            a_final[int(i)] = a[j]
        nh[idx] = k
        tail[idx] = tl[accept]
        iters[todo] = it
        resid[todo] = rs
        status[todo] = st
        status[idx] = SolverStatus.SUCCESS
        if last and n_harmonics is None:
            # accepted at the finest level but the tail is still too large: not converged
            coarse = idx[tl[accept] > tail_tol]
            status[coarse] = SolverStatus.NOT_CONVERGED
        # points that converged with too large a tail go up a level from their orbit; points
        # that failed go up from the linear guess interpolated (the finer grid may resolve them)
        up = ~accept
        prev_nodes = np.where(ok[up, None, None], a[up], 0.0)
        failed_up = ~ok[up]
        if np.any(failed_up):
            prev_nodes[failed_up] = _linear_guess(
                dyn.subset(todo[up][failed_up]), m, a0_jac[todo[up][failed_up]]
            )
        todo = todo[up]

    # ------------------------------------------------------------ drift and Floquet multipliers
    by_level: dict[int, list[int]] = {}
    for i in a_final:
        by_level.setdefault(int(nh[i]), []).append(i)
    for k, pts in by_level.items():
        pts_a = np.array(sorted(pts))
        m = 2 * k + 1
        a = np.stack([a_final[int(i)] for i in pts_a])
        sub = dyn.subset(pts_a)
        s = np.broadcast_to(2 * np.pi * np.arange(m) / m, (pts_a.size, m))
        f, xd, yd, jac = _shape_jacobian(sub, s, a)
        nfev += pts_a.size * m * (n + 1)
        X[pts_a] = period[pts_a] * np.mean(xd, axis=1)
        Y[pts_a] = period[pts_a] * np.mean(yd, axis=1)
        c = np.fft.rfft(a, axis=1) / m
        coeffs[pts_a, : k + 1] = c
        steps = floquet_steps if floquet_steps is not None else max(4 * m, 64)
        phi = _monodromy(jac, sub.omega, steps)
        with np.errstate(invalid="ignore", over="ignore"):
            mu = np.linalg.eigvals(phi)
        order = np.argsort(-np.abs(mu), axis=-1)
        mu = np.take_along_axis(mu, order, axis=-1)
        mult[pts_a] = mu
        finite = np.all(np.isfinite(mu), axis=-1) & np.isfinite(X[pts_a])
        bad = pts_a[~finite]
        status[bad] = SolverStatus.NON_FINITE
        unst = pts_a[finite & (np.abs(mu[:, 0]) >= 1.0)]
        status[unst] = SolverStatus.UNSTABLE_ORBIT
    failed = np.array([not s.ok for s in status])
    X[failed] = np.nan
    Y[failed] = np.nan
    V = X / period

    def shaped(arr: np.ndarray, extra: tuple[int, ...] = ()) -> np.ndarray:
        out = arr.reshape(batch_shape + extra)
        return out[()] if out.ndim == 0 else out

    return PeriodicOrbit(
        X=shaped(X),
        Y=shaped(Y),
        V=shaped(V),
        period=shaped(period),
        coefficients=coeffs.reshape(batch_shape + coeffs.shape[1:]),
        n_harmonics=shaped(nh),
        spectral_tail=shaped(tail),
        floquet_multipliers=mult.reshape(batch_shape + (n,)),
        status=shaped(status),
        iterations=shaped(iters),
        residual=shaped(resid),
        nfev=int(nfev),
    )


def _continuation(dyn, m: int, a0_jac: np.ndarray, max_iter: int, tol: float):
    """Newton by continuation in ``eps`` (``eps/4, eps/2, 3 eps/4, eps``) for failed points."""
    eps_full = dyn.p["eps"] if hasattr(dyn, "p") else dyn.params["eps"]
    a = None
    nfev = 0
    prev = 1.0
    for frac in (0.25, 0.5, 0.75, 1.0):
        d = dyn.with_eps(eps_full * frac)
        a0 = _linear_guess(d, m, a0_jac) if a is None else a * (frac / prev)
        a, st, it, rs, nf = _newton(d, a0, max_iter=max_iter, tol=tol)
        nfev += nf
        prev = frac
        a = np.where((st == SolverStatus.SUCCESS)[:, None, None], a, a0)
    return a, st, it, rs, nfev


def raise_for_status(orbit: PeriodicOrbit) -> None:
    """Raise :class:`NumericalError` when any point of ``orbit`` failed (message says why)."""
    if orbit.all_ok:
        return
    flat = np.asarray(orbit.status, dtype=object).ravel()
    first = next(s for s in flat if not s.ok)
    raise NumericalError(f"periodic solver: {orbit.summary()}", first)
