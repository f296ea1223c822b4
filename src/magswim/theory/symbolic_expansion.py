"""The SymPy derivation of the two-link equations and their expansion (paper, eqs. 1-8).

Part of :mod:`magswim.theory.symbolic` (which re-exports every name; import that).

This module builds the resistive-force-theory equations of motion (paper, eqs. 1-3) with SymPy
**on its own** (it does not call the numeric core of :mod:`magswim.model.equations`) and expands
them for a small field oscillation ``B = b_x (1, eps sin(omega t))``.

Construction (:func:`rft_equations`). Coordinates ``q = (x, y, theta, phi)``; link 1 (the rear
link) has centre ``r_1 = (x, y)`` and tangent ``t_1 = (cos theta, sin theta)``; the chain extends
along ``+t_1``, so link 2's centre is ``r_2 = r_1 + (l/2) t_1 + (l/2) t_2`` with ``t_2`` at angle
``theta + phi``. With ``u_i = J_i qdot`` (``J_i = d r_i/d q``) and link angular velocities
``w = G qdot``, the virtual-work (generalised force) balance of eq. (1) is

    R(q) qdot = F(q, B),   R = sum_i l J_i^T (c_t t_i t_i^T + c_n n_i n_i^T) J_i
                                 + (c_n l^3/12) G^T G,
    F = G^T (tau_1, tau_2) + (0, 0, 0, -k phi),   tau_i = h_i z.(t_i x B).

Expansion (:func:`expanded_vector_field`). Put ``theta = eps Theta``, ``phi = eps Phi`` and
``B = (1, eps S)`` (``S = sin(omega t)``), Taylor-expand the entries of ``R`` and ``F`` in the
bookkeeping parameter ``eps`` and solve ``R qdot = F`` order by order:
``R_0 f_n = F_n - sum_{k=1}^{n-1} R_k f_{n-k}``. The unknown velocities enter linearly, so this
needs only the inverse of the constant matrix ``R_0`` and is much faster than solving the trig
system. ``f_n(Theta, Phi, S)`` is the homogeneous degree-``n`` part of ``qdot`` and the
perturbation series ``q = eps q_1 + eps^2 q_2 + ...`` obeys

* order 1: ``d/dt (theta_1, phi_1) = A (theta_1, phi_1) + b sin(omega t)`` (eq. 4), ``x_1' = 0``;
* order 2: ``x_2' = f_2,x(theta_1, phi_1, sin omega t)`` (eq. 6); the angles have no
  even-order terms (the equations are odd under ``y, theta, phi, B_y -> -y, -theta, -phi, -B_y``),
  hence ``x_3' = 0``.

Units: magswim's dimensionless system ``l = t_m = b_x = h2 = 1`` (``c_t = 3/4, c_n = 3/2,
k = alpha/16, h1 = beta``); :func:`time_scales` derives ``t_m`` and ``t_k`` in general symbols,
which justifies that choice. Every expensive derivation is cached with
:func:`functools.lru_cache` (the order-4 expansion takes a few seconds once per process).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from magswim import _validation as check

#: Design parameters ``alpha = t_m/t_k`` and ``beta = h1/h2``, and the normalised frequency.
alpha, beta = sp.symbols("alpha beta", real=True)
omega = sp.Symbol("omega", positive=True)
#: Bookkeeping amplitude parameter of the expansion.
eps = sp.Symbol("epsilon", positive=True)
#: Normalised time (units of ``t_m``).
t = sp.Symbol("t", real=True)
#: Scaled first-order coordinates ``theta = eps Theta, phi = eps Phi`` and ``S = sin(omega t)``.
Theta, Phi, S = sp.symbols("Theta Phi S", real=True)
#: Configuration symbols of the full nonlinear equations.
x, y, theta, phi = sp.symbols("x y theta phi", real=True)
#: Field components ``B = (B_x, B_y)``.
B_x, B_y = sp.symbols("B_x B_y", real=True)

#: Maximum order of :func:`expanded_vector_field` that is supported.
MAX_ORDER = 6


@dataclass(frozen=True)
class Equations:
    """Symbolic equations of motion ``R(q) qdot = F(q, B)`` of the two-link swimmer.

    Attributes
    ----------
    R
        4x4 resistance matrix (function of ``theta, phi``).
    F
        Generalised forces, 4x1 (function of ``theta, phi, B_x, B_y``).
    q
        The coordinates ``(x, y, theta, phi)``.
    """

    R: sp.Matrix
    F: sp.Matrix
    q: sp.Matrix


def rft_equations(
    *,
    l: sp.Expr | float = 1,
    c_t: sp.Expr | float | None = None,
    c_n: sp.Expr | float | None = None,
    k: sp.Expr | float | None = None,
    h1: sp.Expr | float | None = None,
    h2: sp.Expr | float = 1,
) -> Equations:
    """Build ``R(q)`` and ``F(q, B)`` from resistive force theory (paper, eqs. 1-3).

    Defaults are magswim's dimensionless units: ``l = 1, c_t = 3/4, c_n = 2 c_t, k = alpha/16,
    h1 = beta, h2 = 1`` (``b_x`` enters through ``B_x``). Any argument may be a SymPy symbol.
    """
    c_t = sp.Rational(3, 4) if c_t is None else c_t
    c_n = 2 * c_t if c_n is None else c_n
    k = alpha / 16 if k is None else k
    h1 = beta if h1 is None else h1
    q = sp.Matrix([x, y, theta, phi])
    angles = (theta, theta + phi)
    tang = [sp.Matrix([sp.cos(a), sp.sin(a)]) for a in angles]
    norm = [sp.Matrix([-sp.sin(a), sp.cos(a)]) for a in angles]
    r1 = sp.Matrix([x, y])
    r2 = r1 + l / sp.Integer(2) * tang[0] + l / sp.Integer(2) * tang[1]
    jac = [r1.jacobian(q), r2.jacobian(q)]
    G = sp.Matrix([[0, 0, 1, 0], [0, 0, 1, 1]])
    R = sp.zeros(4, 4)
    for i in range(2):
        Ji, ti, ni, gi = jac[i], tang[i], norm[i], G[i, :]
        R += l * (c_t * Ji.T * ti * ti.T * Ji + c_n * Ji.T * ni * ni.T * Ji)
        R += c_n * l**3 / 12 * gi.T * gi
    R = R.applyfunc(sp.expand)
    tau = sp.Matrix([h * (tv[0] * B_y - tv[1] * B_x) for h, tv in zip((h1, h2), tang, strict=True)])
    F = G.T * tau + sp.Matrix([0, 0, 0, -k * phi])
    return Equations(R=R, F=F, q=q)


def _taylor_trig(expr: sp.Expr, order: int) -> sp.Expr:
    """Replace ``sin``/``cos`` by their Maclaurin polynomials up to degree ``order``."""

    def sin_poly(a: sp.Expr) -> sp.Expr:
        return sum(
            (-1) ** j * a ** (2 * j + 1) / sp.factorial(2 * j + 1) for j in range((order + 1) // 2)
        )

    def cos_poly(a: sp.Expr) -> sp.Expr:
        return sum((-1) ** j * a ** (2 * j) / sp.factorial(2 * j) for j in range(order // 2 + 1))

    return expr.replace(sp.sin, sin_poly).replace(sp.cos, cos_poly)


def _eps_coefficients(expr: sp.Expr, order: int) -> list[sp.Expr]:
    """Coefficients of ``eps^0 .. eps^order`` of a polynomial in ``eps``."""
    poly = sp.Poly(sp.expand(expr), eps)
    return [sp.expand(poly.coeff_monomial(eps**n)) for n in range(order + 1)]


@cache
def expanded_vector_field(order: int = 2) -> tuple[sp.Matrix, ...]:
    """Homogeneous parts ``f_1 .. f_order`` of ``qdot = f(eps Theta, eps Phi, eps S)``.

    Returns a tuple whose entry ``n-1`` is the 4x1 matrix ``f_n`` (polynomials of degree ``n`` in
    ``Theta, Phi, S`` with coefficients in ``alpha, beta``), in normalised time. Cached.
    """
    order = check.integer("order", order, minimum=1, maximum=MAX_ORDER)
    eqs = rft_equations()
    subs = {theta: eps * Theta, phi: eps * Phi, B_x: 1, B_y: eps * S}
    R_terms = [sp.zeros(4, 4) for _ in range(order + 1)]
    F_terms = [sp.zeros(4, 1) for _ in range(order + 1)]
    for i in range(4):
        for j in range(4):
            coeffs = _eps_coefficients(_taylor_trig(eqs.R[i, j].subs(subs), order), order)
            for n in range(order + 1):
                R_terms[n][i, j] = coeffs[n]
        coeffs = _eps_coefficients(_taylor_trig(eqs.F[i].subs(subs), order), order)
        for n in range(order + 1):
            F_terms[n][i] = coeffs[n]
    R0_inv = R_terms[0].inv()
    if any(sp.simplify(c) != 0 for c in F_terms[0]):  # pragma: no cover - structural check
        raise AssertionError("the straight state at rest is not an equilibrium")
    f: list[sp.Matrix] = []
    for n in range(1, order + 1):
        rhs = F_terms[n]
        for k in range(1, n):
            rhs = rhs - R_terms[k] * f[n - k - 1]
        f.append((R0_inv * rhs).applyfunc(sp.expand))
    return tuple(f)


# ----------------------------------------------------------------------------- first order
@cache
def linear_system() -> tuple[sp.Matrix, sp.Matrix]:
    """The first-order system of eq. (4): ``(A, b)`` with ``q1' = A q1 + b sin(omega t)``.

    ``q1 = (theta_1, phi_1)``; ``A`` is 2x2 and ``b`` 2x1, entries polynomial in ``alpha, beta``.
    """
    f1 = expanded_vector_field(1)[0]
    ang = f1[2:, 0]
    A = ang.jacobian(sp.Matrix([Theta, Phi])).applyfunc(sp.expand)
    b = ang.jacobian(sp.Matrix([S])).applyfunc(sp.expand)
    return A, b


def first_order_translation() -> sp.Matrix:
    """``(x_1', y_1')`` in terms of ``Theta, Phi, S``: the text before eq. (6) says ``x_1' = 0``."""
    return expanded_vector_field(1)[0][:2, 0]


@cache
def trace_det() -> tuple[sp.Expr, sp.Expr]:
    """Trace ``T_A`` and determinant ``D_A`` of the eq.-(4) matrix ``A``."""
    A, _ = linear_system()
    return sp.expand(A.trace()), sp.expand(A.det())


@cache
def stability_conditions() -> tuple[sp.Expr, sp.Expr]:
    """Expressions that must both be positive for ``Re(lambda_{1,2}) < 0`` (eq. 5).

    For a real 2x2 matrix the Routh-Hurwitz conditions are ``-tr A > 0`` and ``det A > 0``; the
    function returns ``(-tr A, det A)`` expanded.
    """
    tr, det = trace_det()
    return sp.expand(-tr), det


@cache
def eigenvalues() -> tuple[sp.Expr, sp.Expr]:
    """Eigenvalues ``lambda_{1,2} = tr/2 +- sqrt(tr^2/4 - det)`` of the eq.-(4) matrix."""
    lam = sp.Symbol("lambda")
    A, _ = linear_system()
    roots = sp.solve(sp.expand((A - lam * sp.eye(2)).det()), lam)
    return tuple(roots)  # type: ignore[return-value]


@cache
def first_order_steady_state_parts() -> tuple[sp.Matrix, sp.Matrix, sp.Expr]:
    """Periodic solution of eq. (4) as polynomials: ``q1 = (a_n sin + c_n cos)/den``.

    With ``M = i omega I - A``, the complex amplitude of ``q1 = Im(Z e^{i omega t})`` is
    ``Z = M^{-1} b = adj(M) b conj(det M)/|det M|^2``; ``a_n = Re``, ``c_n = Im`` of the numerator
    and ``den = |det M|^2`` (all polynomials in ``omega, alpha, beta``).
    """
    A, b = linear_system()
    M = sp.I * omega * sp.eye(2) - A
    det = sp.expand(M.det())
    det_conj = sp.expand(det.subs(sp.I, -sp.I))
    num = (M.adjugate() * b * det_conj).applyfunc(sp.expand)
    parts = [num[i].as_real_imag() for i in range(2)]
    a_n = sp.Matrix([sp.expand(p[0]) for p in parts])
    c_n = sp.Matrix([sp.expand(p[1]) for p in parts])
    den = sp.expand(det * det_conj)
    return a_n, c_n, den


@cache
def first_order_steady_state() -> tuple[sp.Matrix, sp.Matrix]:
    """Periodic solution ``q1 = a sin(omega t) + c cos(omega t)`` of eq. (4): returns ``(a, c)``.

    It satisfies ``omega a = A c`` (``cos`` terms) and ``-omega c = A a + b`` (``sin`` terms).
    """
    a_n, c_n, den = first_order_steady_state_parts()
    return (
        a_n.applyfunc(lambda e: sp.factor(e / den)),
        c_n.applyfunc(lambda e: sp.factor(e / den)),
    )


@cache
def x2_rate() -> sp.Expr:
    """Second-order x dynamics ``x_2' = f_2,x(theta_1, phi_1, sin(omega t))`` (eq. 6, ``l = 1``).

    A quadratic form in ``Theta`` (``theta_1``), ``Phi`` (``phi_1``) and ``S`` (``sin omega t``).
    """
    return sp.expand(expanded_vector_field(2)[1][0])


def second_order_angles() -> sp.Matrix:
    """``f_2`` for ``(theta, phi)``: zero, so ``theta_2 = phi_2 = 0`` and ``x_3' = 0``."""
    return expanded_vector_field(2)[1][2:, 0]


@dataclass(frozen=True)
class SteadyStateX2:
    """Steady state of eq. (7): ``x_2(t) = A sin(2 omega t + varphi) + V t`` (plus a constant).

    Attributes
    ----------
    V
        Mean speed (coefficient of ``eps^2``, units ``l/t_m``), rational in ``omega, alpha,
        beta``.
    P, Q
        ``x_2' - V = P cos(2 omega t) + Q sin(2 omega t)``.
    amplitude_squared
        ``A^2 = (P^2 + Q^2)/(4 omega^2)``.
    remainder
        ``x_2'`` minus ``V + P cos 2 omega t + Q sin 2 omega t`` after simplification: zero, which
        shows that no other harmonics occur.
    """

    V: sp.Expr
    P: sp.Expr
    Q: sp.Expr
    amplitude_squared: sp.Expr
    remainder: sp.Expr


@cache
def x2_steady_state() -> SteadyStateX2:
    """Substitute the periodic first-order solution into eq. (6) and integrate (eq. 7)."""
    a_n, c_n, den = first_order_steady_state_parts()
    s, co = sp.symbols("s_w c_w")  # sin(omega t), cos(omega t)
    # eq. (6) is a homogeneous quadratic in (Theta, Phi, S), so
    # rate(a_n s + c_n c, ..., den s) / den^2 is x_2' with q1 substituted
    q1 = a_n * s + c_n * co
    rate = sp.expand(x2_rate().subs({Theta: q1[0], Phi: q1[1], S: den * s}, simultaneous=True))
    poly = sp.Poly(rate, s, co)
    if poly.total_degree() != 2 or not poly.is_homogeneous:  # pragma: no cover
        raise AssertionError("eq. (6) is not a homogeneous quadratic")
    # s^2 = (1 - cos 2wt)/2, c^2 = (1 + cos 2wt)/2, s c = sin(2wt)/2
    css = poly.coeff_monomial(s**2)
    ccc = poly.coeff_monomial(co**2)
    csc = poly.coeff_monomial(s * co)
    den2 = sp.expand(den**2)
    V = sp.factor(sp.cancel((css + ccc) / (2 * den2)))
    P = sp.factor(sp.cancel((ccc - css) / (2 * den2)))
    Q = sp.factor(sp.cancel(csc / (2 * den2)))
    rebuilt = den2 * (V * (s**2 + co**2) + P * (co**2 - s**2) + Q * 2 * s * co)
    remainder = sp.expand(sp.cancel(rate - rebuilt))
    amp2 = sp.factor(sp.cancel((P**2 + Q**2) / (4 * omega**2)))
    return SteadyStateX2(V=V, P=P, Q=Q, amplitude_squared=amp2, remainder=remainder)


# ----------------------------------------------------------------------------- eq. (8)
@cache
def speed() -> sp.Expr:
    """Leading-order mean speed ``V/(eps^2 l/t_m)`` as a function of ``omega, alpha, beta``."""
    return x2_steady_state().V


@cache
def displacement() -> sp.Expr:
    """Leading-order displacement per cycle ``X/(eps^2 l) = 2 pi V/omega`` (eq. 8)."""
    return sp.factor(sp.cancel(2 * sp.pi * speed() / omega))


@cache
def speed_parts() -> tuple[sp.Expr, sp.Expr]:
    """``(N, Psi)`` with ``V = N/Psi``, ``Psi`` monic quartic in ``omega`` (eq. 8)."""
    num, den = sp.fraction(sp.cancel(speed()))
    den_poly = sp.Poly(den, omega)
    lead = den_poly.LC()
    return sp.factor(sp.cancel(num / lead)), sp.expand(sp.cancel(den / lead))


__all__ = [
    "B_x",
    "B_y",
    "Equations",
    "MAX_ORDER",
    "Phi",
    "S",
    "S",
    "SteadyStateX2",
    "Theta",
    "alpha",
    "beta",
    "displacement",
    "eigenvalues",
    "eps",
    "expanded_vector_field",
    "first_order_steady_state",
    "first_order_steady_state_parts",
    "first_order_translation",
    "linear_system",
    "omega",
    "phi",
    "rft_equations",
    "second_order_angles",
    "speed",
    "speed_parts",
    "stability_conditions",
    "t",
    "theta",
    "trace_det",
    "x",
    "x2_rate",
    "x2_steady_state",
    "y",
]
