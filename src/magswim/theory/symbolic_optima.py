"""The closed-form optima of the leading-order speed and displacement (paper, eqs. 9-10, Table I).

Part of :mod:`magswim.theory.symbolic` (which re-exports every name; import that).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from magswim.theory.symbolic_expansion import (
    alpha,
    beta,
    displacement,
    omega,
    speed,
    speed_parts,
    trace_det,
)


def psi() -> sp.Expr:
    """``Psi(omega, alpha, beta)``, the denominator of eq. (8) (monic in ``omega^4``)."""
    return speed_parts()[1]


@cache
def psi_trace_det() -> sp.Expr:
    """``Psi`` in terms of ``T = tr A`` and ``D = det A``: ``|det(i omega I - A)|^2``.

    ``Psi = (omega^2 - D)^2 + omega^2 T^2`` (with ``T, D`` substituted).
    """
    tr, det = trace_det()
    return sp.expand((omega**2 - det) ** 2 + omega**2 * tr**2)


# ----------------------------------------------------------------------------- eqs. (9), (10)
def _optimality_polynomial(expr: sp.Expr) -> sp.Expr:
    """The factor of ``d expr/d omega``'s numerator that depends on ``omega`` (omega > 0)."""
    num = sp.fraction(sp.cancel(sp.diff(expr, omega)))[0]
    poly = sp.Poly(sp.expand(num), omega)
    low = min(m[0] for m in poly.monoms())
    poly = sp.Poly(sp.cancel(poly.as_expr() / omega**low), omega)
    coeffs = poly.all_coeffs()
    content = sp.gcd_list(coeffs)
    return sp.expand(sp.cancel(poly.as_expr() / content))


@cache
def omega_x_condition() -> sp.Expr:
    """Polynomial in ``omega`` whose positive root is ``omega_x`` (eq. 9): ``dX/domega = 0``.

    Normalised so that the ``omega^4`` coefficient is 3 as in the paper's print.
    """
    p = sp.Poly(_optimality_polynomial(displacement()), omega)
    return sp.expand(3 * p.as_expr() / p.LC())


@cache
def omega_v_condition() -> sp.Expr:
    """Polynomial in ``omega`` whose positive root is ``omega_v`` (eq. 10): ``dV/domega = 0``.

    Normalised to a monic polynomial: ``omega^4 - D^2`` with ``D = det A``.
    """
    p = sp.Poly(_optimality_polynomial(speed()), omega)
    return sp.expand(p.as_expr() / p.LC())


@cache
def omega_v_squared() -> sp.Expr:
    """``omega_v^2``: the positive root in ``omega^2`` of :func:`omega_v_condition`."""
    w2 = sp.Symbol("w2", positive=True)
    cond = omega_v_condition().subs(omega, sp.sqrt(w2))
    roots = sp.solve(sp.expand(cond), w2)
    # omega^4 - D^2 = 0 -> omega^2 = |D|; pick the root that is D itself in the stable region
    tr, det = trace_det()
    for r in roots:
        if sp.simplify(r - det) == 0:
            return sp.expand(r)
    return sp.expand(roots[0])  # pragma: no cover


@cache
def omega_x_squared() -> sp.Expr:
    """``omega_x^2``: the positive root in ``omega^2`` of the biquadratic eq. (9)."""
    w2 = sp.Symbol("w2")
    cond = sp.expand(omega_x_condition().subs(omega, sp.sqrt(w2)))
    p = sp.Poly(cond, w2)
    a2, a1, a0 = p.all_coeffs()
    return (-a1 + sp.sqrt(a1**2 - 4 * a2 * a0)) / (2 * a2)


@cache
def speed_at_omega_v() -> sp.Expr:
    """``V(omega_v)/(eps^2 l/t_m)`` in closed form: ``(1 - beta) D/T^2``."""
    return sp.factor(sp.cancel(speed().subs(omega, sp.sqrt(omega_v_squared()))))


@cache
def displacement_at_omega_x() -> sp.Expr:
    """``X(omega_x)/(eps^2 l)`` (contains the square root of eq. 9's discriminant)."""
    return displacement().subs(omega, sp.sqrt(omega_x_squared()))


@cache
def displacement_bound_case_I() -> sp.Expr:
    """``lim_{alpha -> 0+} X(omega_x)/(eps^2 l)`` at ``beta = 0`` (paper: about 0.63)."""
    expr = displacement_at_omega_x().subs(beta, 0)
    return sp.nsimplify(sp.limit(expr, alpha, 0, "+"))


# ----------------------------------------------------------------------------- optimal designs
@dataclass(frozen=True)
class ClosedFormOptimum:
    """An optimal design in closed form (SymPy expressions; ``V`` in ``eps^2 l/t_m``)."""

    alpha: sp.Expr
    beta: sp.Expr
    omega_v: sp.Expr
    V: sp.Expr


@cache
def case_I_optimum() -> ClosedFormOptimum:
    """Maximise ``V(omega_v)`` over ``alpha`` at ``beta = 0`` (paper: ``alpha = 5``)."""
    vmax = speed_at_omega_v().subs(beta, 0)
    crit = [r for r in sp.solve(sp.diff(vmax, alpha), alpha) if r.is_positive]
    a = max(crit, key=lambda r: vmax.subs(alpha, r))
    w = sp.sqrt(omega_v_squared().subs({beta: 0, alpha: a}))
    return ClosedFormOptimum(
        alpha=a, beta=sp.Integer(0), omega_v=sp.simplify(w), V=sp.simplify(vmax.subs(alpha, a))
    )


@cache
def case_II_optimum() -> ClosedFormOptimum:
    """Maximise ``V(omega_v)`` over ``beta`` at ``alpha = 0`` (paper: ``beta = 1/3``)."""
    vmax = speed_at_omega_v().subs(alpha, 0)
    crit = [r for r in sp.solve(sp.diff(vmax, beta), beta) if r.is_real and 0 < r < 1]
    b = max(crit, key=lambda r: vmax.subs(beta, r))
    w = sp.sqrt(omega_v_squared().subs({alpha: 0, beta: b}))
    return ClosedFormOptimum(
        alpha=sp.Integer(0), beta=b, omega_v=sp.simplify(w), V=sp.simplify(vmax.subs(beta, b))
    )


@cache
def case_III_stationarity() -> tuple[sp.Expr, sp.Expr]:
    """Case III: ``alpha`` on the ridge ``dV/dalpha = 0`` and the polynomial in ``beta`` whose
    root in ``(0, 1)`` maximises ``V(omega_v)`` along it.

    Returns ``(alpha_of_beta, beta_polynomial)``.
    """
    vmax = speed_at_omega_v()
    sol = sp.solve(sp.numer(sp.together(sp.diff(vmax, alpha))), alpha)
    a_of_b = [s for s in sol if s.has(beta)][0]
    ridge = sp.cancel(vmax.subs(alpha, a_of_b))
    num = sp.numer(sp.together(sp.diff(ridge, beta)))
    factors = [f for f, _ in sp.factor_list(num)[1] if f.has(beta)]
    cands = []
    for f in factors:
        for r in sp.Poly(f, beta).real_roots():
            if 0 < float(r) < 1:
                cands.append((f, r))
    f, _ = max(cands, key=lambda fr: float(ridge.subs(beta, fr[1])))
    poly = sp.Poly(f, beta)
    return sp.factor(a_of_b), sp.expand(poly.as_expr() * sp.sign(poly.LC()))


@cache
def case_III_optimum() -> ClosedFormOptimum:
    """Case III optimum in closed form (a root of a cubic in ``beta``), exact SymPy numbers."""
    a_of_b, poly = case_III_stationarity()
    vmax = speed_at_omega_v()
    roots = [r for r in sp.Poly(poly, beta).real_roots() if 0 < float(r) < 1]
    b = roots[0]
    a = a_of_b.subs(beta, b)
    w2 = omega_v_squared().subs({alpha: a, beta: b})
    return ClosedFormOptimum(alpha=a, beta=b, omega_v=sp.sqrt(w2), V=vmax.subs({alpha: a, beta: b}))


# ----------------------------------------------------------------------------- time scales


__all__ = [
    "ClosedFormOptimum",
    "case_III_optimum",
    "case_III_stationarity",
    "case_II_optimum",
    "case_I_optimum",
    "displacement_at_omega_x",
    "displacement_bound_case_I",
    "omega_v_condition",
    "omega_v_squared",
    "omega_x_condition",
    "omega_x_squared",
    "psi",
    "psi_trace_det",
    "speed_at_omega_v",
]
