"""The design optimum of the paper (cases I, II, III) recomputed with the exact periodic solver.

At leading order (eq. 8) the mean speed ``V/(eps^2 l/t_m)`` is maximised by ``alpha = 5``,
``omega = sqrt 5`` (case I, ``beta = 0``), ``beta = 1/3``, ``omega = 4/sqrt 3`` (case II,
``alpha = 0``) and ``alpha ~ -2.7``, ``beta ~ 0.45``, ``omega ~ 1.82`` (case III, inside the stable
region of eq. 5). :func:`exact_optimum` maximises the *exact* ``V/eps^2`` at finite ``eps``
(periodic orbit by harmonic balance) over the same free parameters, starting from the
leading-order optimum (itself found numerically from :mod:`magswim.analysis.theory` by
:func:`leading_order_optimum`), and reports how far the optimum moves.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from magswim import _validation as check
from magswim.analysis import theory
from magswim.errors import NumericalError, ParameterError
from magswim.model.chain import ChainModel
from magswim.solvers.periodic import periodic_orbit

#: Free parameters of each case (the others are fixed: case I beta = 0, case II alpha = 0).
CASES = {"I": ("alpha", "omega"), "II": ("beta", "omega"), "III": ("alpha", "beta", "omega")}
_STARTS = {"I": (5.0, 0.0, 2.2), "II": (0.0, 0.33, 2.3), "III": (-2.7, 0.45, 1.8)}


@dataclass(frozen=True)
class Optimum:
    """An optimal design: parameters and the normalised speed and displacement there.

    ``V_norm = V/(eps^2 l/t_m)``, ``X_norm = X/(eps^2 l)``; ``eps = 0`` means leading order.
    """

    case: str
    eps: float
    alpha: float
    beta: float
    omega: float
    V_norm: float
    X_norm: float
    evaluations: int

    def as_dict(self) -> dict[str, float | str | int]:
        return dict(self.__dict__)


def _case(case: str) -> str:
    if case not in CASES:
        raise ParameterError("case", case, "one of 'I', 'II', 'III'")
    return case


def _unpack(case: str, p: np.ndarray) -> tuple[float, float, float]:
    if case == "I":
        return float(p[0]), 0.0, float(np.exp(p[1]))
    if case == "II":
        return 0.0, float(p[0]), float(np.exp(p[1]))
    return float(p[0]), float(p[1]), float(np.exp(p[2]))


def _pack(case: str, alpha: float, beta: float, omega: float) -> np.ndarray:
    free = {"alpha": alpha, "beta": beta, "omega": np.log(omega)}
    return np.array([free[k] for k in CASES[case]])


def _maximise(case: str, fun, start: np.ndarray) -> tuple[np.ndarray, int]:
    res = minimize(
        lambda p: -fun(p),
        start,
        method="Nelder-Mead",
        options={"xatol": 1e-7, "fatol": 1e-13, "maxiter": 4000, "maxfev": 8000},
    )
    if not res.success:
        raise NumericalError(f"optimisation of case {case} did not converge: {res.message}")
    return res.x, int(res.nfev)


def leading_order_optimum(case: str) -> Optimum:
    """Maximum of the leading-order ``V/eps^2`` (eq. 8, :func:`theory.V_norm`) for ``case``.

    Parameters outside the stable region of eq. (5) are excluded (the objective is ``-inf``).
    """
    case = _case(case)

    def v(p: np.ndarray) -> float:
        a, b, w = _unpack(case, p)
        if not theory.is_stable(a, b):
            return -np.inf
        return float(theory.V_norm(w, a, b))

    x, nfev = _maximise(case, v, _pack(case, *_STARTS[case]))
    a, b, w = _unpack(case, x)
    return Optimum(
        case, 0.0, a, b, w, float(theory.V_norm(w, a, b)), float(theory.X_norm(w, a, b)), nfev
    )


def exact_optimum(case: str, eps: float, *, start: Optimum | None = None) -> Optimum:
    """Maximum of the exact ``V/(eps^2 l/t_m)`` at amplitude ``eps`` for ``case``.

    Parameters
    ----------
    case
        ``"I"`` (``beta = 0``; free ``alpha, omega``), ``"II"`` (``alpha = 0``; free ``beta,
        omega``) or ``"III"`` (free ``alpha, beta, omega``, constrained to the stable region of
        eq. 5: any point the periodic solver does not report as a stable orbit is excluded).
    eps
        Field amplitude ratio, ``0 < eps <= 1``.
    start
        Starting design (default: the leading-order optimum).
    """
    case = _case(case)
    eps = check.in_range("eps", eps, 0.0, 1.0)
    if eps == 0:
        raise ParameterError("eps", eps, "> 0 (eps = 0 is the leading order)")
    start = leading_order_optimum(case) if start is None else start

    def solve(p: np.ndarray):
        a, b, w = _unpack(case, p)
        return periodic_orbit(ChainModel.dimensionless(a, b, eps, w))

    def v(p: np.ndarray) -> float:
        orb = solve(p)
        if not orb.status.ok:
            return -np.inf
        return float(orb.V) / eps**2

    x, nfev = _maximise(case, v, _pack(case, start.alpha, start.beta, start.omega))
    a, b, w = _unpack(case, x)
    orb = solve(x)
    if not orb.status.ok:  # pragma: no cover - the optimum is an interior stable point
        raise NumericalError(f"exact optimum of case {case}: {orb.summary()}", orb.status)
    return Optimum(case, eps, a, b, w, float(orb.V) / eps**2, float(orb.X) / eps**2, nfev)


def optimum_table(eps_values=(0.1, 0.4, 0.8), cases=("I", "II", "III")) -> list[dict]:
    """Leading-order and exact optima for each case and ``eps``, as rows of dicts."""
    rows = []
    for case in cases:
        lo = leading_order_optimum(case)
        rows.append(lo.as_dict())
        for eps in eps_values:
            rows.append(exact_optimum(case, eps, start=lo).as_dict())
    return rows


__all__ = ["CASES", "Optimum", "exact_optimum", "leading_order_optimum", "optimum_table"]
