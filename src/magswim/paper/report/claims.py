"""The derived values the report's prose states, computed here (never typed into the prose).

* :func:`bound_claims`: the closed forms of the displacement bound, from the SymPy derivation
  :func:`magswim.paper.bound_check.symbolic_supremum` (``B(beta)``, its case I value ``pi/5`` per
  ``l``, its supremum ``pi/4`` at ``beta = 1/3``, the ``beta`` where ``B`` equals the case I
  value) and ``L/l`` from the swimmer (:func:`~magswim.paper.bound_check.body_length_in_links`);
* :func:`experiments_eps_range`: the range of the experiments' ``eps = b_y/b_x`` (Table I data);
* :func:`spring_free_length`: ``l0/b`` as a function of ``alpha`` and ``kappa``, solved by SymPy
  from the derived spring stiffness (:func:`magswim.design.spring.derive_spring_law`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp


@dataclass(frozen=True)
class BoundClaims:
    """Exact values of the leading-order displacement bound (SymPy).

    Attributes
    ----------
    beta
        The symbol ``beta`` of :attr:`bound`.
    bound
        ``B(beta) = lim_{D -> 0+} max_omega X/(eps^2 l)``.
    links
        ``L/l`` (per-``L`` values are per-``l`` values divided by it).
    case_I
        ``B(0)`` per ``l``: the case I limit ``alpha -> 0`` (the paper's bound).
    sup, sup_beta
        The largest ``B`` on the stable side ``beta > -1`` with ``|beta| <= 1`` per ``l``, and
        where it is.
    crossings
        The ``beta`` (ascending) where ``B(beta)`` equals ``case_I``; ``B`` exceeds it exactly
        between them (:attr:`exceeds_between`).
    exceeds_between
        Whether ``B > case_I`` between the crossings (checked at their midpoint).
    """

    beta: sp.Symbol
    bound: sp.Expr
    links: int
    case_I: sp.Expr
    sup: sp.Expr
    sup_beta: sp.Expr
    crossings: tuple[sp.Expr, ...]
    exceeds_between: bool

    @property
    def bound_latex(self) -> str:
        """``B(beta)`` as ``pi (1 - beta^2)/(5 - 6 beta + 5 beta^2)`` (the factor ``pi`` and the
        numerator kept together, as the derivation gives them)."""
        p, q = sp.fraction(sp.cancel(self.bound / sp.pi))
        return latex(sp.pi * sp.UnevaluatedExpr(sp.expand(p)) / sp.expand(q))

    @property
    def case_I_per_L(self) -> sp.Expr:  # noqa: N802 - the paper's name
        return sp.nsimplify(self.case_I / self.links)

    @property
    def sup_per_L(self) -> sp.Expr:  # noqa: N802 - the paper's name
        return sp.nsimplify(self.sup / self.links)


def latex(expr: sp.Expr) -> str:
    """``expr`` as LaTeX, constant terms first (``2 + \\frac{\\alpha}{8 \\kappa}``)."""
    return sp.latex(expr, order="rev-lex")


@cache
def bound_claims() -> BoundClaims:
    """The exact bound values from the SymPy derivation (cached; a few seconds once)."""
    from magswim.paper.bound_check import body_length_in_links, symbolic_supremum

    bound, critical = symbolic_supremum()
    (beta,) = bound.free_symbols
    case_i = sp.simplify(bound.subs(beta, 0))
    # the stable region is beta > -1; the paper's convention is |beta| <= 1
    inside = [(b, v) for b, v in critical if b.is_real and -1 < b <= 1]
    sup_beta, sup = max(inside, key=lambda bv: float(bv[1]))
    crossings = tuple(sorted(sp.solve(sp.Eq(bound, case_i), beta), key=float))
    mid = sum(crossings) / len(crossings) if crossings else sp.Integer(0)
    exceeds = bool(len(crossings) == 2 and bound.subs(beta, mid) > case_i)
    return BoundClaims(
        beta, bound, body_length_in_links(), case_i, sup, sup_beta, crossings, exceeds
    )


def experiments_eps_range() -> tuple[float, float]:
    """Smallest and largest ``eps = b_y/b_x`` of the experiments of Table I."""
    from magswim.paper.table_one import load_experiments

    eps = [e.eps for e in load_experiments()]
    return min(eps), max(eps)


@cache
def spring_free_length() -> tuple[sp.Expr, tuple[sp.Symbol, sp.Symbol]]:
    """``l0/b`` that realises ``alpha`` with the spring group ``kappa = k~ b^2/(b_x h2)``.

    From the derived ``k(k~, l0, b)`` and ``alpha = 16 k/(b_x h2)`` (the dimensionless
    stiffness of :mod:`magswim.parameters.units`), solved for ``l0`` by SymPy. Returns the
    expression and the symbols ``(alpha, kappa)``.
    """
    from magswim.design.spring import derive_spring_law

    law = derive_spring_law()
    _, k_tilde, l0, b = law.symbols
    alpha, kappa = sp.symbols("alpha kappa", real=True)
    b_x, h2 = sp.symbols("b_x h_2", positive=True)
    k = law.effective_stiffness.subs(k_tilde, kappa * b_x * h2 / b**2)
    (sol,) = sp.solve(sp.Eq(16 * k / (b_x * h2), alpha), l0)
    return sp.expand(sp.simplify(sol / b)), (alpha, kappa)


__all__ = [
    "BoundClaims",
    "bound_claims",
    "experiments_eps_range",
    "latex",
    "spring_free_length",
]
