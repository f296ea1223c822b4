"""Optimal swimmer designs from the leading-order theory (paper, text after eq. 10, and Table I).

The leading-order speed at the optimal frequency is ``V(omega_v)/(eps^2 l/t_m) = (1 - beta) D/T^2``
(:func:`magswim.analysis.theory.V_max_norm`, ``D = alpha + 16 beta + alpha beta``,
``-T = alpha + 5 beta + 5``). It is maximised here **numerically** with SciPy over the design
parameters, independently of the closed forms of :mod:`magswim.analysis.symbolic`:

* case I: ``beta = 0``, ``alpha > 0`` free;
* case II: ``alpha = 0``, ``beta`` in ``(0, 1)`` free;
* case III: both free, restricted to the stable region of eq. (5) and ``|beta| < 1`` (the paper's
  convention ``|h1| <= |h2|``).

All speeds are in units of ``eps^2 l/t_m``, displacements in ``eps^2 l``, frequencies in ``1/t_m``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import optimize

from magswim.analysis import theory
from magswim.errors import NumericalError, ParameterError

#: Optimisation tolerance on the design parameters (SciPy ``xatol``/``xtol``).
DESIGN_XTOL = 1e-10

CASES = ("I", "II", "III")


@dataclass(frozen=True)
class OptimalDesign:
    """An optimal design of the leading-order theory.

    Attributes
    ----------
    case
        ``"I"``, ``"II"`` or ``"III"``.
    alpha, beta
        Optimal ``alpha = t_m/t_k`` and ``beta = h1/h2`` (dimensionless).
    omega_v
        Optimal frequency [1/t_m].
    V_norm
        ``V(omega_v)/(eps^2 l/t_m)``.
    X_norm
        ``X(omega_v)/(eps^2 l)`` at that frequency.
    stable
        Whether the design satisfies eq. (5).
    message
        Optimiser outcome.
    """

    case: str
    alpha: float
    beta: float
    omega_v: float
    V_norm: float
    X_norm: float
    stable: bool
    message: str

    def as_dict(self) -> dict[str, object]:
        return dict(
            case=self.case,
            alpha=self.alpha,
            beta=self.beta,
            omega_v=self.omega_v,
            V_norm=self.V_norm,
            X_norm=self.X_norm,
            stable=self.stable,
            message=self.message,
        )


def _design(case: str, a: float, b: float, message: str) -> OptimalDesign:
    w = float(theory.omega_v(a, b))
    return OptimalDesign(
        case=case,
        alpha=float(a),
        beta=float(b),
        omega_v=w,
        V_norm=float(theory.V_max_norm(a, b)),
        X_norm=float(theory.X_norm(w, a, b)),
        stable=bool(theory.is_stable(a, b)),
        message=message,
    )


def _case_I() -> OptimalDesign:  # noqa: N802
    # bracket: V_max -> 0 as alpha -> 0+ and as alpha -> inf; log-parametrise alpha in (1e-6, 1e6)
    res = optimize.minimize_scalar(
        lambda s: -theory.V_max_norm(np.exp(s), 0.0),
        bounds=(np.log(1e-6), np.log(1e6)),
        method="bounded",
        options={"xatol": DESIGN_XTOL},
    )
    if not res.success:  # pragma: no cover
        raise NumericalError(f"case I optimisation failed: {res.message}")
    return _design("I", float(np.exp(res.x)), 0.0, str(res.message))


def _case_II() -> OptimalDesign:  # noqa: N802
    res = optimize.minimize_scalar(
        lambda b: -theory.V_max_norm(0.0, b),
        bounds=(1e-9, 1 - 1e-9),
        method="bounded",
        options={"xatol": DESIGN_XTOL},
    )
    if not res.success:  # pragma: no cover
        raise NumericalError(f"case II optimisation failed: {res.message}")
    return _design("II", 0.0, float(res.x), str(res.message))


def _case_III() -> OptimalDesign:  # noqa: N802
    """Maximise over the stable region with ``|beta| < 1`` from several starts (SLSQP)."""

    def neg_v(p: np.ndarray) -> float:
        return -float(theory.V_max_norm(p[0], p[1], where_unstable=0.0))

    margin = 1e-9
    cons = [
        {"type": "ineq", "fun": lambda p: p[0] + 5 * p[1] + 5 - margin},
        {"type": "ineq", "fun": lambda p: p[0] + 16 * p[1] + p[0] * p[1] - margin},
    ]
    best = None
    for a0, b0 in [(5.0, 0.0), (0.0, 0.3), (-2.0, 0.5), (10.0, 0.8), (1.0, -0.3)]:
        if not theory.is_stable(a0, b0):  # pragma: no cover - starts are chosen stable
            continue
        res = optimize.minimize(
            neg_v,
            np.array([a0, b0]),
            method="SLSQP",
            bounds=[(-50.0, 500.0), (-1 + margin, 1 - margin)],
            constraints=cons,
            options={"ftol": 1e-15, "maxiter": 500},
        )
        if res.success and theory.is_stable(*res.x) and (best is None or res.fun < best.fun):
            best = res
    if best is None:  # pragma: no cover
        raise NumericalError("case III optimisation failed from every start")
    # polish the interior maximum with a Nelder-Mead pass (the optimum is interior, eq. 5 holds)
    res = optimize.minimize(
        neg_v, best.x, method="Nelder-Mead", options={"xatol": DESIGN_XTOL, "fatol": 1e-16}
    )
    x = res.x if (res.fun <= best.fun and theory.is_stable(*res.x)) else best.x
    return _design("III", float(x[0]), float(x[1]), f"SLSQP + Nelder-Mead: {res.message}")


def optimal_design(case: str) -> OptimalDesign:
    """Maximise the leading-order ``V(omega_v)`` for design ``case`` ``"I"``, ``"II"``, ``"III"``.

    Paper (text after eq. 10): I ``alpha = 5, omega_v = sqrt 5, V = 0.05``; II ``beta = 1/3,
    omega_v = 4/sqrt 3, V = 0.08``; III ``alpha ~ -2.7, beta ~ 0.45, omega_v ~ 1.82,
    V ~ 0.0873`` (``V`` in ``eps^2 l/t_m``).
    """
    key = str(case).upper()
    if key not in CASES:
        raise ParameterError("case", case, "one of I, II, III")
    return {"I": _case_I, "II": _case_II, "III": _case_III}[key]()


@dataclass(frozen=True)
class DisplacementBound:
    """Limit of ``X(omega_x)/(eps^2 l)`` as ``alpha -> 0+`` at ``beta = 0`` (paper: ~ 0.63).

    Attributes
    ----------
    value
        The extrapolated limit.
    error
        Error estimate: the change between the last two points of the sequence.
    alphas, values
        The sequence ``alpha_k -> 0`` and ``X(omega_x(alpha_k))/(eps^2 l)``.
    monotone
        Whether ``X(omega_x)`` decreases with ``alpha`` on the grid (so the limit is a supremum).
    """

    value: float
    error: float
    alphas: np.ndarray
    values: np.ndarray
    monotone: bool


def displacement_bound_case_I(n: int = 9) -> DisplacementBound:  # noqa: N802
    """``lim_{alpha -> 0+} X(omega_x)/(eps^2 l)`` for ``beta = 0`` by a convergent sequence.

    ``X(omega_x) = X_0 + O(alpha)``; the sequence ``alpha_k = 10^{-k}``, ``k = 1..n``, converges
    linearly, and one Richardson step (``2 X(alpha/2) - X(alpha)``) removes the ``O(alpha)`` term.
    """
    if not isinstance(n, int) or n < 3:
        raise ParameterError("n", n, "an integer >= 3")
    alphas = 10.0 ** -np.arange(1, n + 1)
    vals = np.asarray(theory.X_max_norm(alphas, 0.0))
    half = np.asarray(theory.X_max_norm(alphas / 2, 0.0))
    rich = 2 * half - vals
    grid = np.geomspace(1e-6, 1e3, 400)
    mono = bool(np.all(np.diff(np.asarray(theory.X_max_norm(grid, 0.0))) < 0))
    return DisplacementBound(
        value=float(rich[-1]),
        error=float(abs(rich[-1] - rich[-2])),
        alphas=alphas,
        values=vals,
        monotone=mono,
    )


@dataclass(frozen=True)
class TableOneRow:
    """The paper's Table I row "Our model" (``L = 2 l``).

    Attributes
    ----------
    X_star_norm
        ``X*/(eps^2 L)``: the bound of ``X(omega_x)`` (``alpha -> 0``, case I) over ``L = 2l``.
    V_star_norm
        ``V*/(eps^2 L f_v)`` at the case III optimum, ``f_v = omega_v/(2 pi t_m)``.
    f_v_t_m
        ``f_v t_m = omega_v/(2 pi)`` at the case III optimum.
    """

    X_star_norm: float
    V_star_norm: float
    f_v_t_m: float


def table_one_row() -> TableOneRow:
    """Compute Table I's "our model" row (paper: 0.31, 0.15, ``0.29/t_m``)."""
    bound = displacement_bound_case_I()
    best = optimal_design("III")
    f_v = best.omega_v / (2 * np.pi)  # in 1/t_m
    # V*/(eps^2 L f_v) = (V_norm eps^2 l/t_m)/(eps^2 (2 l) f_v)
    return TableOneRow(
        X_star_norm=bound.value / 2,
        V_star_norm=best.V_norm / (2 * f_v),
        f_v_t_m=f_v,
    )


__all__ = [
    "CASES",
    "DisplacementBound",
    "OptimalDesign",
    "TableOneRow",
    "displacement_bound_case_I",
    "optimal_design",
    "table_one_row",
]
