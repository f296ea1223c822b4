"""Leading-order optimal designs (cases I, II, III) with NumPy only, and the result type.

The leading-order speed at the optimal frequency is ``V(omega_v)/(eps^2 l/t_m) = (1 - beta)
D/T^2`` (:func:`magswim.theory.V_max_norm`, ``D = alpha + 16 beta + alpha beta``, ``-T = alpha + 5
beta + 5``). :func:`leading_order_optimum` maximises it **numerically** over the design
parameters, independently of the closed forms of :mod:`magswim.theory.symbolic` (the tests compare
the two, and case III with ``scipy.optimize``):

* case I: ``beta = 0``, ``alpha > 0`` free (in ``log alpha``);
* case II: ``alpha = 0``, ``beta`` in ``(0, 1)`` free;
* case III: both free, restricted to the stable region of eq. (5) and ``|beta| < 1`` (the paper's
  convention ``|h1| <= |h2|``).

The method is a golden-section bracket (cases I and II) followed by a damped Newton iteration on
finite-difference derivatives of ``V`` (fourth-order stencils, all points of one iteration in one
vectorised call of the closed form); case III runs the Newton iteration from several generic
points of the stable region (not the paper's answer) and keeps the best local maximum. The
stationary point is located to the accuracy of the gradient (~1e-12), not the ``sqrt(machine
eps)`` of a comparison of values. This module imports no SciPy, so ``magswim optimize --case``
starts in the time of NumPy (:mod:`magswim.design.optimum` re-exports everything here and adds the
exact finite-amplitude optimum, which needs ``scipy.optimize``).

Speeds are in units of ``eps^2 l/t_m``, displacements in ``eps^2 l``, frequencies in ``1/t_m``;
``eps = 0`` marks the leading order.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass

import numpy as np

from magswim import _validation as check
from magswim import theory
from magswim.errors import NumericalError, ParameterError

#: Tolerance on the design parameters (the Newton step at convergence, relative to ``1 + |x|``).
DESIGN_XTOL = 1e-10

#: The design cases and their free parameters (besides the frequency ``omega``).
CASES = ("I", "II", "III")
FREE_PARAMETERS = {"I": ("alpha",), "II": ("beta",), "III": ("alpha", "beta")}

#: Generic starting points ``(alpha, beta)`` of the stable region for case III.
CASE_III_STARTS = ((5.0, 0.0), (0.0, 0.3), (-2.0, 0.5), (10.0, 0.8), (1.0, -0.3))

_MARGIN = 1e-9  # distance kept from the stability boundary and from |beta| = 1
_FD_STEP = 1e-3  # finite-difference step, relative to max(1, |x|): the O(h^4) error is ~1e-12


@dataclass(frozen=True)
class Optimum:
    """An optimal design: the parameters and the normalised speed and displacement there.

    Attributes
    ----------
    case
        ``"I"``, ``"II"`` or ``"III"``.
    eps
        Field amplitude ratio the optimum is for; ``0`` means the leading order (eq. 8).
    alpha, beta
        Optimal ``alpha = t_m/t_k`` and ``beta = h1/h2`` (dimensionless).
    omega
        Optimal frequency [1/t_m] (``omega_v`` of eq. 10 at leading order).
    V_norm
        ``V/(eps^2 l/t_m)`` there.
    X_norm
        ``X/(eps^2 l)`` there.
    stable
        Whether the design satisfies eq. (5) (and, for ``eps > 0``, its orbit is stable).
    evaluations
        Objective evaluations the optimiser used.
    message
        Optimiser outcome.
    """

    case: str
    eps: float
    alpha: float
    beta: float
    omega: float
    V_norm: float
    X_norm: float
    stable: bool
    evaluations: int
    message: str

    def as_dict(self) -> dict[str, object]:
        """The fields as a plain dictionary."""
        return asdict(self)


def _case(case: object) -> str:
    key = str(case).upper()
    if key not in CASES:
        raise ParameterError("case", case, "one of I, II, III")
    return key


def _leading(case: str, a: float, b: float, evaluations: int, message: str) -> Optimum:
    w = float(theory.omega_v(alpha=a, beta=b))
    return Optimum(
        case=case,
        eps=0.0,
        alpha=float(a),
        beta=float(b),
        omega=w,
        V_norm=float(theory.V_max_norm(alpha=a, beta=b)),
        X_norm=float(theory.X_norm(omega=w, alpha=a, beta=b)),
        stable=bool(theory.is_stable(alpha=a, beta=b)),
        evaluations=int(evaluations),
        message=message,
    )


def design_point(
    *, alpha: float, beta: float, omega: float, case: str = "III", message: str = "given"
) -> Optimum:
    """A given design ``(alpha, beta, omega)`` with its leading-order ``V_norm`` and ``X_norm``
    (eq. 8), as an :class:`Optimum` record with ``evaluations = 0``."""
    a, b = check.finite("alpha", alpha), check.finite("beta", beta)
    w = check.positive("omega", omega)
    stable = bool(theory.is_stable(alpha=a, beta=b))
    v = float(theory.V_norm(alpha=a, beta=b, omega=w, where_unstable=np.nan))
    x = float(theory.X_norm(alpha=a, beta=b, omega=w, where_unstable=np.nan))
    return Optimum(_case(case), 0.0, a, b, w, v, x, stable, 0, message)


# ---------------------------------------------------------------------- the NumPy optimiser
#: A vectorised objective: points of shape ``(k, n)`` -> values of shape ``(k,)``.
Objective = Callable[[np.ndarray], np.ndarray]


def _golden(f: Objective, lo: float, hi: float, tol: float) -> tuple[float, int]:
    """Golden-section search for the maximum of a unimodal 1-D ``f`` on ``[lo, hi]``."""
    r = (np.sqrt(5.0) - 1) / 2
    c, d = hi - r * (hi - lo), lo + r * (hi - lo)
    fc, fd = f(np.array([[c], [d]]))
    nfev = 2
    while hi - lo > tol:
        if fc >= fd:
            hi, d, fd = d, c, fc
            c = hi - r * (hi - lo)
            fc = f(np.array([[c]]))[0]
        else:
            lo, c, fc = c, d, fd
            d = lo + r * (hi - lo)
            fd = f(np.array([[d]]))[0]
        nfev += 1
    return (lo + hi) / 2, nfev


def _derivatives(f: Objective, x: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """``f(x)``, its gradient and Hessian by fourth-order central differences (one call)."""
    n = x.size
    h = _FD_STEP * np.maximum(1.0, np.abs(x))
    e = np.diag(h)
    pts = [x]
    for i in range(n):
        pts += [x + 2 * e[i], x + e[i], x - e[i], x - 2 * e[i]]
    pairs = [(i, j) for i in range(n) for j in range(i + 1, n)]
    for i, j in pairs:
        pts += [x + e[i] + e[j], x + e[i] - e[j], x - e[i] + e[j], x - e[i] - e[j]]
    v = f(np.array(pts))
    f0, g, hess = float(v[0]), np.empty(n), np.empty((n, n))
    for i in range(n):
        p2, p1, m1, m2 = v[1 + 4 * i : 5 + 4 * i]
        g[i] = (-p2 + 8 * p1 - 8 * m1 + m2) / (12 * h[i])
        hess[i, i] = (-p2 + 16 * p1 - 30 * f0 + 16 * m1 - m2) / (12 * h[i] ** 2)
    for k, (i, j) in enumerate(pairs):
        pp, pm, mp, mm = v[1 + 4 * n + 4 * k : 5 + 4 * n + 4 * k]
        hess[i, j] = hess[j, i] = (pp - pm - mp + mm) / (4 * h[i] * h[j])
    return f0, g, hess


def _newton(
    f: Objective, x0: np.ndarray, admissible: Callable[[np.ndarray], bool], maxiter: int = 200
) -> tuple[np.ndarray, float, int, bool]:
    """Damped Newton ascent to a local maximum of ``f`` from ``x0``.

    Each iteration takes the Newton step where the Hessian is negative definite, else the step of
    the Hessian with its eigenvalues replaced by ``-|lambda|`` (an ascent direction), and halves it
    until the point is admissible and ``f`` does not decrease (beyond rounding). Returns ``(x,
    f(x), evaluations, converged)``; converged means the last step was below
    :data:`DESIGN_XTOL` relative to ``1 + |x|`` at a point whose Hessian is negative definite (a
    strict local maximum).
    """
    x = np.array(x0, dtype=float)
    nfev = 0
    for _ in range(maxiter):
        fx, g, hess = _derivatives(f, x)
        nfev += 1 + 4 * x.size + 2 * x.size * (x.size - 1)
        lam, vec = np.linalg.eigh(hess)
        concave = bool(np.all(lam < 0))
        # Newton step on the Hessian with its eigenvalues made negative (|lambda|): the Newton
        # step where f is concave, an ascent direction scaled by the curvature elsewhere
        mag = np.maximum(np.abs(lam), 1e-8 * max(float(np.abs(lam).max()), 1e-300))
        step = vec @ ((vec.T @ g) / mag)
        t = 1.0
        while t > 1e-14:
            y = x + t * step
            if admissible(y):
                fy = float(f(y[None])[0])
                nfev += 1
                if fy >= fx - 1e-15 * abs(fx):
                    break
            t /= 2
        else:
            return x, fx, nfev, False  # no admissible ascent along the step
        x = y
        if concave and np.all(np.abs(t * step) <= DESIGN_XTOL * (1 + np.abs(x))):
            return x, float(f(x[None])[0]), nfev + 1, True
    return x, float(f(x[None])[0]), nfev + 1, False


def _bracket_then_newton(f: Objective, lo: float, hi: float, case: str) -> tuple[float, int]:
    s0, n0 = _golden(f, lo, hi, 1e-4)
    x, _, n1, ok = _newton(f, np.array([s0]), lambda p: bool(lo <= p[0] <= hi))
    if not ok:
        raise NumericalError(f"case {case} optimisation did not converge (Newton from {s0:g})")
    return float(x[0]), n0 + n1


def _case_I() -> Optimum:  # noqa: N802
    # V_max -> 0 as alpha -> 0+ and as alpha -> inf; log-parametrise alpha in (1e-6, 1e6)
    def v(p: np.ndarray) -> np.ndarray:
        return np.asarray(theory.V_max_norm(alpha=np.exp(p[:, 0]), beta=0.0))

    s, nfev = _bracket_then_newton(v, float(np.log(1e-6)), float(np.log(1e6)), "I")
    return _leading("I", float(np.exp(s)), 0.0, nfev, "golden section + Newton: converged")


def _case_II() -> Optimum:  # noqa: N802
    def v(p: np.ndarray) -> np.ndarray:
        return np.asarray(theory.V_max_norm(alpha=0.0, beta=p[:, 0]))

    b, nfev = _bracket_then_newton(v, _MARGIN, 1 - _MARGIN, "II")
    return _leading("II", 0.0, b, nfev, "golden section + Newton: converged")


def _admissible_III(p: np.ndarray) -> bool:  # noqa: N802
    a, b = float(p[0]), float(p[1])
    return (
        -50.0 <= a <= 500.0
        and abs(b) < 1 - _MARGIN
        and float(theory.minus_trace(alpha=a, beta=b)) > _MARGIN
        and float(theory.determinant(alpha=a, beta=b)) > _MARGIN
    )


def _case_III() -> Optimum:  # noqa: N802
    """Damped Newton over the stable region with ``|beta| < 1`` from several generic starts
    (:data:`CASE_III_STARTS`, not the paper's answer); the best local maximum wins."""

    def v(p: np.ndarray) -> np.ndarray:
        return np.asarray(theory.V_max_norm(alpha=p[:, 0], beta=p[:, 1], where_unstable=0.0))

    best: tuple[float, np.ndarray] | None = None
    nfev = converged = 0
    for start in CASE_III_STARTS:
        x, fx, n, ok = _newton(v, np.array(start), _admissible_III)
        nfev += n
        if ok and _admissible_III(x):
            converged += 1
            if best is None or fx > best[0]:
                best = (fx, x)
    if best is None:
        raise NumericalError("case III optimisation did not converge from any start")
    x = best[1]
    msg = f"Newton: converged from {converged} of {len(CASE_III_STARTS)} starts"
    return _leading("III", float(x[0]), float(x[1]), nfev, msg)


def leading_order_optimum(case: str) -> Optimum:
    """Maximise the leading-order ``V(omega_v)`` for design ``case`` ``"I"``, ``"II"``, ``"III"``.

    Paper (text after eq. 10): I ``alpha = 5, omega_v = sqrt 5, V = 0.05``; II ``beta = 1/3,
    omega_v = 4/sqrt 3, V = 0.08``; III ``alpha ~ -2.7, beta ~ 0.45, omega_v ~ 1.82,
    V ~ 0.0873`` (``V`` in ``eps^2 l/t_m``).

    Raises
    ------
    ParameterError
        ``case`` is not one of ``I``, ``II``, ``III``.
    NumericalError
        The Newton iteration did not converge (case III: from any start).

    Examples
    --------
    >>> from magswim import leading_order_optimum
    >>> best = leading_order_optimum("I")
    >>> round(best.alpha, 6), round(best.V_norm, 6)
    (5.0, 0.05)
    """
    key = _case(case)
    return {"I": _case_I, "II": _case_II, "III": _case_III}[key]()


__all__ = [
    "CASES",
    "CASE_III_STARTS",
    "FREE_PARAMETERS",
    "Optimum",
    "design_point",
    "leading_order_optimum",
]
