"""Fit a device to a measured speed-frequency curve: best values, uncertainties, identifiability.

The model is the exact finite-amplitude gait (the periodic solver, batched over the measured
frequencies: :func:`magswim.design.curve.device_curve` style, one solve per evaluation) and the fit
is weighted least squares (:func:`scipy.optimize.least_squares`):

    chi^2 = sum_i ((V_model(f_i; p) - V_i) / sigma_i)^2

with ``sigma_i`` the given speed errors (or 1, and then the uncertainties are scaled by the
reduced ``chi^2``, i.e. the errors are estimated from the scatter). Positive quantities (lengths,
drag, viscosity, field components) are fitted in log space; signed ones (magnetic moments, joint
stiffness) linearly, scaled by their start values. Every orbit is checked for stability: a
frequency whose gait is unstable or missing counts as speed 0 during the search, and the best fit
must have a stable gait at every measured frequency.

Uncertainties: the covariance ``s^2 (J^T J)^-1`` at the best fit (``J`` the weighted Jacobian of
the residuals in the fitted variables) gives standard errors and the correlation matrix; the 95 %
interval of each parameter is found by **profile likelihood** (re-fitting the others with the
parameter held fixed until ``chi^2`` rises by the 95 % quantile of ``chi^2_1``, 3.84, times
``s^2``), which is not symmetric where the model is not linear. When ``J`` is rank deficient
(a singular value below ``1e-6`` of the largest) the free parameters are not separately
identifiable: the result says which combination (a product of powers of the parameters) the
data determine and which direction they leave free.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy import optimize, stats

from magswim._numerics import jacobian
from magswim.design.curve import device_curve
from magswim.errors import NumericalError, ParameterError
from magswim.parameters.device import Device, parameter_unit
from magswim.parameters.quantities import key_suffix

#: Relative singular value below which a direction of the parameters is not determined.
IDENTIFIABILITY_RTOL = 1e-6
#: The search stays within this factor of the start values.
SEARCH_RANGE = 1e4
#: Rise of chi^2 (in units of s^2) bounding the 95 % profile-likelihood interval.
PROFILE_DELTA = float(stats.chi2.ppf(0.95, 1))

_SIGNED = {"magnetic_moment", "stiffness"}


@dataclass(frozen=True)
class SpeedData:
    """A measured speed-frequency curve, SI units: ``frequency`` [Hz], ``speed`` [m/s],
    ``error`` [m/s] (``None``: unweighted)."""

    frequency: np.ndarray
    speed: np.ndarray
    error: np.ndarray | None = None
    source: str = "<data>"

    def __post_init__(self) -> None:
        f = np.asarray(self.frequency, dtype=float)
        v = np.asarray(self.speed, dtype=float)
        name = self.source
        if f.ndim != 1 or f.shape != v.shape or f.size == 0:
            raise ParameterError(f"{name}: columns", f.shape, "equal-length 1-D columns")
        if not (np.all(np.isfinite(f)) and np.all(np.isfinite(v))):
            raise ParameterError(f"{name}: values", "NaN/inf", "finite numbers")
        if np.any(f <= 0):
            raise ParameterError(f"{name}: frequency_Hz", float(f[f <= 0][0]), "> 0 [Hz]")
        if np.unique(f).size != f.size:
            dup = float(f[np.flatnonzero(np.diff(np.sort(f)) == 0)[0]])
            raise ParameterError(f"{name}: frequency_Hz", dup, "distinct frequencies (duplicated)")
        object.__setattr__(self, "frequency", f)
        object.__setattr__(self, "speed", v)
        if self.error is not None:
            e = np.asarray(self.error, dtype=float)
            if e.shape != f.shape or not np.all(np.isfinite(e)) or np.any(e <= 0):
                raise ParameterError(f"{name}: speed_err_um_per_s", "", "finite values > 0")
            object.__setattr__(self, "error", e)


def read_speed_csv(path: str | Path) -> SpeedData:
    """Read ``frequency_Hz``, ``speed_um_per_s`` and optional ``speed_err_um_per_s`` columns."""
    path = Path(path)
    name = path.name
    try:
        with path.open(newline="", encoding="utf-8") as fh:
            rows = list(csv.DictReader(fh))
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise ParameterError("data", str(path), "a readable CSV file", str(exc)) from None
    if not rows:
        raise ParameterError(f"{name}", "", "a CSV file with a header and at least one row")
    cols = set(rows[0])
    for need in ("frequency_Hz", "speed_um_per_s"):
        if need not in cols:
            raise ParameterError(f"{name}: {need}", None, "a column of the CSV file")
    weighted = "speed_err_um_per_s" in cols

    def num(row: dict, col: str, i: int) -> float:
        text = (row.get(col) or "").strip()
        try:
            v = float(text)
        except ValueError:
            raise ParameterError(f"{name}: row {i + 2} {col}", text, "a number") from None
        if not math.isfinite(v):
            raise ParameterError(f"{name}: row {i + 2} {col}", text, "a finite number")
        return v

    f = [num(r, "frequency_Hz", i) for i, r in enumerate(rows)]
    v = [num(r, "speed_um_per_s", i) * 1e-6 for i, r in enumerate(rows)]
    e = [num(r, "speed_err_um_per_s", i) * 1e-6 for i, r in enumerate(rows)] if weighted else None
    return SpeedData(np.array(f), np.array(v), None if e is None else np.array(e), name)


@dataclass(frozen=True)
class FittedParameter:
    """One fitted parameter [SI]: value, standard error and 95 % interval (``ci_method`` says
    whether from the profile likelihood or the Jacobian)."""

    path: str
    value: float
    unit: str
    stderr: float
    ci95: tuple[float, float]
    ci_method: str


@dataclass(frozen=True)
class FitResult:
    """The result of :func:`fit_device`.

    ``correlation`` is ordered like ``parameters``; ``identifiable`` is ``False`` when the data
    do not determine every free parameter: ``combinations`` then lists the products of powers of
    the parameters that the data do determine, ``free_directions`` those they leave free
    (exponents of the relative changes, largest 1).
    ``evaluations`` counts model evaluations (each one batched periodic solve over the
    frequencies).
    """

    device: Device
    data: SpeedData
    parameters: dict[str, FittedParameter]
    chi2: float
    dof: int
    correlation: np.ndarray
    identifiable: bool
    combinations: tuple[str, ...]
    free_directions: tuple[str, ...]
    evaluations: int
    weighted: bool
    message: str = ""
    fitted_speed: np.ndarray = field(default_factory=lambda: np.zeros(0))
    x: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    covariance_x: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)), repr=False)
    log_scaled: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool), repr=False)
    scale: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)

    def predict(self, frequencies: object) -> tuple[np.ndarray, np.ndarray]:
        """The fitted model's speed [m/s] at ``frequencies`` [Hz] and the half-width of its 95 %
        confidence band (linear propagation of the parameter covariance, central differences
        in the fitted variables)."""
        f = np.atleast_1d(np.asarray(frequencies, dtype=float))
        base = device_curve(self.device, f)
        v = np.where(base.ok, base.V_m_per_s, np.nan)
        if not self.identifiable:
            return v, np.full_like(v, np.nan)
        free = list(self.parameters)

        def speeds(x: np.ndarray) -> np.ndarray:
            pv = np.where(self.log_scaled, np.exp(np.where(self.log_scaled, x, 0)), x * self.scale)
            c = device_curve(self.device.with_values(dict(zip(free, pv, strict=True))), f)
            return np.where(c.ok, c.V_m_per_s, np.nan)

        jac = jacobian(speeds, self.x, scheme="central", step=1e-5)
        var = np.einsum("fi,ij,fj->f", jac, self.covariance_x, jac)
        q = stats.norm.ppf(0.975) if self.weighted else stats.t.ppf(0.975, max(self.dof, 1))
        return v, q * np.sqrt(np.maximum(var, 0.0))

    @property
    def reduced_chi2(self) -> float:
        return self.chi2 / self.dof if self.dof > 0 else math.nan

    def as_json(self) -> dict:
        """The result as the CLI's JSON object: each parameter's value, standard error and 95 %
        interval in SI units, the unit in the key (``value_N_m``; docs/output.md)."""
        params = {}
        for p in self.parameters.values():
            u = key_suffix(p.unit)
            params[p.path] = {
                f"value_{u}": p.value,
                f"stderr_{u}": p.stderr,
                f"ci95_{u}": list(p.ci95),
                "ci_method": p.ci_method,
                "unit": p.unit,
            }
        return {
            "device": self.device.name,
            "parameters": params,
            "chi2": self.chi2,
            "dof": self.dof,
            "reduced_chi2": self.reduced_chi2,
            "n_points": int(self.data.frequency.size),
            "weighted": self.weighted,
            "identifiable": self.identifiable,
            "identifiable_combinations": list(self.combinations),
            "undetermined_directions": list(self.free_directions),
            "correlation": self.correlation.tolist(),
            "evaluations": self.evaluations,
        }


class _Model:
    """Residuals of the device's speeds in the fitted variables ``x`` (log or scaled)."""

    def __init__(self, device: Device, data: SpeedData, free: Sequence[str]) -> None:
        self.device, self.data, self.free = device, data, list(free)
        self.start = np.array([device.get(p) for p in self.free])
        self.log = np.array([p.split(".")[1] not in _SIGNED for p in self.free])
        self.scale = np.ones(len(self.free))
        for i, (p, v) in enumerate(zip(self.free, self.start, strict=True)):
            if self.log[i]:
                if not v > 0:
                    raise ParameterError(p, v, "> 0 at the start (fitted in log space)")
            else:
                self.scale[i] = abs(v) if v != 0 else _signed_scale(device, p)
        self.sigma = data.error if data.error is not None else np.ones_like(data.speed)
        self.evaluations = 0

    def x0(self) -> np.ndarray:
        return np.where(self.log, np.log(np.abs(self.start)), self.start / self.scale)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Search box: a factor ``SEARCH_RANGE`` either way of the start, keeping each signed
        parameter's sign (one that starts at 0 may take either sign)."""
        x0 = self.x0()
        span = math.log(SEARCH_RANGE)
        lo = np.where(self.log, x0 - span, np.where(x0 > 0, 1 / SEARCH_RANGE, -SEARCH_RANGE))
        hi = np.where(self.log, x0 + span, np.where(x0 < 0, -1 / SEARCH_RANGE, SEARCH_RANGE))
        return lo, hi

    def values(self, x: np.ndarray) -> np.ndarray:
        with np.errstate(over="ignore"):
            return np.where(self.log, np.exp(np.where(self.log, x, 0.0)), x * self.scale)

    def device_at(self, x: np.ndarray) -> Device:
        return self.device.with_values(dict(zip(self.free, self.values(x), strict=True)))

    def speeds(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        self.evaluations += 1
        try:
            with np.errstate(all="ignore"):
                curve = device_curve(self.device_at(x), self.data.frequency)
        except (ParameterError, NumericalError, np.linalg.LinAlgError, FloatingPointError):
            # parameters where no gait can be computed count as not swimming
            return np.zeros_like(self.data.speed), np.zeros(self.data.speed.size, dtype=bool)
        ok = curve.ok
        return np.where(ok, curve.V_m_per_s, 0.0), ok

    def residuals(self, x: np.ndarray) -> np.ndarray:
        return (self.speeds(x)[0] - self.data.speed) / self.sigma


def _signed_scale(device: Device, path: str) -> float:
    """A typical size for a signed parameter that starts at 0."""
    if path.endswith("magnetic_moment"):
        return max(abs(link.magnetic_moment) for link in device.links) or 1.0
    b_x = device.field.b_x
    h = max(abs(link.magnetic_moment) for link in device.links)
    return b_x * h / 16.0 or 1.0


def _power_product(names: Sequence[str], vec: np.ndarray) -> str:
    v = vec / vec[np.argmax(np.abs(vec))]  # largest exponent +1 (a direction has no sign)
    parts = [f"{n}^{c:+.2f}" for n, c in zip(names, v, strict=True) if abs(c) > 1e-3]
    return " * ".join(parts)


def _profile_interval(
    model: _Model, x_best: np.ndarray, i: int, chi2_min: float, s2: float, se: float
) -> tuple[float, float] | None:
    """95 % profile-likelihood interval of variable ``i`` (in the fitted variable), or ``None``
    when the bracket is not found."""
    others = [j for j in range(x_best.size) if j != i]
    target = chi2_min + PROFILE_DELTA * s2

    def profile(xi: float) -> float:
        if not others:
            x = x_best.copy()
            x[i] = xi
            return float(np.sum(model.residuals(x) ** 2))

        def res(y: np.ndarray) -> np.ndarray:
            x = x_best.copy()
            x[i] = xi
            x[others] = y
            return model.residuals(x)

        lo, hi = model.bounds()
        start = np.clip(x_best[others], lo[others], hi[others])
        sol = optimize.least_squares(
            res, start, bounds=(lo[others], hi[others]), x_scale="jac", xtol=1e-10
        )
        return float(2 * sol.cost)

    out = []
    for sign in (-1.0, 1.0):
        step = max(2 * se, 1e-3)
        lo_x, hi_x = x_best[i], None
        for _ in range(12):
            cand = x_best[i] + sign * step
            if profile(cand) > target:
                hi_x = cand
                break
            lo_x, step = cand, step * 2
        if hi_x is None:
            return None
        root = optimize.brentq(lambda t: profile(t) - target, lo_x, hi_x, xtol=1e-6 * (1 + se))
        out.append(root)
    return out[0], out[1]


def fit_device(
    device: Device, data: SpeedData, free: Sequence[str], *, profile: bool = True
) -> FitResult:
    """Fit the parameters at the paths ``free`` of ``device`` to the measured ``data``.

    Parameters
    ----------
    device
        Starting values (and every fixed value).
    data
        Measured speeds [m/s] at frequencies [Hz], with optional errors.
    free
        Parameter paths (``"joint1.stiffness"``, ``"link2.magnetic_moment"``, ``"field.b_y"``,
        ...); fewer than the number of data points.
    profile
        Compute 95 % intervals by profile likelihood (otherwise from the Jacobian).
    """
    free = list(free)
    if not free:
        raise ParameterError("free", free, "at least one parameter path")
    if len(set(free)) != len(free):
        raise ParameterError("free", ",".join(free), "distinct parameter paths")
    for p in free:
        device.get(p)  # validates the path
    n = data.frequency.size
    if n <= len(free):
        raise ParameterError(
            "data", f"{n} points", f"more points than free parameters ({len(free)})"
        )
    model = _Model(device, data, free)
    sol = optimize.least_squares(
        model.residuals,
        model.x0(),
        bounds=model.bounds(),
        method="trf",
        x_scale="jac",
        xtol=1e-12,
        ftol=1e-12,
    )
    x = sol.x
    speeds, ok = model.speeds(x)
    if not np.all(ok):
        bad = ", ".join(f"{f:g}" for f in data.frequency[~ok])
        raise NumericalError(f"at the best fit the gait is unstable or missing at {bad} Hz")
    r = (speeds - data.speed) / model.sigma
    chi2 = float(np.sum(r**2))
    dof = n - len(free)
    weighted = data.error is not None
    s2 = 1.0 if weighted else chi2 / dof
    jac = sol.jac
    # columns as derivatives with respect to the relative change dp/p of each parameter
    rel = jac * np.where(model.log, 1.0, x)[None, :]
    _, sv, vt = np.linalg.svd(rel, full_matrices=False)
    rank_ok = sv[-1] > IDENTIFIABILITY_RTOL * sv[0] if sv[0] > 0 else False
    values = model.values(x)
    deriv = np.where(model.log, values, model.scale)  # dp/dx
    combos: tuple[str, ...] = ()
    free_dirs: tuple[str, ...] = ()
    cov_x = np.full((len(free), len(free)), np.nan)
    if rank_ok:
        cov_x = s2 * np.linalg.inv(jac.T @ jac)
        se_x = np.sqrt(np.diag(cov_x))
        corr = cov_x / np.outer(se_x, se_x)
    else:
        se_x = np.full(len(free), np.inf)
        corr = np.full((len(free), len(free)), np.nan)
        # directions of relative change: right singular vectors with large singular values are
        # determined by the data, the others leave the speeds unchanged
        big = sv > IDENTIFIABILITY_RTOL * sv[0]
        combos = tuple(_power_product(free, v) for v in vt[big])
        free_dirs = tuple(_power_product(free, v) for v in vt[~big])
    params = {}
    t = stats.t.ppf(0.975, dof) if not weighted else stats.norm.ppf(0.975)
    for i, p in enumerate(free):
        method, ci = "jacobian", None
        if rank_ok and profile:
            prof = _profile_interval(model, x, i, chi2, s2, se_x[i])
            if prof is not None:
                ci, method = prof, "profile likelihood"
        if ci is None:
            ci = (x[i] - t * se_x[i], x[i] + t * se_x[i])
        lo, hi = (model.values(np.where(np.arange(len(free)) == i, c, x))[i] for c in ci)
        params[p] = FittedParameter(
            p,
            float(values[i]),
            parameter_unit(p),
            float(abs(deriv[i]) * se_x[i]),
            (float(min(lo, hi)), float(max(lo, hi))),
            method if rank_ok else "not identifiable",
        )
    msg = str(sol.message)
    return FitResult(
        device=model.device_at(x),
        data=data,
        parameters=params,
        chi2=chi2,
        dof=dof,
        correlation=corr,
        identifiable=bool(rank_ok),
        combinations=combos,
        free_directions=free_dirs,
        evaluations=model.evaluations,
        weighted=weighted,
        message=msg,
        fitted_speed=speeds,
        x=x,
        covariance_x=cov_x,
        log_scaled=model.log,
        scale=model.scale,
    )


__all__ = ["FitResult", "FittedParameter", "SpeedData", "fit_device", "read_speed_csv"]
