"""Optimal swimmer designs (cases I, II, III): leading order and exact, one result type.

The leading-order speed at the optimal frequency is ``V(omega_v)/(eps^2 l/t_m) = (1 - beta)
D/T^2`` (:func:`magswim.theory.V_max_norm`, ``D = alpha + 16 beta + alpha beta``, ``-T = alpha + 5
beta + 5``). :func:`leading_order_optimum` maximises it **numerically** over the design
parameters (NumPy only; defined in :mod:`magswim.design.leading_optimum` with :class:`Optimum` and
re-exported here), independently of the closed forms of :mod:`magswim.theory.symbolic` (the tests
compare the two):

* case I: ``beta = 0``, ``alpha > 0`` free;
* case II: ``alpha = 0``, ``beta`` in ``(0, 1)`` free;
* case III: both free, restricted to the stable region of eq. (5) and ``|beta| < 1`` (the paper's
  convention ``|h1| <= |h2|``).

:func:`exact_optimum` maximises the *exact* ``V/eps^2`` at a finite amplitude ``eps`` (the periodic
orbit by harmonic balance, :func:`magswim.solvers.periodic_orbit`) over the same free parameters
and the frequency, starting from the leading-order optimum computed here (never from the paper's
printed answer). ``scipy.optimize`` and the periodic solver are imported inside
:func:`exact_optimum` only, so importing this module (and :mod:`magswim.design`) costs NumPy alone.

Both return an :class:`Optimum`. Speeds are in units of ``eps^2 l/t_m``, displacements in
``eps^2 l``, frequencies in ``1/t_m``; ``eps = 0`` marks the leading order.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from magswim import _validation as check
from magswim import theory
from magswim.design.leading_optimum import (
    CASES,
    FREE_PARAMETERS,
    Optimum,
    _case,
    design_point,
    leading_order_optimum,
)
from magswim.errors import NumericalError, ParameterError


# ---------------------------------------------------------------------- exact (finite eps)
def _unpack(case: str, p: np.ndarray) -> tuple[float, float, float]:
    if case == "I":
        return float(p[0]), 0.0, float(np.exp(p[1]))
    if case == "II":
        return 0.0, float(p[0]), float(np.exp(p[1]))
    return float(p[0]), float(p[1]), float(np.exp(p[2]))


def _pack(case: str, opt: Optimum) -> np.ndarray:
    free = {"alpha": opt.alpha, "beta": opt.beta}
    return np.array([free[k] for k in FREE_PARAMETERS[case]] + [np.log(opt.omega)])


#: Methods of :func:`exact_optimum`.
EXACT_METHODS = ("gradient", "nelder-mead")


def exact_optimum(
    case: str, eps: float, *, start: Optimum | None = None, method: str = "gradient"
) -> Optimum:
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
        Starting design (default: :func:`leading_order_optimum` of ``case``).
    method
        ``"gradient"`` (default): quasi-Newton (L-BFGS-B) on exact gradients of ``V`` from the
        adjoint of the harmonic-balance equations
        (:func:`~magswim.solvers.periodic.sensitivity.orbit_sensitivity`: one extra linear solve
        per evaluation); ``"nelder-mead"``: derivative-free simplex (the independent check).
    """
    from scipy import optimize

    from magswim.model.chain import ChainModel
    from magswim.solvers.periodic import periodic_orbit

    case = _case(case)
    eps = check.in_range("eps", eps, 0.0, 1.0)
    if eps == 0:
        raise ParameterError("eps", eps, "> 0 (eps = 0 is the leading order)")
    if method not in EXACT_METHODS:
        raise ParameterError("method", method, f"one of {', '.join(EXACT_METHODS)}")
    start = leading_order_optimum(case) if start is None else start

    def model(p: np.ndarray) -> ChainModel:
        a, b, w = _unpack(case, p)
        return ChainModel.dimensionless(alpha=a, beta=b, eps=eps, omega=w)

    if method == "gradient":
        res = _maximise_with_gradient(case, model, _pack(case, start), eps)
    else:
        res = optimize.minimize(
            lambda p: (lambda o: np.inf if not o.status.ok else -float(o.V) / eps**2)(
                periodic_orbit(model(p))
            ),
            _pack(case, start),
            method="Nelder-Mead",
            options={"xatol": 1e-7, "fatol": 1e-13, "maxiter": 4000, "maxfev": 8000},
        )
    if not res.success:
        raise NumericalError(f"optimisation of case {case} did not converge: {res.message}")
    a, b, w = _unpack(case, res.x)
    orb = periodic_orbit(model(res.x))
    if not orb.status.ok:  # pragma: no cover - the optimum is an interior stable point
        raise NumericalError(f"exact optimum of case {case}: {orb.summary()}", orb.status)
    return Optimum(
        case=case,
        eps=eps,
        alpha=a,
        beta=b,
        omega=w,
        V_norm=float(orb.V) / eps**2,
        X_norm=float(orb.X) / eps**2,
        stable=True,
        evaluations=int(res.nfev),
        message=str(res.message),
    )


def _maximise_with_gradient(case: str, model, x0: np.ndarray, eps: float):  # noqa: ANN001, ANN202
    """L-BFGS-B on ``-V/eps^2`` with its adjoint gradient in the packed variables (the free
    ``alpha``/``beta`` and ``log omega``). A point whose orbit is not a stable success gets a
    value above every admissible one and no gradient, so the line search steps back."""
    from scipy import optimize

    from magswim.solvers.periodic import periodic_orbit
    from magswim.solvers.periodic.sensitivity import orbit_sensitivity

    names = [*FREE_PARAMETERS[case], "omega"]
    worst = {"value": 0.0}

    def fun(p: np.ndarray) -> tuple[float, np.ndarray]:
        m = model(p)
        orb = periodic_orbit(m)
        if not orb.status.ok:
            return worst["value"] + 1.0, np.zeros_like(p)
        sens = orbit_sensitivity(m, orb)
        v = float(orb.V) / eps**2
        worst["value"] = max(worst["value"], -v)
        grad = np.array([float(sens.dV[k]) for k in names]) / eps**2
        grad[-1] *= float(np.exp(p[-1]))  # d/dlog(omega) = omega d/domega
        return -v, -grad

    return optimize.minimize(
        fun, x0, jac=True, method="L-BFGS-B", options={"ftol": 1e-15, "gtol": 1e-10}
    )


# ---------------------------------------------------------------------- displacement bound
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
    n = check.integer("n", n, minimum=3)
    alphas = 10.0 ** -np.arange(1, n + 1)
    vals = np.asarray(theory.X_max_norm(alpha=alphas, beta=0.0))
    half = np.asarray(theory.X_max_norm(alpha=alphas / 2, beta=0.0))
    rich = 2 * half - vals
    grid = np.geomspace(1e-6, 1e3, 400)
    mono = bool(np.all(np.diff(np.asarray(theory.X_max_norm(alpha=grid, beta=0.0))) < 0))
    return DisplacementBound(
        value=float(rich[-1]),
        error=float(abs(rich[-1] - rich[-2])),
        alphas=alphas,
        values=vals,
        monotone=mono,
    )


__all__ = [
    "CASES",
    "FREE_PARAMETERS",
    "DisplacementBound",
    "Optimum",
    "design_point",
    "displacement_bound_case_I",
    "exact_optimum",
    "leading_order_optimum",
]
