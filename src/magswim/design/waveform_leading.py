"""The leading-order optimal waveform of a two-link swimmer (a start of
:func:`magswim.design.waveform.optimal_waveform`, and the ``eps_max -> 0`` limit its tests check).

At leading order the speed is a quadratic form in the coefficients of ``b_y``
(:mod:`magswim.theory.waveform`), ``V_norm = sum_n g(n omega) (c_n^2 + s_n^2)``, independent of
``eps_max`` in units of ``eps_max^2 l/t_m``.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import optimize

from magswim import _validation as check
from magswim.design.waveform_problem import (
    WaveformProblem,
    WaveformSwimmer,
    constraint_name,
    peak_values,
)
from magswim.theory import waveform as lo

#: Search range of the fundamental: ``omega_v/50 .. 50 omega_v`` (``omega_v`` the best single
#: harmonic's frequency), below ``max_frequency`` where given.
FREQUENCY_SPAN = 50.0
#: Phases per harmonic at which the peak limit is enforced while the many starts are optimised
#: (at least 64); the best of them is then polished on the full grid of
#: :data:`~magswim.design.waveform_problem.GRID_PER_HARMONIC` phases per harmonic. SLSQP's cost
#: grows with the square of the number of constraints, so the coarse grid makes ``H = 16``
#: about 16 times faster.
START_GRID_PER_HARMONIC = 16


def log_omega_bounds(w_v: float, max_frequency: float | None) -> tuple[float, float]:
    """Bounds of ``log(omega t_m)``: ``omega_v/50 .. min(50 omega_v, max_frequency)``; a
    ``max_frequency`` below ``omega_v/50`` gives the two decades below it."""
    hi = math.log(w_v * FREQUENCY_SPAN)
    if max_frequency is not None:
        hi = min(hi, math.log(max_frequency))
    low = math.log(w_v / FREQUENCY_SPAN)
    if low >= hi:
        low = hi - math.log(100.0)
    return low, hi


def _objective(prob: WaveformProblem, alpha: float, beta: float):  # noqa: ANN202
    """``-V_norm`` of the quadratic form and its gradient in the variables of ``prob``."""
    H = prob.H

    def neg(x: np.ndarray) -> float:
        w, c, s, _, _ = prob.unpack(x)
        return -lo.leading_order_speed(alpha=alpha, beta=beta, omega=w, by_cos=c, by_sin=s)

    def neg_jac(x: np.ndarray) -> np.ndarray:
        w, c, s, _, _ = prob.unpack(x)
        gw = lo.harmonic_weights(alpha=alpha, beta=beta, omega=w, harmonics=H)
        h = 1e-6
        gp = lo.harmonic_weights(alpha=alpha, beta=beta, omega=w * (1 + h), harmonics=H)
        gm = lo.harmonic_weights(alpha=alpha, beta=beta, omega=w * (1 - h), harmonics=H)
        dg = (gp - gm) / (2 * h)  # d g / d log omega
        g = {"omega": np.sum((c**2 + s**2) * dg) / w, "by_cos": 2 * c * gw, "by_sin": 2 * s * gw}
        return -prob._grad_x(w, g)

    return neg, neg_jac


def _shapes(constraint: str, H: int, rng: np.random.Generator) -> list[np.ndarray]:
    """Starting shapes: the quadratic form is convex, so there are many KKT points on the
    boundary (the sinusoid is one under the peak limit); start from sinusoids flattened by odd
    harmonics, square waves and random waveforms (under the RMS limit from random mixtures of
    every harmonic)."""
    n = np.arange(1, H + 1)
    odd = n % 2 == 1
    if constraint == "rms":
        return [rng.uniform(0.2, 1.0, H) for _ in range(6)]
    shapes = [np.eye(H)[0]]
    for a in (1 / 9, 1 / 6, 1 / 4):
        shapes.append(np.where(n == 1, 1.0, 0.0) + np.where(n == 3, a, 0.0))
    shapes.append(np.where(odd, 4 / (np.pi * n), 0.0))
    shapes += [np.where(odd, rng.normal(size=H) / n, 0.0) for _ in range(4)]
    return shapes


def _start(constraint: str, shape: np.ndarray, rng: np.random.Generator):  # noqa: ANN202
    """Coefficients ``(c, s)`` of a start on the limit."""
    H = shape.size
    if constraint == "rms":
        c = rng.uniform(-1, 1, H) * shape
        c[0] = 0.0  # the phase gauge
        s = shape * np.sign(rng.uniform(-1, 1, H))
        size = math.sqrt(float(np.sum(c**2 + s**2)))
        return c / size, s / size
    return np.zeros(H), shape / peak_values(np.zeros(H), shape)[0]


def _slsqp(neg, neg_jac, prob: WaveformProblem, x0: np.ndarray):  # noqa: ANN001, ANN202
    return optimize.minimize(
        neg, x0, jac=neg_jac, method="SLSQP",
        bounds=[prob.bounds] + [(-2.0, 2.0)] * (prob.size - 1),
        constraints=prob.constraints(), options={"ftol": 1e-14, "maxiter": 500},
    )  # fmt: skip


def leading_order_waveform(
    *,
    alpha: float,
    beta: float,
    eps_max: float = 1.0,
    harmonics: int = 5,
    constraint: str = "peak",
    max_frequency: float | None = None,
) -> tuple[float, np.ndarray, np.ndarray, float]:
    """The optimum of the leading-order quadratic form (:mod:`magswim.theory.waveform`) under the
    same limit on ``b_y`` (``b_x`` constant): ``(omega, by_cos, by_sin, V_norm)``, ``V_norm`` in
    units of ``eps_max^2 l/t_m`` (independent of ``eps_max`` at this order).

    SLSQP from several starts maximises the convex quadratic form on the ball
    ``sum_n (c_n^2 + s_n^2) <= 1`` (``"rms"``; the theory says the optimum is one harmonic at
    ``n omega = omega_v``, and the tests check the optimiser finds it from random mixtures) or
    on the polytope ``|b_y(t_k)| <= 1`` (``"peak"``; the starts on a coarser polytope of
    :data:`START_GRID_PER_HARMONIC` phases per harmonic, the best polished on the full one).
    ``harmonics`` is at most :data:`~magswim.parameters.field.MAX_HARMONICS`.
    """
    from magswim.parameters.field import MAX_HARMONICS

    constraint = constraint_name(constraint)
    H = check.integer("harmonics", harmonics, minimum=1, maximum=MAX_HARMONICS)
    wv = lo.best_single_harmonic_frequency(alpha=alpha, beta=beta)
    if max_frequency is not None:
        max_frequency = check.positive("max_frequency", max_frequency)
    sw = WaveformSwimmer(lambda f: None, 1.0, 1.0, 1.0, alpha, beta)  # type: ignore[arg-type,return-value]
    bounds = log_omega_bounds(wv, max_frequency)
    prob = WaveformProblem(sw, H, constraint, 1.0, None, False, bounds)
    coarse = prob
    if constraint == "peak":
        n_coarse = max(64, START_GRID_PER_HARMONIC * H)
        coarse = WaveformProblem(sw, H, constraint, 1.0, None, False, bounds, n_grid=n_coarse)
    neg, neg_jac = _objective(prob, alpha, beta)
    rng = np.random.default_rng(0)
    best = None
    for w0 in (wv, wv / 2, wv * 0.7, wv * 1.4):
        w0 = min(max(w0, math.exp(bounds[0])), math.exp(bounds[1]))
        for shape in _shapes(constraint, H, rng):
            if not np.any(shape):
                continue
            c, s = _start(constraint, shape, rng)
            res = _slsqp(neg, neg_jac, coarse, prob.pack(w0, c, s))
            if best is None or res.fun < best.fun:
                best = res
    if coarse is not prob:  # polish on the full grid
        w, c, s, _, _ = prob.unpack(best.x)  # type: ignore[union-attr]
        size = max(peak_values(c, s)[0], 1.0)
        best = _slsqp(neg, neg_jac, prob, prob.pack(w, c / size, s / size))
    w, c, s, _, _ = prob.unpack(best.x)  # type: ignore[union-attr]
    size = peak_values(c, s)[0] if constraint == "peak" else math.sqrt(float(np.sum(c**2 + s**2)))
    c, s = c / max(size, 1.0), s / max(size, 1.0)
    return w, c, s, lo.leading_order_speed(alpha=alpha, beta=beta, omega=w, by_cos=c, by_sin=s)


__all__ = [
    "FREQUENCY_SPAN",
    "START_GRID_PER_HARMONIC",
    "leading_order_waveform",
    "log_omega_bounds",
]
