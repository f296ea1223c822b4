"""Optimal actuation: the periodic field waveform that makes a swimmer fastest under a coil limit.

The paper drives the swimmer with ``b_y = eps b_x sin(omega t)``. Here ``b_y(t)`` (and with
``vary_bx`` also ``b_x(t)``) is a finite Fourier series in ``omega t`` (a
:class:`~magswim.parameters.field.FourierField`), and :func:`optimal_waveform` maximises the
exact speed ``V`` (the periodic orbit by harmonic balance, :func:`magswim.periodic_orbit`) over
the coefficients and ``omega`` subject to

* ``"peak"`` (default): ``max_t |b_y(t)| <= eps_max b_x``; with ``vary_bx``
  ``max_t |B(t)| <= B_max``. Enforced at ``64 H`` (at least 256) equispaced phases during the
  optimisation (linear constraints for ``b_y``), then verified on ``16`` times as many phases
  refined by Newton's method on ``d/dt b_y^2 = 0``; the small overshoot between the optimisation
  grid's points (``< 0.2 %``) is removed by scaling the oscillating part down, and the speed is
  solved again there;
* ``"rms"``: the RMS of the oscillation of ``b_y`` (with ``vary_bx``: of ``B``) at most
  ``eps_max b_x/sqrt 2``, the sinusoid's.

Gradients are exact: the adjoint of the harmonic-balance equations
(:func:`magswim.solvers.periodic.sensitivity.orbit_sensitivity`, one extra linear solve per
evaluation); SciPy's SLSQP. The phase is fixed by ``by_cos_1 = 0`` (a time shift changes no
speed). Only stable orbits count: a point whose orbit is not a stable periodic orbit (Floquet
multipliers, eq.-5 stability) is rejected by the line search. Starts: the leading-order
optimum of the same problem (:mod:`magswim.theory.waveform`: a quadratic form in the
coefficients) for two-link swimmers, the best sinusoid, and a square-like wave.

Speeds are reported as ``V_norm = V/(eps_max^2 l/t_m)`` (a sinusoid of amplitude ``eps_max`` at
the same frequency gives the usual ``V_norm`` of eq. 8), frequencies in ``1/t_m``. For a device
``l`` is the mean link length and ``t_m = 4 c_t l^3/(3 b_x h_N)`` with the front link's moment.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from scipy import optimize

from magswim import _validation as check
from magswim.design.waveform_leading import leading_order_waveform
from magswim.design.waveform_problem import (
    CONSTRAINTS,
    GRID_PER_HARMONIC,
    VERIFY_FACTOR,
    WaveformProblem,
    WaveformSwimmer,
    constraint_name,
    peak_values,
    waveform_field,
    waveform_swimmer,
)
from magswim.errors import NumericalError, ParameterError
from magswim.parameters.field import MAX_HARMONICS, FourierField
from magswim.solvers.periodic import periodic_orbit
from magswim.theory import waveform as lo

#: Range of ``eps_max`` (units of ``b_x``): below ``1e-3`` the optimum is the leading order's
#: (:func:`leading_order_waveform`) to ``1e-6`` and the optimiser's steps in the coefficients
#: would be at its tolerances; above ``10`` the oscillation is ten times the constant field.
EPS_MAX_RANGE = (1e-3, 10.0)
#: Range of ``max_frequency`` [1/t_m] (the periodic solver's range of ``omega``).
FREQUENCY_RANGE = (1e-12, 1e12)


@dataclass(frozen=True)
class WaveformOptimum:
    """The fastest waveform found, with the best sinusoid under the same limit.

    Attributes
    ----------
    omega
        Fundamental angular frequency [1/t_m].
    V_norm
        ``V/(eps_max^2 l/t_m)`` of the optimal waveform.
    V_norm_sinusoid, omega_sinusoid
        The same for the best sinusoid ``b_y = A sin(omega t)`` under the same limit (``A =
        eps_max``; with ``vary_bx`` and a peak limit ``A = sqrt(B_max^2 - b_x^2)``), its
        frequency optimised.
    gain
        ``V_norm/V_norm_sinusoid``.
    by_cos, by_sin
        Coefficients of ``cos(n omega t)``, ``sin(n omega t)`` of ``b_y``, ``n = 1..H``, in units
        of ``b_x``.
    bx_cos, bx_sin
        The same for ``b_x`` (mean ``b_x``) with ``vary_bx``; ``None`` otherwise.
    constraint, eps_max, max_field, harmonics, vary_bx
        The problem: limit kind, ``eps_max`` (units of ``b_x``), ``B_max`` (units of ``b_x``,
        with ``vary_bx`` and a peak limit), ``H``.
    max_abs_b_y, max_abs_B, rms_b_y
        Verified on the fine grid (units of ``b_x``).
    X_norm
        ``X/(eps_max^2 l)``.
    floquet_max
        Largest Floquet multiplier modulus of the optimal orbit (< 1: stable).
    alpha, beta
        The swimmer's groups (two equal links), else NaN.
    t_m, length
        Units of time [s] and length [m] of the normalisation (1 for dimensionless swimmers).
    evaluations
        Periodic solves used.
    message
        Optimiser outcome.
    """

    omega: float
    V_norm: float
    V_norm_sinusoid: float
    omega_sinusoid: float
    gain: float
    by_cos: tuple[float, ...]
    by_sin: tuple[float, ...]
    bx_cos: tuple[float, ...] | None
    bx_sin: tuple[float, ...] | None
    constraint: str
    eps_max: float
    max_field: float | None
    harmonics: int
    vary_bx: bool
    max_abs_b_y: float
    max_abs_B: float
    rms_b_y: float
    X_norm: float
    floquet_max: float
    alpha: float
    beta: float
    t_m: float
    length: float
    evaluations: int
    message: str

    def field(self, b_x: float = 1.0) -> FourierField:
        """The optimal waveform as a :class:`FourierField` (``omega`` in ``1/t_m`` divided by
        ``t_m``; ``b_x`` the reference field, 1 for a dimensionless swimmer)."""
        return waveform_field(
            b_x, self.omega / self.t_m, self.by_cos, self.by_sin, self.bx_cos, self.bx_sin
        )

    def as_dict(self) -> dict[str, object]:
        """The fields as a plain dictionary (tuples as lists)."""
        return {k: (list(v) if isinstance(v, tuple) else v) for k, v in asdict(self).items()}


def _best_sinusoid(sw: WaveformSwimmer, amp: float, eps_max: float, bounds, w_guess: float):  # noqa: ANN001, ANN202
    """Best frequency of ``b_y = amp sin(omega t)``: a scan, then a bounded Brent search."""
    scale = sw.t_m / (eps_max**2 * sw.length)
    count = [0]

    def v(logw: float) -> float:
        count[0] += 1
        orb = periodic_orbit(
            sw.model_for(waveform_field(sw.b_x, math.exp(logw) / sw.t_m, [0.0], [amp]))
        )
        return float(orb.V) * scale if orb.status.ok else -1.0

    lo_w, hi_w = bounds
    guess = min(max(math.log(w_guess), lo_w), hi_w)
    if sw.batched:  # one batched solve of a fine scan
        step = min(0.1, (hi_w - lo_w) / 4)
        grid = np.unique(np.clip(guess + step * np.arange(-40, 41), lo_w, hi_w))
        orb = periodic_orbit(
            sw.model_for(waveform_field(sw.b_x, np.exp(grid) / sw.t_m, [0.0], [amp]))
        )
        count[0] += grid.size
        vals = np.where(orb.success, np.asarray(orb.V) * scale, -1.0)
    else:
        step = min(0.35, (hi_w - lo_w) / 4)
        grid = np.unique(np.clip(guess + step * np.arange(-8, 9), lo_w, hi_w))
        vals = np.array([v(g) for g in grid])
    i = int(np.argmax(vals))
    if vals[i] <= 0:
        raise ParameterError(
            "swimmer", "no stable periodic orbit", "a swimmer with a stable orbit at some frequency"
        )
    a, b = max(grid[i] - step, lo_w), min(grid[i] + step, hi_w)
    res = optimize.minimize_scalar(
        lambda g: -v(g), bounds=(a, b), method="bounded", options={"xatol": 1e-9}
    )
    w, val = (math.exp(res.x), -res.fun) if -res.fun >= vals[i] else (math.exp(grid[i]), vals[i])
    return w, val, count[0]


def _limits(
    constraint: object,
    harmonics: object,
    eps_max: object,
    vary_bx: bool,
    max_field: object,
) -> tuple[str, int, float, float | None]:
    """Validated ``(constraint, H, eps_max, B_max)`` (``B_max`` only with ``vary_bx`` and a peak
    limit)."""
    constraint = constraint_name(constraint)
    H = check.integer("harmonics", harmonics, minimum=1, maximum=MAX_HARMONICS)
    eps_max = check.finite("eps_max", eps_max)
    lo_e, hi_e = EPS_MAX_RANGE
    if not lo_e <= eps_max <= hi_e:
        raise ParameterError("eps_max", eps_max, f"in [{lo_e:g}, {hi_e:g}] (units of b_x)")
    if max_field is not None and not vary_bx:
        raise ParameterError("max_field", max_field, "given only with vary_bx")
    b_max = None
    if vary_bx and constraint == "peak":
        b_max = math.sqrt(1 + eps_max**2) if max_field is None else check.finite(
            "max_field", max_field)  # fmt: skip
        lo_b, hi_b = math.sqrt(1 + lo_e**2), math.sqrt(1 + hi_e**2)
        if not lo_b <= b_max <= hi_b:
            raise ParameterError(
                "max_field", max_field,
                f"in [{lo_b:.9g}, {hi_b:.6g}] (units of b_x: above b_x, which the mean field "
                f"alone reaches, by an oscillation amplitude in [{lo_e:g}, {hi_e:g}])",
            )  # fmt: skip
    return constraint, H, eps_max, b_max


def _frequency_bounds(sw: WaveformSwimmer, max_frequency: object) -> tuple[float, float, float]:
    """``(omega_v, log omega_low, log omega_high)`` of the search (``omega_v = 1`` for a
    device)."""
    two_link = not math.isnan(sw.alpha)
    wv = lo.best_single_harmonic_frequency(alpha=sw.alpha, beta=sw.beta) if two_link else 1.0
    hi = math.log(wv * 50.0)
    if max_frequency is not None:
        mf = check.finite("max_frequency", max_frequency)
        lo_f, hi_f = FREQUENCY_RANGE
        if not lo_f <= mf <= hi_f:
            raise ParameterError("max_frequency", mf, f"in [{lo_f:g}, {hi_f:g}] [1/t_m]")
        hi = math.log(mf)
    low = math.log(wv / 50.0)
    if low >= hi:
        low = hi - math.log(100.0)
    return wv, low, hi


def _starts(
    prob: WaveformProblem, w_sin: float, amp: float, bounds: tuple[float, float]
) -> list[np.ndarray]:
    """The starts: the leading-order optimum (two-link swimmers), the best sinusoid and (a
    device, peak limit) a square-like wave."""
    sw, H = prob.sw, prob.H
    starts = [prob.pack(w_sin, [0.0], [amp])]
    if not math.isnan(sw.alpha):
        w0, c0, s0, _ = leading_order_waveform(
            alpha=sw.alpha, beta=sw.beta, harmonics=H, constraint=prob.constraint,
            max_frequency=math.exp(bounds[1]),
        )  # fmt: skip
        w0 = min(max(w0, math.exp(bounds[0])), math.exp(bounds[1]))
        starts.insert(0, prob.pack(w0, c0 * amp, s0 * amp))
    elif H > 1 and prob.constraint == "peak":
        n = np.arange(1, H + 1)
        s = np.where(n % 2 == 1, 4 / (np.pi * n), 0.0)
        s = s * amp / peak_values(np.zeros(H), s)[0]
        starts.append(prob.pack(w_sin, np.zeros(H), s))
    return starts


def _optimise(
    prob: WaveformProblem, starts: list[np.ndarray], amp: float, maxiter: int
) -> tuple[np.ndarray, str]:
    """SLSQP from each start; the best point (a start where SLSQP did not improve on it)."""
    var_bound = 2.0 * max(amp, prob.eps_max, prob.b_max or 0.0)
    box = [prob.bounds] + [(-var_bound, var_bound)] * (prob.size - 1)
    best, best_v, message = None, -math.inf, ""
    for x0 in starts:
        v0 = prob.evaluate(x0)[0]
        if v0 <= 0 and best is not None:
            continue
        res = optimize.minimize(
            prob.fun, x0, jac=prob.jac, method="SLSQP", bounds=box,
            constraints=prob.constraints(), options={"ftol": 1e-12, "maxiter": maxiter},
        )  # fmt: skip
        cand = res.x if prob.evaluate(res.x)[0] > v0 else x0
        v = prob.evaluate(cand)[0]
        if v > best_v:
            best, best_v, message = cand, v, f"SLSQP: {res.message}"
    if best is None or best_v <= 0:
        raise NumericalError("waveform optimisation found no stable orbit")
    return best, message


def _limit_excess(prob: WaveformProblem, x: np.ndarray, fine: int) -> float:
    """How far the waveform ``x`` is over its limit (``<= 0``: inside), verified on ``fine``
    phases (peak) or exactly (RMS)."""
    _, c, s, xc, xs = prob.unpack(x)
    if prob.constraint == "rms":
        idx = np.r_[1 : 2 * prob.H] if not prob.vary_bx else np.r_[1 : prob.size]
        # the constraint's form, and the reported RMS of b_y (their roundings differ)
        reported = math.sqrt(0.5 * float(np.sum(c**2 + s**2))) - prob.eps_max / math.sqrt(2)
        return max(math.sqrt(float(np.sum(x[idx] ** 2))) - prob.eps_max, reported)
    pk_y, pk_b = peak_values(c, s, xc, xs, n=fine)
    return pk_b - prob.b_max if prob.vary_bx else pk_y - prob.eps_max  # type: ignore[operator]


def _project(prob: WaveformProblem, x: np.ndarray, fine: int) -> tuple[np.ndarray, float]:
    """The waveform ``x`` with its oscillating part scaled onto the limit where it is over it
    (whatever the optimiser's last step did), and the factor: the ratio of the limit to the
    verified peak or RMS (``b_y`` alone is homogeneous in the scale), a bisection for ``|B|``
    with ``vary_bx``; then ulp steps down until the verified value is within the limit."""
    if _limit_excess(prob, x, fine) <= 0:
        return x, 1.0
    w, c, s, xc, xs = prob.unpack(x)

    def scaled(f: float) -> np.ndarray:
        return prob.pack(w, c * f, s * f, None if xc is None else xc * f,
                         None if xs is None else xs * f)  # fmt: skip

    if prob.constraint == "peak" and prob.vary_bx:
        lo_f, hi_f = 0.0, 1.0  # |B| is not homogeneous in the oscillation: bisect the scale
        for _ in range(60):
            mid = 0.5 * (lo_f + hi_f)
            lo_f, hi_f = (mid, hi_f) if _limit_excess(prob, scaled(mid), fine) <= 0 else (lo_f, mid)
        factor = lo_f
    else:
        factor = prob.eps_max / (prob.eps_max + _limit_excess(prob, x, fine))
    for _ in range(64):  # the rounding of the products: a few ulps at most
        if _limit_excess(prob, scaled(factor), fine) <= 0:
            break
        factor *= 1.0 - 2.0**-50
    return scaled(factor), factor


def _result(prob: WaveformProblem, x: np.ndarray, sinusoid: tuple, fine: int,
            message: str) -> WaveformOptimum:  # fmt: skip
    """The :class:`WaveformOptimum` at ``x``: its orbit solved again there, its limit verified on
    ``fine`` phases."""
    sw = prob.sw
    w_sin, v_sin, n_sin = sinusoid
    v, _, orbit = prob.evaluate(x)
    if not orbit.status.ok:  # pragma: no cover - a scaled optimum stays inside the stable set
        raise NumericalError(f"optimal waveform: {orbit.summary()}", orbit.status)
    w, c, s, xc, xs = prob.unpack(x)
    pk_y, pk_b = peak_values(c, s, xc, xs, n=fine)
    return WaveformOptimum(
        omega=w,
        V_norm=v,
        V_norm_sinusoid=float(v_sin),
        omega_sinusoid=w_sin,
        gain=float(v / v_sin),
        by_cos=tuple(map(float, c)),
        by_sin=tuple(map(float, s)),
        bx_cos=None if xc is None else tuple(map(float, xc)),
        bx_sin=None if xs is None else tuple(map(float, xs)),
        constraint=prob.constraint,
        eps_max=prob.eps_max,
        max_field=prob.b_max,
        harmonics=prob.H,
        vary_bx=bool(prob.vary_bx),
        max_abs_b_y=pk_y,
        max_abs_B=pk_b,
        rms_b_y=math.sqrt(0.5 * float(np.sum(c**2 + s**2))),
        X_norm=float(orbit.X) / (prob.eps_max**2 * sw.length),
        floquet_max=float(np.max(np.abs(orbit.floquet_multipliers))),
        alpha=sw.alpha,
        beta=sw.beta,
        t_m=sw.t_m,
        length=sw.length,
        evaluations=prob.evaluations + n_sin,
        message=message,
    )


def optimal_waveform(
    *,
    alpha: float | None = None,
    beta: float | None = None,
    device: object | None = None,
    eps_max: float = 0.4,
    harmonics: int = 5,
    constraint: str = "peak",
    vary_bx: bool = False,
    max_field: float | None = None,
    max_frequency: float | None = None,
    maxiter: int = 200,
) -> WaveformOptimum:
    """Maximise the exact speed over the field waveform (see the module docstring).

    Parameters
    ----------
    alpha, beta
        The two-link swimmer (dimensionless groups; inside the stable region of eq. 5), or
    device
        a :class:`~magswim.parameters.device.Device` or a preset name / file (any N).
    eps_max
        Limit on ``|b_y|`` (peak) or on ``sqrt 2`` RMS, in units of ``b_x``; in
        :data:`EPS_MAX_RANGE`.
    harmonics
        Number of harmonics ``H`` of the waveform, ``1 <= H <=``
        :data:`~magswim.parameters.field.MAX_HARMONICS`.
    constraint
        ``"peak"`` or ``"rms"``.
    vary_bx
        Optimise ``b_x(t)`` too (its mean stays ``b_x``); the peak limit is then
        ``|B(t)| <= max_field``.
    max_field
        ``B_max`` in units of ``b_x`` (default ``sqrt(1 + eps_max^2)``, the paper field's peak
        magnitude); only with ``vary_bx``.
    max_frequency
        Upper bound on the fundamental ``omega`` [1/t_m], in :data:`FREQUENCY_RANGE` (default
        ``50 omega_v``, or for a device ``50`` times the best sinusoid's frequency scale).
    maxiter
        SLSQP iterations per start.

    Returns
    -------
    WaveformOptimum
        On the limit or inside it, verified after the optimisation: an optimum the optimiser
        left outside it (between the optimisation grid's phases, or by its last step) is scaled
        onto it and its orbit solved again there (the ``message`` says by how much).
    """
    constraint, H, eps_max, b_max = _limits(constraint, harmonics, eps_max, vary_bx, max_field)
    maxiter = check.integer("maxiter", maxiter, minimum=1, maximum=10_000)
    sw = waveform_swimmer(alpha, beta, device)
    wv, low, hi = _frequency_bounds(sw, max_frequency)
    bounds = (low, hi)
    amp = eps_max if b_max is None else math.sqrt(b_max**2 - 1.0)
    sinusoid = _best_sinusoid(sw, amp, eps_max, bounds, wv)
    prob = WaveformProblem(sw, H, constraint, eps_max, b_max, vary_bx, bounds)
    best, message = _optimise(prob, _starts(prob, sinusoid[0], amp, bounds), amp, maxiter)
    # verify the limit on a finer grid; project onto it (the overshoot between the
    # optimisation's phases, or the optimiser's last step outside it)
    fine = VERIFY_FACTOR * prob.s.size
    best, factor = _project(prob, best, fine)
    if factor != 1.0:
        message += f"; scaled by {factor:.9f} to the limit on the verification grid"
    return _result(prob, best, sinusoid, fine, message)


__all__ = [
    "CONSTRAINTS",
    "EPS_MAX_RANGE",
    "FREQUENCY_RANGE",
    "GRID_PER_HARMONIC",
    "MAX_HARMONICS",
    "VERIFY_FACTOR",
    "WaveformOptimum",
    "WaveformSwimmer",
    "waveform_field",
    "waveform_swimmer",
    "leading_order_waveform",
    "optimal_waveform",
    "peak_values",
]
