"""The paper's displacement bound ``X* ~ 0.31 eps^2 L`` (Table I) checked over every design.

The paper states ``X* ~ 0.31 eps^2 L`` (``L = 2 l``) as the model's upper bound of the maximal
displacement per cycle; it is the case I limit ``lim_{alpha -> 0} X(omega_x)/(eps^2 l) = pi/5``
(text before Fig. 3). Here the supremum of the leading-order ``X(omega_x)/(eps^2 l)``
(:func:`magswim.theory.X_max_norm`, eqs. 8-9) is taken over the **whole** stable region of eq. (5):

* numerically (:func:`leading_order_supremum`): a grid over ``(alpha, beta)`` and a bounded
  optimiser in the coordinates ``(log D, beta)``, ``D = alpha + 16 beta + alpha beta``;
* in closed form (:func:`symbolic_supremum`, SymPy, from the symbolic eq. (8) of
  :mod:`magswim.theory.symbolic`): with ``alpha = (D - 16 beta)/(1 + beta)`` and ``omega = c D``
  the limit ``D -> 0+`` of ``X/(eps^2 l)`` is ``2 pi c (1 - beta)(1 + beta)^2/((1 + beta)^2 +
  c^2 (5 beta^2 - 6 beta + 5)^2)``; its maximum over ``c`` is
  ``B(beta) = pi (1 - beta^2)/(5 beta^2 - 6 beta + 5)``, largest at ``beta = 1/3``: ``pi/4``.

The supremum is not attained: it is approached on the marginal-stability boundary ``D -> 0+`` at
``(alpha, beta) -> (-4, 1/3)``, where ``omega_x -> 0``. :func:`exact_check` evaluates the exact
finite-``eps`` displacement (harmonic-balance periodic orbit) near that point.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import optimize

from magswim import theory
from magswim.parameters.swimmer import Swimmer

#: The paper's printed bound ``X*/(eps^2 L)`` (Table I); the text before Fig. 3 prints 0.63 per l.
PRINTED_X_STAR_PER_L = 0.31


def body_length_in_links() -> int:
    """``L/l``: the paper's body length ``L`` (the sum of the link lengths) in units of the link
    length ``l``, from :meth:`magswim.Swimmer.two_link` (2: two equal links).

    The per-``L`` values of Table I are the per-``l`` values divided by this number.
    """
    s = Swimmer.two_link(l=1.0)
    ratio = sum(s.lengths) / s.lengths[0]
    return round(ratio)


def boundary_bound(beta: float | np.ndarray) -> float | np.ndarray:
    """``B(beta) = lim_{D -> 0+} X(omega_x)/(eps^2 l) = pi (1 - beta^2)/(5 beta^2 - 6 beta + 5)``.

    The supremum over ``alpha`` at fixed ``beta`` (``X_max`` decreases away from ``D = 0``).
    Dimensionless (units of ``eps^2 l``).
    """
    b = np.asarray(beta, dtype=float)
    val = np.pi * (1 - b**2) / (5 * b**2 - 6 * b + 5)
    return float(val) if val.ndim == 0 else val


@dataclass(frozen=True)
class Supremum:
    """Supremum of the leading-order ``X(omega_x)/(eps^2 l)`` over stable designs.

    Attributes
    ----------
    value
        The supremum from the optimiser [eps^2 l] (``X*/(eps^2 L)`` is half of it).
    alpha, beta, D
        Where the optimiser ends (``D -> 0+``: the supremum is approached, not attained).
    omega_x
        ``omega_x t_m`` there (tends to 0 with ``D``).
    grid_max, grid_alpha, grid_beta
        The largest value on the grid and where.
    case_I
        The case I value ``lim_{alpha -> 0} X(omega_x)/(eps^2 l)`` (the paper's bound), pi/5.
    beta_max
        Upper end of the ``beta`` range searched (1 for the paper's ``|h1| <= |h2|``).
    """

    value: float
    alpha: float
    beta: float
    D: float
    omega_x: float
    grid_max: float
    grid_alpha: float
    grid_beta: float
    case_I: float
    beta_max: float

    @property
    def per_L(self) -> float:
        """``X*/(eps^2 L)`` with ``L = 2 l`` (:func:`body_length_in_links`)."""
        return self.value / body_length_in_links()


def leading_order_supremum(beta_max: float = 1.0, *, n: int = 801) -> Supremum:
    """Supremum of ``X(omega_x)/(eps^2 l)`` over the stable ``(alpha, beta)``, ``-1 <= beta <=
    beta_max`` (the stable region has ``beta > -1``), from a grid and a bounded optimiser.

    Parameters
    ----------
    beta_max
        Largest ``beta`` (1: the paper's convention ``|beta| <= 1``).
    n
        Grid points per axis.
    """
    # grid in (beta, log D): D = alpha + 16 beta + alpha beta > 0 covers the stable side of the
    # boundary uniformly in log scale; alpha = (D - 16 beta)/(1 + beta)
    bb = np.linspace(-1 + 1e-6, beta_max, n)
    ll = np.linspace(math.log(1e-10), math.log(1e4), n)
    B, L = np.meshgrid(bb, ll)
    A = (np.exp(L) - 16 * B) / (1 + B)
    X = np.abs(np.asarray(theory.X_max_norm(alpha=A, beta=B, where_unstable=np.nan)))
    i = int(np.nanargmax(X))
    lo = math.log(1e-12)

    def neg(p: np.ndarray) -> float:
        b, s = float(p[0]), float(p[1])
        a = (math.exp(s) - 16 * b) / (1 + b)
        return -abs(float(theory.X_max_norm(alpha=a, beta=b, where_unstable=0.0)))

    res = optimize.minimize(
        neg,
        np.array([B.flat[i], L.flat[i]]),
        method="L-BFGS-B",
        bounds=[(-1 + 1e-6, beta_max), (lo, math.log(1e4))],
    )
    b, s = float(res.x[0]), float(res.x[1])
    d = math.exp(s)
    a = (d - 16 * b) / (1 + b)
    case_i = float(theory.X_max_norm(alpha=1e-12, beta=0.0))
    return Supremum(
        value=-float(res.fun),
        alpha=a,
        beta=b,
        D=d,
        omega_x=float(theory.omega_x(alpha=a, beta=b)),
        grid_max=float(X.flat[i]),
        grid_alpha=float(A.flat[i]),
        grid_beta=float(B.flat[i]),
        case_I=case_i,
        beta_max=beta_max,
    )


def symbolic_supremum():
    """The closed forms by SymPy from the symbolic eq. (8): ``(B(beta), beta*, B(beta*))``.

    ``alpha = (D - 16 beta)/(1 + beta)``, ``omega = c D``; the lowest-order terms in ``D`` of the
    numerator and denominator give the limit ``D -> 0+``; ``c X/(P + Q c^2)`` is largest at
    ``c^2 = P/Q`` (value ``X/(2 sqrt(PQ))``); then ``dB/dbeta = 0``. Returns SymPy expressions
    and the list of critical ``beta`` with their values.
    """
    import sympy as sp

    from magswim.theory import symbolic as s

    d, c = sp.symbols("D c", positive=True)
    b = s.beta
    expr = s.displacement().subs(s.alpha, (d - 16 * b) / (1 + b)).subs(s.omega, c * d)
    num, den = sp.fraction(sp.cancel(expr))

    def lowest(p: sp.Expr) -> sp.Expr:
        poly = sp.Poly(p, d)
        k = min(m[0] for m in poly.monoms())
        return poly.coeff_monomial(d**k) * d**k

    g = sp.cancel(lowest(num) / lowest(den))  # the D -> 0 limit (both lowest orders are D^0)
    g_num, g_den = sp.fraction(sp.factor(g))
    q = sp.Poly(g_den, c)
    p0, p2 = sp.factor(q.coeff_monomial(1)), sp.factor(q.coeff_monomial(c**2))
    # p0 = (1 + beta)^2, p2 = (5 beta^2 - 6 beta + 5)^2: both bases positive on the stable region
    root = sp.sqrt(p0 * p2)
    bound = sp.factor(sp.powdenest(sp.cancel(g_num / c) / (2 * root), force=True))
    bound = bound.replace(sp.Abs, lambda z: z)  # 5 beta^2 - 6 beta + 5 > 0 (negative discriminant)
    crit = sp.solve(sp.diff(bound, b), b)
    return bound, [(r, sp.nsimplify(bound.subs(b, r))) for r in crit]


@dataclass(frozen=True)
class ExactPoint:
    """Exact maximal displacement over ``omega`` at one design and amplitude.

    ``X_exact``, ``X_leading`` in ``eps^2 l``; ``omega`` the exact maximiser [1/t_m]; ``status``
    the solver status label at the maximiser.
    """

    alpha: float
    beta: float
    eps: float
    omega: float
    X_exact: float
    X_leading: float
    status: str


def exact_max_over_omega(alpha: float, beta: float, eps: float, *, tol: float = 1e-4) -> ExactPoint:
    """Max over ``omega`` of the exact ``X/eps^2`` (periodic orbit, :func:`magswim.periodic_orbit`)
    at design ``(alpha, beta)`` and amplitude ``eps``; Brent's method in ``log omega`` started at
    the leading-order ``omega_x`` (eq. 9). A point where the solver fails counts as 0 and its
    status is returned."""
    from magswim.model.chain import ChainModel
    from magswim.solvers.periodic import periodic_orbit

    def solve(lw: float):
        m = ChainModel.dimensionless(alpha=alpha, beta=beta, eps=eps, omega=math.exp(lw))
        return periodic_orbit(m)

    def neg(lw: float) -> float:
        o = solve(lw)
        return -float(o.X) / eps**2 if o.status.ok else 0.0

    w0 = math.log(float(theory.omega_x(alpha=alpha, beta=beta)))
    res = optimize.minimize_scalar(neg, bracket=(w0 - 0.5, w0), tol=tol)
    best = solve(float(res.x))
    return ExactPoint(
        alpha=alpha,
        beta=beta,
        eps=eps,
        omega=math.exp(float(res.x)),
        X_exact=-float(res.fun),
        X_leading=float(theory.X_max_norm(alpha=alpha, beta=beta)),
        status=best.status.label,
    )


def exact_check(eps: float = 0.4, D_values: tuple[float, ...] = (1.0, 0.3)) -> list[ExactPoint]:
    """The exact ``max_omega X/eps^2`` at ``beta = 1/3`` (where the supremum is approached) for
    ``D`` in ``D_values`` (``alpha = (D - 16/3)/(4/3)``), and at the case I design ``alpha = 0.5``
    for comparison with the paper's case I bound."""
    b = 1.0 / 3.0
    pts = [exact_max_over_omega((d - 16 * b) / (1 + b), b, eps) for d in D_values]
    pts.append(exact_max_over_omega(0.5, 0.0, eps))
    return pts


__all__ = [
    "PRINTED_X_STAR_PER_L",
    "ExactPoint",
    "Supremum",
    "body_length_in_links",
    "boundary_bound",
    "exact_check",
    "exact_max_over_omega",
    "leading_order_supremum",
    "symbolic_supremum",
]
