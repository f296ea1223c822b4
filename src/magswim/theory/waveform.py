"""Leading-order speed of the two-link swimmer in an arbitrary periodic field waveform.

Field ``B = b_x (1 + u(t), w(t))`` with ``w(t) = sum_n (c_n cos(n omega t) + s_n sin(n omega t))``
(and ``u`` likewise), every coefficient small (units of ``b_x``). At leading order the mean speed
is a **diagonal quadratic form** in the coefficients of ``b_y``:

    V/(l/t_m) = sum_n (c_n^2 + s_n^2) g(n omega),    g(nu) = V_norm(nu) = nu^2 (1 - beta) D/Psi(nu),

so each harmonic contributes what a sinusoid of the same amplitude at the frequency ``n omega``
gives (eq. 8 at ``n omega``), and the oscillation ``u`` of ``b_x`` does not contribute at this
order. (It does at the next, ``O(eps^3)``: the symmetry ``y, theta, phi, b_y -> -y, -theta,
-phi, -b_y`` that removes the odd orders for a constant ``b_x`` does not act on ``u``; the tests
measure that order.)

Derivation (:func:`derive_quadratic_form`, SymPy, from the model's own equations; the tests
compare it with this NumPy form):

1. expand the resistive-force equations (:func:`magswim.theory.symbolic.rft_equations`) about the
   straight state with ``theta = eps Theta``, ``phi = eps Phi``, ``B = (1 + eps U, eps W)`` and
   solve order by order: the first-order shape rates are ``A (Theta, Phi) + b W`` (eq. 4) with
   **no** ``U`` term (a ``b_x`` oscillation only multiplies the ``O(eps)`` angles), and the
   second-order ``x`` rate is a quadratic form ``q(Theta, Phi, W, U)`` (eq. 6) -- the derivation
   shows it has no ``U`` terms either;
2. by linearity the first-order orbit is the sum of the responses to each harmonic, ``(Theta,
   Phi) = Re(Z_n e^{i n omega t})`` with ``Z_n = (i n omega - A)^-1 b w_n`` and ``w_n = c_n - i
   s_n``;
3. the mean over a period of ``q`` of a sum of harmonics is the sum of the per-harmonic means:
   a cross term between harmonics ``n != m`` oscillates as ``e^{i (n +- m) omega t}`` and averages
   to zero. The per-harmonic mean ``(1/2) Re(v_n^H Q v_n)`` (``v_n = (Z_n, w_n, u_n)``, ``Q`` the
   symmetric matrix of ``q``) is derived symbolically and factors as ``(c_n^2 + s_n^2)
   g(n omega)`` (time-shift invariance: only the amplitude of each harmonic matters).

Consequences used by :mod:`magswim.design.waveform`: under an RMS limit
``sum_n (c_n^2 + s_n^2) <= eps^2`` the optimum puts everything in one harmonic whose frequency
``n omega`` maximises ``g`` (``omega_v``, eq. 10); under a peak limit ``max_t |b_y| <= eps``
the quadratic form is maximised over a polytope (a convex function: the optimum is on its
boundary), which gives flattened, square-like waveforms.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from magswim import _validation as check
from magswim.theory import leading_order


def harmonic_weights(
    *, alpha: float, beta: float, omega: float | np.ndarray, harmonics: int
) -> np.ndarray:
    """Weights ``g(n omega)``, ``n = 1..harmonics`` (shape ``np.shape(omega) + (H,)``) of the
    leading-order quadratic form ``V/(l/t_m) = sum_n (c_n^2 + s_n^2) g(n omega)``; ``g`` is
    :func:`magswim.theory.V_norm` (eq. 8). ``alpha, beta`` must be inside the stable region."""
    h = check.integer("harmonics", harmonics, minimum=1)
    w = check.finite_array("omega", omega, positive_only=True)
    nu = w[..., None] * np.arange(1, h + 1)
    return np.asarray(leading_order.V_norm(alpha=alpha, beta=beta, omega=nu))


def leading_order_speed(
    *,
    alpha: float,
    beta: float,
    omega: float,
    by_cos: object,
    by_sin: object,
) -> float:
    """Leading-order mean speed ``V/(l/t_m)`` of the two-link swimmer in ``b_y = b_x sum_n (c_n
    cos n omega t + s_n sin n omega t)`` (coefficients in units of ``b_x``; ``b_x`` constant or
    oscillating, which does not matter at this order).

    Examples
    --------
    >>> import numpy as np
    >>> from magswim.theory.waveform import leading_order_speed
    >>> from magswim import theory
    >>> v = leading_order_speed(alpha=5.0, beta=0.0, omega=np.sqrt(5), by_cos=[0], by_sin=[0.4])
    >>> round(v / 0.4**2, 6) == round(theory.V_max_norm(alpha=5.0, beta=0.0), 6)
    True
    """
    c = np.atleast_1d(np.asarray(by_cos, dtype=float))
    s = np.atleast_1d(np.asarray(by_sin, dtype=float))
    h = max(c.size, s.size)
    c = np.pad(c, (0, h - c.size))
    s = np.pad(s, (0, h - s.size))
    g = harmonic_weights(alpha=alpha, beta=beta, omega=omega, harmonics=h)
    return float(np.sum((c**2 + s**2) * g))


def best_single_harmonic_frequency(*, alpha: float, beta: float) -> float:
    """Frequency ``nu`` [1/t_m] of the harmonic that maximises ``g`` (``omega_v = sqrt(D)``,
    eq. 10): the leading-order optimum under an RMS limit is one harmonic at this frequency."""
    return float(leading_order.omega_v(alpha=alpha, beta=beta))


@dataclass(frozen=True)
class WaveformQuadraticForm:
    """The SymPy derivation of the leading-order quadratic form (see the module docstring).

    Attributes
    ----------
    weight
        ``g(nu)``: the mean ``x`` speed per unit ``c^2 + s^2`` of one harmonic of ``b_y`` at the
        frequency ``nu`` (symbol :data:`nu`), rational in ``nu, alpha, beta``.
    per_harmonic_mean
        The derived mean ``(1/2) Re(v^H Q v)`` of one harmonic in ``c, s`` (of ``b_y``) and
        ``cu, su`` (of ``b_x``).
    remainder
        ``per_harmonic_mean - (c^2 + s^2) weight``, simplified: zero.
    first_order_bx
        The coefficients of ``U`` in the first-order shape rates: zero.
    second_order_bx
        The ``U`` terms of the second-order ``x`` rate: zero.
    linear_matrix, forcing
        ``A`` and ``b`` of the first-order rates ``A (Theta, Phi) + b W`` (eq. 4).
    x_rate
        The second-order ``x`` rate ``q(Theta, Phi, W, U)`` (eq. 6 with ``W`` for ``sin``).
    """

    weight: object
    per_harmonic_mean: object
    remainder: object
    first_order_bx: object
    second_order_bx: object
    linear_matrix: object
    forcing: object
    x_rate: object


def derive_quadratic_form() -> WaveformQuadraticForm:
    """Derive the leading-order quadratic form with SymPy (about a second; imports SymPy).

    See the module docstring for the steps. The frequency of the harmonic is the symbol
    ``nu`` (positive), the coefficients ``c, s`` (``b_y``) and ``cu, su`` (``b_x``).
    """
    import sympy as sp

    from magswim.theory import symbolic as sym

    eqs = sym.rft_equations()
    e, th, ph = sym.eps, sym.Theta, sym.Phi
    u, w = sp.symbols("U W", real=True)
    subs = {sym.theta: e * th, sym.phi: e * ph, sym.B_x: 1 + e * u, sym.B_y: e * w}
    order = 2
    r_terms = [sp.zeros(4, 4) for _ in range(order + 1)]
    f_terms = [sp.zeros(4, 1) for _ in range(order + 1)]
    for i in range(4):
        for j in range(4):
            cs = sym._eps_coefficients(sym._taylor_trig(eqs.R[i, j].subs(subs), order), order)
            for n in range(order + 1):
                r_terms[n][i, j] = cs[n]
        cs = sym._eps_coefficients(sym._taylor_trig(eqs.F[i].subs(subs), order), order)
        for n in range(order + 1):
            f_terms[n][i] = cs[n]
    r0_inv = r_terms[0].inv()
    f1 = (r0_inv * f_terms[1]).applyfunc(sp.expand)
    f2 = (r0_inv * (f_terms[2] - r_terms[1] * f1)).applyfunc(sp.expand)
    ang = f1[2:, 0]
    A = ang.jacobian(sp.Matrix([th, ph])).applyfunc(sp.expand)
    b = ang.jacobian(sp.Matrix([w])).applyfunc(sp.expand)
    first_bx = ang.jacobian(sp.Matrix([u])).applyfunc(sp.expand)
    q = sp.expand(f2[0])
    second_bx = sp.expand(q - q.subs(u, 0))
    # one harmonic at frequency nu: W = Re(wn e^{i nu t}), U = Re(un e^{i nu t})
    nu = sp.Symbol("nu", positive=True)
    c, s, cu, su = sp.symbols("c s c_u s_u", real=True)
    wn, un = c - sp.I * s, cu - sp.I * su
    m = sp.I * nu * sp.eye(2) - A
    det = sp.expand(m.det())
    z_num = (m.adjugate() * b * wn).applyfunc(sp.expand)  # Z = z_num/det
    # v = (Z, wn, un); the mean of q(Re(v e^{i nu t})) is (1/2) Re(v^H Q v), Q = Hessian/2
    variables = [th, ph, w, u]
    hess = sp.hessian(q, variables) / 2
    det_c = sp.expand(det.subs(sp.I, -sp.I))
    v = sp.Matrix([z_num[0], z_num[1], wn * det, un * det])  # v det
    vc = v.applyfunc(lambda x: sp.expand(x.subs(sp.I, -sp.I)))  # every symbol is real
    quad = sp.expand((vc.T * hess * v)[0, 0])
    denom = sp.expand(det * det_c)
    mean = sp.cancel(sp.re(quad) / (2 * denom))
    mean = sp.factor(mean)
    weight = sp.factor(sp.cancel(mean.subs({c: 1, s: 0, cu: 0, su: 0})))
    remainder = sp.simplify(mean - (c**2 + s**2) * weight)
    return WaveformQuadraticForm(
        weight=weight,
        per_harmonic_mean=mean,
        remainder=remainder,
        first_order_bx=first_bx,
        second_order_bx=second_bx,
        linear_matrix=A,
        forcing=b,
        x_rate=q,
    )


__all__ = [
    "WaveformQuadraticForm",
    "best_single_harmonic_frequency",
    "derive_quadratic_form",
    "harmonic_weights",
    "leading_order_speed",
]
