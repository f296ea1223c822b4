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
from collections.abc import Callable
from dataclasses import asdict, dataclass

import numpy as np
from scipy import optimize

from magswim import _validation as check
from magswim import theory
from magswim.errors import NumericalError, ParameterError
from magswim.model.chain import ChainModel
from magswim.parameters.field import FourierField
from magswim.solvers.periodic import periodic_orbit
from magswim.solvers.periodic.sensitivity import orbit_sensitivity
from magswim.theory import waveform as lo

#: The coil-limit constraints.
CONSTRAINTS = ("peak", "rms")

#: Optimisation grid per harmonic (phases at which the peak limit is enforced).
GRID_PER_HARMONIC = 64
#: Refinement factor of the verification grid.
VERIFY_FACTOR = 16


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


def waveform_field(b_x, omega, by_cos, by_sin, bx_cos=None, bx_sin=None) -> FourierField:  # noqa: ANN001
    """``FourierField(b_x, omega, by_cos=..., by_sin=..., [bx_cos=..., bx_sin=...])``."""
    kw = {"by_cos": list(by_cos), "by_sin": list(by_sin)}
    if bx_cos is not None:
        kw |= {"bx_cos": list(bx_cos), "bx_sin": list(bx_sin)}
    return FourierField(b_x, omega, **kw)


# ----------------------------------------------------------------------------- the swimmer
@dataclass(frozen=True)
class WaveformSwimmer:
    """A swimmer for :func:`optimal_waveform`: ``model_for(field)`` builds its model in a
    :class:`FourierField`; ``b_x`` [model field unit], ``t_m`` [model time] and ``length``
    [model length] are the units of the normalisation; ``alpha, beta`` its groups (NaN unless
    two equal links)."""

    model_for: Callable[[FourierField], ChainModel]
    b_x: float  # reference field [model units]
    t_m: float  # [model time]
    length: float  # [model length]
    alpha: float
    beta: float
    batched: bool = False  # model_for accepts a batch of waveforms


def waveform_swimmer(alpha: object, beta: object, device: object) -> WaveformSwimmer:
    """The :class:`WaveformSwimmer` of ``alpha, beta`` (dimensionless two-link) or a device."""
    if device is not None:
        if alpha is not None or beta is not None:
            raise ParameterError("alpha, beta", (alpha, beta), "not given with a device")
        from magswim.model.device import joint_law
        from magswim.parameters import units
        from magswim.parameters.device import Device, load_device

        dev = device if isinstance(device, Device) else load_device(str(device))
        sw = dev.swimmer()
        joints = tuple(joint_law(j) for j in dev.joints)
        length = float(np.mean(sw.lengths))
        h_front = sw.magnetizations[-1]
        if h_front == 0:
            raise ParameterError("device", dev.name, "a magnetised front link (t_m needs h_N)")
        t_m = float(
            units.visco_magnetic_time(length=length, c_t=sw.c_t, b_x=dev.field.b_x, h2=h_front)
        )
        try:
            g = dev.groups()
            a, b = float(g["alpha"]), float(g["beta"])
        except ParameterError:
            a = b = math.nan
        return WaveformSwimmer(
            lambda f: ChainModel(sw, f, joints), dev.field.b_x, t_m, length, a, b
        )
    if alpha is None or beta is None:
        raise ParameterError("alpha, beta", (alpha, beta), "both given (or a device)")
    a = check.finite("alpha", alpha)
    b = check.finite("beta", beta)
    if not theory.is_stable(alpha=a, beta=b):
        raise ParameterError("alpha, beta", (a, b), theory.STABLE_REGION)
    return WaveformSwimmer(
        lambda f: ChainModel.dimensionless(alpha=a, beta=b, field=f), 1.0, 1.0, 1.0, a, b, True
    )


# ----------------------------------------------------------------------------- the problem
class _Problem:
    """Variables ``x = (log omega t_m, by_sin_1, by_cos_2, by_sin_2, ..., [bx_cos, bx_sin])``
    (``by_cos_1 = 0`` fixes the phase), the objective ``-V_norm`` with its adjoint gradient and
    the constraints."""

    def __init__(
        self,
        swimmer: WaveformSwimmer,
        harmonics: int,
        constraint: str,
        eps_max: float,
        b_max: float | None,
        vary_bx: bool,
        log_omega_bounds: tuple[float, float],
    ) -> None:
        self.sw = swimmer
        self.H = harmonics
        self.constraint = constraint
        self.eps_max = eps_max
        self.b_max = b_max
        self.vary_bx = vary_bx
        self.bounds = log_omega_bounds
        n_grid = max(256, GRID_PER_HARMONIC * harmonics)
        self.s = 2 * np.pi * np.arange(n_grid) / n_grid
        n = np.arange(1, harmonics + 1)
        self.cos = np.cos(np.outer(self.s, n))
        self.sin = np.sin(np.outer(self.s, n))
        self.evaluations = 0
        self._cache: dict[bytes, tuple] = {}

    # layout ------------------------------------------------------------------------
    @property
    def size(self) -> int:
        return 1 + (2 * self.H - 1) + (2 * self.H if self.vary_bx else 0)

    def unpack(self, x: np.ndarray) -> tuple[float, np.ndarray, np.ndarray, np.ndarray | None, ...]:
        H = self.H
        w = math.exp(float(x[0]))
        by_cos = np.concatenate([[0.0], x[2 : 2 * H : 2]])
        by_sin = np.concatenate([[x[1]], x[3 : 2 * H : 2]])
        if self.vary_bx:
            bx_cos, bx_sin = x[2 * H : 3 * H], x[3 * H : 4 * H]
            return w, by_cos, by_sin, np.asarray(bx_cos), np.asarray(bx_sin)
        return w, by_cos, by_sin, None, None

    def pack(self, w, by_cos, by_sin, bx_cos=None, bx_sin=None) -> np.ndarray:  # noqa: ANN001
        H = self.H
        by_cos = np.pad(np.asarray(by_cos, float), (0, H - len(by_cos)))
        by_sin = np.pad(np.asarray(by_sin, float), (0, H - len(by_sin)))
        x = np.zeros(self.size)
        x[0] = math.log(w)
        x[1] = by_sin[0]
        x[2 : 2 * H : 2] = by_cos[1:]
        x[3 : 2 * H : 2] = by_sin[1:]
        if self.vary_bx:
            x[2 * H : 3 * H] = np.zeros(H) if bx_cos is None else bx_cos
            x[3 * H : 4 * H] = np.zeros(H) if bx_sin is None else bx_sin
        return x

    def _grad_x(self, w: float, g: dict[str, np.ndarray]) -> np.ndarray:
        """Gradient with respect to ``x`` from gradients by coefficient name."""
        H = self.H
        out = np.zeros(self.size)
        out[0] = w * g["omega"]
        out[1] = g["by_sin"][0]
        out[2 : 2 * H : 2] = g["by_cos"][1:]
        out[3 : 2 * H : 2] = g["by_sin"][1:]
        if self.vary_bx:
            out[2 * H : 3 * H] = g["bx_cos"]
            out[3 * H : 4 * H] = g["bx_sin"]
        return out

    def field(self, x: np.ndarray) -> FourierField:
        w, c, s, xc, xs = self.unpack(x)
        return waveform_field(self.sw.b_x, w / self.sw.t_m, c, s, xc, xs)

    # objective ---------------------------------------------------------------------
    def evaluate(self, x: np.ndarray) -> tuple[float, np.ndarray, object]:
        """``V_norm``, its gradient in ``x`` and the orbit (``-inf``-like penalty where the
        orbit is not a stable periodic orbit)."""
        key = np.asarray(x, dtype=float).tobytes()
        if key in self._cache:
            return self._cache[key]
        model = self.sw.model_for(self.field(x))
        orbit = periodic_orbit(model)
        self.evaluations += 1
        scale = self.sw.t_m / (self.eps_max**2 * self.sw.length)
        if not orbit.status.ok:
            out = (-1.0, np.zeros(self.size), orbit)
        else:
            sens = orbit_sensitivity(model, orbit, harmonics=self.H)
            g = {k: np.asarray(v) * scale for k, v in sens.dV.items()}
            g["omega"] = g["omega"] / self.sw.t_m  # d/d(omega t_m)
            w = math.exp(float(x[0]))
            out = (float(orbit.V) * scale, self._grad_x(w, g), orbit)
        self._cache = {key: out}
        return out

    def fun(self, x: np.ndarray) -> float:
        return -self.evaluate(x)[0]

    def jac(self, x: np.ndarray) -> np.ndarray:
        return -self.evaluate(x)[1]

    # constraints -------------------------------------------------------------------
    def _by_rows(self) -> np.ndarray:
        """``b_y`` at the grid phases as ``rows @ x`` (the omega entry has zero weight)."""
        H = self.H
        rows = np.zeros((self.s.size, self.size))
        rows[:, 1] = self.sin[:, 0]
        rows[:, 2 : 2 * H : 2] = self.cos[:, 1:]
        rows[:, 3 : 2 * H : 2] = self.sin[:, 1:]
        return rows

    def constraints(self) -> list[dict]:
        H = self.H
        by = self._by_rows()
        if self.constraint == "rms":
            idx = np.r_[1 : 2 * H] if not self.vary_bx else np.r_[1 : self.size]
            e2 = self.eps_max**2

            def rms(x: np.ndarray) -> np.ndarray:
                return np.array([e2 - np.sum(x[idx] ** 2)])

            def rms_jac(x: np.ndarray) -> np.ndarray:
                j = np.zeros((1, self.size))
                j[0, idx] = -2 * x[idx]
                return j

            return [{"type": "ineq", "fun": rms, "jac": rms_jac}]
        if not self.vary_bx:
            e = self.eps_max
            a = np.vstack([-by, by])
            return [{"type": "ineq", "fun": lambda x: e + a @ x, "jac": lambda x: a}]
        bx = np.zeros((self.s.size, self.size))
        bx[:, 2 * H : 3 * H] = self.cos
        bx[:, 3 * H : 4 * H] = self.sin
        b2 = self.b_max**2  # type: ignore[operator]

        def mag(x: np.ndarray) -> np.ndarray:
            return b2 - (1.0 + bx @ x) ** 2 - (by @ x) ** 2

        def mag_jac(x: np.ndarray) -> np.ndarray:
            return -2 * (1.0 + bx @ x)[:, None] * bx - 2 * (by @ x)[:, None] * by

        return [{"type": "ineq", "fun": mag, "jac": mag_jac}]


# ----------------------------------------------------------------------------- verification
def peak_values(by_cos, by_sin, bx_cos=None, bx_sin=None, *, n: int = 4096) -> tuple[float, float]:  # noqa: ANN001
    """``max_t |b_y(t)|`` and ``max_t |B(t)|`` (``b_x`` mean 1, units of ``b_x``) of a waveform,
    on ``n`` phases refined by Newton's method at the largest samples (to rounding)."""
    c = np.asarray(by_cos, float)
    s = np.asarray(by_sin, float)
    xc = np.zeros_like(c) if bx_cos is None else np.asarray(bx_cos, float)
    xs = np.zeros_like(s) if bx_sin is None else np.asarray(bx_sin, float)
    k = np.arange(1, c.size + 1)

    def comps(t: np.ndarray, d: int = 0) -> tuple[np.ndarray, np.ndarray]:
        # d-th derivative of (b_x - 1, b_y) at phases t
        kt = np.outer(t, k)
        f = k**d
        cc, ss = np.cos(kt + d * np.pi / 2), np.sin(kt + d * np.pi / 2)
        return (cc * xc * f + ss * xs * f).sum(-1), (cc * c * f + ss * s * f).sum(-1)

    def refine(g: Callable, t0: np.ndarray) -> float:
        # maximise g(t) = value^2 by Newton on g' = 0 from the best samples
        t = t0.copy()
        for _ in range(8):
            g0, g1, g2 = g(t)
            t = t - np.where(g2 < 0, g1 / np.where(g2 < 0, g2, 1.0), 0.0)
        return float(np.sqrt(np.max(g(t)[0])))

    ts = 2 * np.pi * np.arange(n) / n

    def g_by(t: np.ndarray) -> tuple:
        y, y1, y2 = comps(t)[1], comps(t, 1)[1], comps(t, 2)[1]
        return y * y, 2 * y * y1, 2 * (y1 * y1 + y * y2)

    def g_b(t: np.ndarray) -> tuple:
        (x, y), (x1, y1), (x2, y2) = comps(t), comps(t, 1), comps(t, 2)
        x = x + 1.0
        return x * x + y * y, 2 * (x * x1 + y * y1), 2 * (x1 * x1 + x * x2 + y1 * y1 + y * y2)

    out = []
    for g in (g_by, g_b):
        vals = g(ts)[0]
        top = ts[np.argsort(vals)[-8:]]
        out.append(max(refine(g, top), float(np.sqrt(vals.max()))))
    return out[0], out[1]


# ----------------------------------------------------------------------------- leading order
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
    on the polytope ``|b_y(t_k)| <= 1`` (``"peak"``).
    """
    constraint = _constraint(constraint)
    H = check.integer("harmonics", harmonics, minimum=1)
    wv = lo.best_single_harmonic_frequency(alpha=alpha, beta=beta)
    w_hi = math.inf if max_frequency is None else float(max_frequency)
    sw = WaveformSwimmer(lambda f: None, 1.0, 1.0, 1.0, alpha, beta)  # type: ignore[arg-type,return-value]
    lo_b = (math.log(wv) - math.log(50.0), min(math.log(wv) + math.log(50.0), math.log(w_hi)))
    prob = _Problem(sw, H, constraint, 1.0, None, False, lo_b)
    n = np.arange(1, H + 1)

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

    # the quadratic form is convex: many KKT points on the boundary (the sinusoid is one under
    # the peak limit), so start from sinusoids flattened by odd harmonics, square waves and
    # random waveforms (under the RMS limit from random mixtures of every harmonic)
    rng = np.random.default_rng(0)
    odd = n % 2 == 1
    if constraint == "rms":
        shapes = [rng.uniform(0.2, 1.0, H) for _ in range(6)]
    else:
        shapes = [np.eye(H)[0]]
        for a in (1 / 9, 1 / 6, 1 / 4):
            shapes.append(np.where(n == 1, 1.0, 0.0) + np.where(n == 3, a, 0.0))
        shapes.append(np.where(odd, 4 / (np.pi * n), 0.0))
        shapes += [np.where(odd, rng.normal(size=H) / n, 0.0) for _ in range(4)]
    best = None
    for w0 in (wv, wv / 2, wv * 0.7, wv * 1.4):
        w0 = min(w0, w_hi)
        for shape in shapes:
            if not np.any(shape[:H]):
                continue
            if constraint == "rms":
                c = rng.uniform(-1, 1, H) * shape
                c[0] = 0.0  # the phase gauge
                s = shape * np.sign(rng.uniform(-1, 1, H))
                size = math.sqrt(float(np.sum(c**2 + s**2)))
                c, s = c / size, s / size
            else:
                c, s = np.zeros(H), shape[:H] / peak_values(np.zeros(H), shape[:H])[0]
            x0 = prob.pack(w0, c, s)
            res = optimize.minimize(
                neg, x0, jac=neg_jac, method="SLSQP",
                bounds=[prob.bounds] + [(-2.0, 2.0)] * (prob.size - 1),
                constraints=prob.constraints(), options={"ftol": 1e-14, "maxiter": 500},
            )  # fmt: skip
            if best is None or res.fun < best.fun:
                best = res
    w, c, s, _, _ = prob.unpack(best.x)  # type: ignore[union-attr]
    size = peak_values(c, s)[0] if constraint == "peak" else math.sqrt(float(np.sum(c**2 + s**2)))
    c, s = c / max(size, 1.0), s / max(size, 1.0)
    return w, c, s, lo.leading_order_speed(alpha=alpha, beta=beta, omega=w, by_cos=c, by_sin=s)


# ----------------------------------------------------------------------------- exact
def _constraint(name: object) -> str:
    key = str(name).lower()
    if key not in CONSTRAINTS:
        raise ParameterError("constraint", name, "one of peak, rms")
    return key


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
        Limit on ``|b_y|`` (peak) or on ``sqrt 2`` RMS, in units of ``b_x``; > 0.
    harmonics
        Number of harmonics ``H >= 1`` of the waveform.
    constraint
        ``"peak"`` or ``"rms"``.
    vary_bx
        Optimise ``b_x(t)`` too (its mean stays ``b_x``); the peak limit is then
        ``|B(t)| <= max_field``.
    max_field
        ``B_max`` in units of ``b_x`` (default ``sqrt(1 + eps_max^2)``, the paper field's peak
        magnitude); only with ``vary_bx``.
    max_frequency
        Upper bound on the fundamental ``omega`` [1/t_m] (default ``50 omega_v``, or for a device
        ``50`` times the best sinusoid's frequency scale).
    maxiter
        SLSQP iterations per start.

    Returns
    -------
    WaveformOptimum
    """
    constraint = _constraint(constraint)
    H = check.integer("harmonics", harmonics, minimum=1)
    eps_max = check.positive("eps_max", eps_max)
    sw = waveform_swimmer(alpha, beta, device)
    if max_field is not None and not vary_bx:
        raise ParameterError("max_field", max_field, "given only with vary_bx")
    b_max = None
    if vary_bx and constraint == "peak":
        b_max = math.sqrt(1 + eps_max**2) if max_field is None else float(max_field)
        if not b_max > 1.0:
            raise ParameterError("max_field", max_field, "> b_x (the mean field alone reaches it)")
    two_link = not math.isnan(sw.alpha)
    wv = lo.best_single_harmonic_frequency(alpha=sw.alpha, beta=sw.beta) if two_link else 1.0
    hi = math.log(wv * 50.0)
    if max_frequency is not None:
        mf = check.positive("max_frequency", max_frequency)
        hi = math.log(mf)
    bounds = (math.log(wv / 50.0), hi)
    if bounds[0] >= bounds[1]:
        bounds = (bounds[1] - math.log(100.0), bounds[1])
    amp = eps_max if b_max is None else math.sqrt(b_max**2 - 1.0)
    w_sin, v_sin, n_sin = _best_sinusoid(sw, amp, eps_max, bounds, wv)
    prob = _Problem(sw, H, constraint, eps_max, b_max, vary_bx, bounds)
    starts = [prob.pack(w_sin, [0.0], [amp])]
    if two_link:
        w0, c0, s0, _ = leading_order_waveform(
            alpha=sw.alpha, beta=sw.beta, harmonics=H, constraint=constraint,
            max_frequency=math.exp(bounds[1]),
        )  # fmt: skip
        starts.insert(0, prob.pack(min(max(w0, math.exp(bounds[0])), math.exp(bounds[1])),
                                   c0 * amp, s0 * amp))  # fmt: skip
    elif H > 1 and constraint == "peak":
        n = np.arange(1, H + 1)
        s = np.where(n % 2 == 1, 4 / (np.pi * n), 0.0)
        s = s * amp / peak_values(np.zeros(H), s)[0]
        starts.append(prob.pack(w_sin, np.zeros(H), s))
    var_bound = 2.0 * max(amp, eps_max, b_max or 0.0)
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
    # verify the limit on a finer grid; remove the overshoot between the optimisation's phases
    w, c, s, xc, xs = prob.unpack(best)
    fine = VERIFY_FACTOR * prob.s.size
    pk_y, pk_b = peak_values(c, s, xc, xs, n=fine)
    factor = 1.0
    if constraint == "peak" and not vary_bx and pk_y > eps_max:
        factor = eps_max / pk_y
    elif constraint == "peak" and vary_bx and pk_b > b_max:  # type: ignore[operator]
        lo_f, hi_f = 0.0, 1.0  # |B| is not homogeneous in the oscillation: bisect the scale
        for _ in range(60):
            mid = 0.5 * (lo_f + hi_f)
            ok = peak_values(c * mid, s * mid, xc * mid, xs * mid, n=fine)[1] <= b_max
            lo_f, hi_f = (mid, hi_f) if ok else (lo_f, mid)
        factor = lo_f
    if factor != 1.0:
        c, s = c * factor, s * factor
        xc, xs = (None, None) if xc is None else (xc * factor, xs * factor)
        best = prob.pack(w, c, s, xc, xs)
        message += f"; scaled by {factor:.9f} to the limit on the verification grid"
    v, _, orbit = prob.evaluate(best)
    if not orbit.status.ok:  # pragma: no cover - a scaled optimum stays inside the stable set
        raise NumericalError(f"optimal waveform: {orbit.summary()}", orbit.status)
    pk_y, pk_b = peak_values(c, s, xc, xs, n=fine)
    rms = math.sqrt(0.5 * float(np.sum(c**2 + s**2)))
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
        constraint=constraint,
        eps_max=eps_max,
        max_field=b_max,
        harmonics=H,
        vary_bx=bool(vary_bx),
        max_abs_b_y=pk_y,
        max_abs_B=pk_b,
        rms_b_y=rms,
        X_norm=float(orbit.X) / (eps_max**2 * sw.length),
        floquet_max=float(np.max(np.abs(orbit.floquet_multipliers))),
        alpha=sw.alpha,
        beta=sw.beta,
        t_m=sw.t_m,
        length=sw.length,
        evaluations=prob.evaluations + n_sin,
        message=message,
    )


__all__ = [
    "CONSTRAINTS",
    "WaveformOptimum",
    "WaveformSwimmer",
    "waveform_field",
    "waveform_swimmer",
    "leading_order_waveform",
    "optimal_waveform",
    "peak_values",
]
