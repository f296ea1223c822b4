"""The characteristic times ``t_m`` and ``t_k`` derived in general symbols (paper, after Fig. 2).

Part of :mod:`magswim.theory.symbolic` (which re-exports every name; import that).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from magswim.theory.symbolic_expansion import (
    B_x,
    B_y,
    phi,
    rft_equations,
    theta,
)


@dataclass(frozen=True)
class TimeScales:
    """Characteristic times derived from the general equations (text before eq. 4).

    Attributes
    ----------
    rigid_rate
        ``theta'`` of the rigid straight swimmer (``phi = 0`` held, ``h1 = 0``) under
        ``B = (b_x, 0)``: ``-(1/t_m) sin(theta)``.
    t_m
        ``4 c_t l^3/(3 b_x h2)``.
    joint_rate
        ``phi'`` at ``B = 0`` with a spring ``k`` (the paper: ``-6k(3 + cos phi) phi/(c_t l^3
        (3 - cos phi))``).
    t_k
        ``c_t l^3/(12 k)`` from the linearisation of ``joint_rate``.
    """

    rigid_rate: sp.Expr
    t_m: sp.Expr
    joint_rate: sp.Expr
    t_k: sp.Expr


def _solve_trig(R: sp.Matrix, F: sp.Matrix, angle: sp.Symbol) -> sp.Matrix:
    """Solve ``R v = F`` whose entries are polynomial in ``cos(angle), sin(angle)``.

    ``cos, sin`` are replaced by symbols ``C, Sn``, every entry is reduced modulo
    ``C^2 + Sn^2 - 1`` and the system is solved exactly over the field of rational functions
    (SymPy's ``DomainMatrix``); the answer is returned in terms of ``cos(angle), sin(angle)``.
    """
    from sympy.polys.matrices import DomainMatrix

    C, Sn = sp.symbols("C_trig S_trig", real=True)

    def red(e: sp.Expr) -> sp.Expr:
        return sp.rem(sp.expand(e), Sn**2 + C**2 - 1, Sn)

    trig = {sp.cos(angle): C, sp.sin(angle): Sn}
    dR = DomainMatrix.from_Matrix(R.subs(trig).applyfunc(red)).to_field()
    dF = DomainMatrix.from_Matrix(F.subs(trig).applyfunc(red)).to_field()
    dR, dF = dR.unify(dF)
    sol = dR.lu_solve(dF).to_Matrix()

    def clean(e: sp.Expr) -> sp.Expr:
        num, den = sp.fraction(sp.cancel(e))
        return sp.factor(sp.cancel(red(num) / red(den))).subs({C: sp.cos(angle), Sn: sp.sin(angle)})

    return sol.applyfunc(clean)


@cache
def time_scales() -> TimeScales:
    """Derive ``t_m`` and ``t_k`` in general symbols ``l, c_t, k, h2, b_x`` (``c_n = 2 c_t``)."""
    l, c_t, k, h2, b_x = sp.symbols("l c_t k h2 b_x", positive=True)
    eqs = rft_equations(l=l, c_t=c_t, k=k, h1=0, h2=h2)
    # rigid straight swimmer: phi = 0 held (drop the joint row/column), B = (b_x, 0)
    R3 = eqs.R[:3, :3].subs(phi, 0)
    F3 = eqs.F[:3, 0].subs({phi: 0, B_x: b_x, B_y: 0})
    rigid = _solve_trig(R3, F3, theta)[2]
    t_m = sp.simplify(-sp.sin(theta) / rigid)
    # zero field: free swimmer; rotation invariance lets us evaluate at theta = 0
    R = eqs.R.subs(theta, 0)
    F = eqs.F.subs({theta: 0, B_x: 0, B_y: 0})
    joint = _solve_trig(R, F, phi)[3]
    t_k = sp.simplify(-1 / sp.diff(joint, phi).subs(phi, 0))
    return TimeScales(rigid_rate=rigid, t_m=t_m, joint_rate=joint, t_k=t_k)


__all__ = ["TimeScales", "time_scales"]
