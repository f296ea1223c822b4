"""Fit a device to a measured speed-frequency curve: best values, uncertainties, identifiability.

The model is the exact finite-amplitude gait (the periodic solver, batched over the measured
frequencies: :func:`magswim.design.curve.device_curve` style, one solve per evaluation) and the fit
is weighted least squares (:func:`scipy.optimize.least_squares`):

    chi^2 = sum_i ((V_model(f_i; p) - V_i) / sigma_i)^2

with ``sigma_i`` the given speed errors. Without errors every point gets the same unknown
``sigma``, estimated from the scatter: ``sigma^2 = sum_i (V_model(f_i) - V_i)^2 / (n - p)`` at the
best fit (``n`` points, ``p`` free parameters), and the intervals use Student's ``t`` with
``n - p`` degrees of freedom (:func:`fit_device`). The residuals handed to the optimiser are
divided by a characteristic speed (the rms measured speed, times the rms relative weight), so
that they are of order one whatever the units and ``least_squares``' tolerances mean what they
say; the optimiser's status is checked (:class:`~magswim.errors.NumericalError` when it stops
without converging).

Every parameter that starts nonzero keeps its sign (the search box never crosses zero) and is
fitted as ``sign * exp(x)``: its intervals stay on its side of zero. One that starts at 0 is fitted
linearly, scaled by a typical size. Every orbit is checked for stability: a frequency whose gait
is unstable or missing counts as speed 0 during the search, and the best fit must have a stable
gait at every measured frequency.

Uncertainties: the covariance ``s^2 (J^T J)^-1`` at the best fit (``J`` the Jacobian of the
weighted residuals in the fitted variables, ``s^2 = 1`` with given errors, else the estimate
above) gives standard errors and the correlation matrix; the 95 % interval of each parameter is
found by **profile likelihood** (re-fitting the others with the parameter held fixed until
``chi^2`` rises by ``q s^2``, with ``q`` the 95 % quantile of ``chi^2_1``, 3.84, for given errors,
``t_{0.975, n-p}^2`` for errors from the scatter), which is not symmetric where the model is not
linear. When ``J`` is rank deficient (a singular value below ``1e-6`` of the largest) the free
parameters are not separately identifiable: the result says which combination (a product of
powers of the parameters) the data determine and which direction they leave free.

:attr:`FitResult.warnings` lists what makes a fit doubtful: with given errors a reduced ``chi^2``
above its 99 % quantile for ``n - p`` degrees of freedom; a parameter at its search bound or
moved more than :data:`FAR_FROM_START` decades from its start; a parameter not identifiable, with
a correlation above :data:`HIGH_CORRELATION` in magnitude, or with a 95 % interval wider than its
value (relative half-width above 100 %).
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

#: Model evaluations the optimiser may take, per free parameter.
MAX_EVALUATIONS = 200
#: Decades from the start beyond which a fitted value is flagged (``warnings``).
FAR_FROM_START = 2.0
#: Correlation magnitude above which two parameters are flagged as nearly not separable.
HIGH_CORRELATION = 0.999
#: Largest data file read [bytes] and number of rows: a speed curve has tens of points, and each
#: model evaluation solves every row (1000 rows take about a second per evaluation).
MAX_BYTES = 1_000_000
MAX_ROWS = 1000
#: Speeds and errors [um/s] magswim accepts: magnitudes up to 1e9 um/s (1 km/s), errors at least
#: 1e-9 of the largest speed (the model's own accuracy; a smaller error could not be met).
MAX_SPEED_UM_PER_S = 1e9
MIN_RELATIVE_ERROR = 1e-9

_SIGNED = {"magnetic_moment", "stiffness"}  # quantities that may be negative
_COLUMNS = ("frequency_Hz", "speed_um_per_s", "speed_err_um_per_s")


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
        vmax = MAX_SPEED_UM_PER_S * 1e-6
        if np.any(np.abs(v) > vmax):
            big = float(v[np.abs(v) > vmax][0]) * 1e6
            raise ParameterError(
                f"{name}: speed_um_per_s", big, f"|speed| <= {MAX_SPEED_UM_PER_S:g} um/s"
            )
        object.__setattr__(self, "frequency", f)
        object.__setattr__(self, "speed", v)
        if self.error is not None:
            e = np.asarray(self.error, dtype=float)
            if e.shape != f.shape or not np.all(np.isfinite(e)) or np.any(e <= 0):
                raise ParameterError(f"{name}: speed_err_um_per_s", "", "finite values > 0")
            lo = MIN_RELATIVE_ERROR * float(np.max(np.abs(v)))
            bad = (e < lo) | (e > vmax)
            if np.any(bad):
                raise ParameterError(
                    f"{name}: speed_err_um_per_s",
                    float(e[bad][0]) * 1e6,
                    f"in [{lo * 1e6:.3g}, {MAX_SPEED_UM_PER_S:g}] um/s (at least "
                    f"{MIN_RELATIVE_ERROR:g} of the largest speed: the model's accuracy)",
                )
            object.__setattr__(self, "error", e)


def read_speed_csv(path: str | Path) -> SpeedData:
    """Read ``frequency_Hz``, ``speed_um_per_s`` and optional ``speed_err_um_per_s`` columns.

    The file must be a regular file of at most :data:`MAX_BYTES` bytes and
    :data:`MAX_ROWS` rows (UTF-8, a byte-order mark allowed); every row has one cell per
    header column. Errors name the file, the line and the columns found.
    """
    path = Path(path)
    name = path.name
    try:
        if not path.is_file():
            what = "no such file" if not path.exists() else "not a regular file"
            raise ParameterError("data", str(path), "a CSV file", what)
        size = path.stat().st_size
        if size > MAX_BYTES:
            raise ParameterError(
                "data", str(path), f"a CSV file of at most {MAX_BYTES} bytes", f"{size} bytes"
            )
        with path.open("rb") as fh:
            raw = fh.read(MAX_BYTES + 1)
        if len(raw) > MAX_BYTES:
            raise ParameterError("data", str(path), f"a CSV file of at most {MAX_BYTES} bytes")
        text = raw.decode("utf-8-sig")
        reader = csv.reader(text.splitlines())
        header = [h.strip() for h in next(reader, [])]
        rows: list[tuple[int, list[str]]] = []
        for cells in reader:
            if not any(c.strip() for c in cells):
                continue  # a blank line
            if len(rows) >= MAX_ROWS:
                raise ParameterError(
                    f"{name}", f"more than {MAX_ROWS} rows", f"at most {MAX_ROWS} data rows"
                )
            rows.append((reader.line_num, cells))
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise ParameterError("data", str(path), "a readable UTF-8 CSV file", str(exc)) from None
    found = ", ".join(header) if any(header) else "none"
    for need in _COLUMNS[:2]:
        if need not in header:
            raise ParameterError(
                f"{name}: {need}", None, "a column of the CSV file", f"columns found: {found}"
            )
    if not rows:
        raise ParameterError(f"{name}", "", "a CSV file with a header and at least one row")
    weighted = _COLUMNS[2] in header
    index = {c: header.index(c) for c in _COLUMNS if c in header}

    def num(cells: list[str], col: str, line: int) -> float:
        text = cells[index[col]].strip()
        try:
            v = float(text)
        except ValueError:
            raise ParameterError(f"{name}: line {line} {col}", text, "a number") from None
        if not math.isfinite(v):
            raise ParameterError(f"{name}: line {line} {col}", text, "a finite number")
        return v

    for line, cells in rows:
        if len(cells) != len(header):
            raise ParameterError(
                f"{name}: line {line}",
                ",".join(cells),
                f"{len(header)} cells, one per header column ({found})",
                f"{len(cells)} found",
            )
    f = [num(c, "frequency_Hz", i) for i, c in rows]
    v = [num(c, "speed_um_per_s", i) * 1e-6 for i, c in rows]
    e = [num(c, _COLUMNS[2], i) * 1e-6 for i, c in rows] if weighted else None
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
    frequencies). ``sigma`` is the speed error [m/s] used: estimated from the scatter for an
    unweighted fit (``None`` for a weighted one). ``warnings`` lists what makes the fit
    doubtful (module docstring); empty for a sound fit.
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
    sign: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    sigma: float | None = None
    warnings: tuple[str, ...] = ()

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
            pv = _values(x, self.log_scaled, self.sign, self.scale)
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
            "sigma_m_per_s": self.sigma,
            "warnings": list(self.warnings),
            "evaluations": self.evaluations,
        }


def _values(x: np.ndarray, log: np.ndarray, sign: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """Parameter values from the fitted variables: ``sign exp(x)`` or ``x scale``."""
    with np.errstate(over="ignore"):
        return np.where(log, sign * np.exp(np.where(log, x, 0.0)), x * scale)


class _Model:
    """Residuals of the device's speeds in the fitted variables ``x`` (log or scaled), divided
    by the errors and by a characteristic size so that they are of order one."""

    def __init__(self, device: Device, data: SpeedData, free: Sequence[str]) -> None:
        self.device, self.data, self.free = device, data, list(free)
        self.start = np.array([device.get(p) for p in self.free])
        self.log = self.start != 0  # sign kept: fitted as sign * exp(x)
        self.sign = np.where(self.start < 0, -1.0, 1.0)
        self.scale = np.ones(len(self.free))
        for i, p in enumerate(self.free):
            if not self.log[i]:
                if p.split(".")[1] not in _SIGNED:
                    raise ParameterError(p, 0.0, "nonzero at the start (a positive quantity)")
                self.scale[i] = _signed_scale(device, p)
        self.sigma = data.error if data.error is not None else np.ones_like(data.speed)
        # residual unit: the rms speed divided by the rms weight, i.e. the residual of a model
        # predicting zero speed is of order one (weights relative to their rms)
        weight = 1.0 / self.sigma
        speed = float(np.sqrt(np.mean(data.speed**2)))
        self.unit = (speed if speed > 0 else float(np.max(self.sigma))) * float(
            np.sqrt(np.mean(weight**2))
        )
        self.evaluations = 0

    def x0(self) -> np.ndarray:
        return np.where(self.log, np.log(np.abs(np.where(self.log, self.start, 1.0))), 0.0)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Search box: a factor ``SEARCH_RANGE`` either way of the start, keeping each
        parameter's sign (one that starts at 0 may take either sign, up to ``SEARCH_RANGE``
        times its typical size)."""
        x0 = self.x0()
        span = math.log(SEARCH_RANGE)
        lo = np.where(self.log, x0 - span, -SEARCH_RANGE)
        hi = np.where(self.log, x0 + span, SEARCH_RANGE)
        return lo, hi

    def values(self, x: np.ndarray) -> np.ndarray:
        return _values(x, self.log, self.sign, self.scale)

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
        """Weighted residuals in units of :attr:`unit` (``chi^2 = unit^2 sum r^2``)."""
        return (self.speeds(x)[0] - self.data.speed) / self.sigma / self.unit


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
    model: _Model, x_best: np.ndarray, i: int, target: float, se: float
) -> tuple[float, float] | None:
    """95 % profile-likelihood interval of variable ``i`` (in the fitted variable), where the
    profile of ``sum r^2`` (the scaled residuals) reaches ``target``; ``None`` when the bracket
    is not found within the search box."""
    others = [j for j in range(x_best.size) if j != i]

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
            res, start, bounds=(lo[others], hi[others]), x_scale="jac", xtol=1e-10, ftol=1e-12
        )
        return float(2 * sol.cost)

    out = []
    box = model.bounds()
    for sign in (-1.0, 1.0):
        step = max(2 * se, 1e-3)
        lo_x, hi_x = x_best[i], None
        for _ in range(12):
            cand = x_best[i] + sign * step
            if not box[0][i] <= cand <= box[1][i]:
                return None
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

    Without errors in ``data`` every point is given the same error ``sigma``, estimated from the
    scatter at the best fit, ``sigma^2 = sum_i (V_model(f_i) - V_i)^2 / (n - p)``; the covariance
    is then ``sigma^2 (J^T J)^-1`` and the 95 % intervals use Student's ``t_{0.975, n-p}`` (the
    profile-likelihood threshold ``t^2 sigma^2``), so that they cover the truth in 95 % of data
    sets whose noise is Gaussian and equal at every point. ``chi2`` is then ``n - p`` by
    construction.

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

    Raises
    ------
    NumericalError
        When the optimiser stops without converging (its message says why), or the best fit
        has no stable gait at a measured frequency.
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
    lo_box, hi_box = model.bounds()
    sol = optimize.least_squares(
        model.residuals,
        model.x0(),
        bounds=(lo_box, hi_box),
        method="trf",
        x_scale="jac",
        xtol=1e-12,
        ftol=1e-12,
        gtol=1e-12,
        max_nfev=MAX_EVALUATIONS * len(free),
    )
    if sol.status <= 0:
        raise NumericalError(
            f"the fit did not converge after {sol.nfev} evaluations: {sol.message} (least_squares "
            f"status {sol.status}); try a start closer to the data or fewer free parameters"
        )
    x = sol.x
    speeds, ok = model.speeds(x)
    if not np.all(ok):
        bad = ", ".join(f"{f:g}" for f in data.frequency[~ok])
        raise NumericalError(f"at the best fit the gait is unstable or missing at {bad} Hz")
    r = (speeds - data.speed) / model.sigma / model.unit  # scaled residuals
    chi2_scaled = float(np.sum(r**2))
    dof = n - len(free)
    weighted = data.error is not None
    # s2: the variance of the scaled residuals (1/unit^2 with given errors, else the scatter)
    s2 = 1.0 / model.unit**2 if weighted else chi2_scaled / dof
    chi2 = chi2_scaled * model.unit**2 if weighted else float(dof)
    sigma = None if weighted else float(model.unit * math.sqrt(chi2_scaled / dof))
    jac = sol.jac
    # columns as derivatives with respect to the relative change dp/p of each parameter
    rel = jac * np.where(model.log, 1.0, x)[None, :]
    _, sv, vt = np.linalg.svd(rel, full_matrices=False)
    rank_ok = bool(sv[-1] > IDENTIFIABILITY_RTOL * sv[0]) if sv[0] > 0 else False
    values = model.values(x)
    deriv = np.where(model.log, np.abs(values), model.scale)  # |dp/dx|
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
    target = chi2_scaled + (PROFILE_DELTA if weighted else t**2) * s2
    bounded = []
    for i, p in enumerate(free):
        method, ci = "jacobian", None
        if rank_ok and profile:
            prof = _profile_interval(model, x, i, target, se_x[i])
            if prof is not None:
                ci, method = prof, "profile likelihood"
            else:
                bounded.append(p)
        if ci is None:
            ci = (x[i] - t * se_x[i], x[i] + t * se_x[i])
        with np.errstate(invalid="ignore"):
            lo, hi = (model.values(np.where(np.arange(len(free)) == i, c, x))[i] for c in ci)
        params[p] = FittedParameter(
            p,
            float(values[i]),
            parameter_unit(p),
            float(deriv[i] * se_x[i]),
            (float(min(lo, hi)), float(max(lo, hi))),
            method if rank_ok else "not identifiable",
        )
    warnings = _warnings(
        model, x, (lo_box, hi_box), params, corr, rank_ok, combos, free_dirs, bounded,
        chi2=chi2, dof=dof, weighted=weighted, active=sol.active_mask,
    )  # fmt: skip
    return FitResult(
        device=model.device_at(x),
        data=data,
        parameters=params,
        chi2=chi2,
        dof=dof,
        correlation=corr,
        identifiable=rank_ok,
        combinations=combos,
        free_directions=free_dirs,
        evaluations=model.evaluations,
        weighted=weighted,
        message=str(sol.message),
        fitted_speed=speeds,
        x=x,
        covariance_x=cov_x,
        log_scaled=model.log,
        scale=model.scale,
        sign=model.sign,
        sigma=sigma,
        warnings=tuple(warnings),
    )


def _warnings(  # noqa: PLR0913 - the pieces of one fit
    model: _Model,
    x: np.ndarray,
    box: tuple[np.ndarray, np.ndarray],
    params: dict[str, FittedParameter],
    corr: np.ndarray,
    rank_ok: bool,
    combos: tuple[str, ...],
    free_dirs: tuple[str, ...],
    bounded: list[str],
    *,
    chi2: float,
    dof: int,
    weighted: bool,
    active: np.ndarray,
) -> list[str]:
    """What makes the fit doubtful (module docstring), one sentence each."""
    out = []
    if weighted:
        q99 = float(stats.chi2.ppf(0.99, dof))
        if chi2 > q99:
            out.append(
                f"poor fit: chi2 = {chi2:.4g} for {dof} degrees of freedom (reduced "
                f"{chi2 / dof:.3g}) is above its 99 % quantile {q99:.4g}: the model does not "
                "describe the data within the given errors (errors too small, or other "
                "parameters wrong); the intervals assume it does"
            )
    span = box[1] - box[0]
    for i, p in enumerate(params.values()):
        at_bound = bool(active[i] != 0) or min(x[i] - box[0][i], box[1][i] - x[i]) <= (
            1e-6 * span[i]
        )
        if at_bound:
            out.append(
                f"{p.path} = {p.value:.4g} {p.unit} is at the search bound (a factor "
                f"{SEARCH_RANGE:g} from its start {model.start[i]:.4g}): the best fit may lie "
                "beyond it; start closer"
            )
        elif model.log[i]:
            decades = abs(math.log10(abs(p.value) / abs(model.start[i])))
            if decades > FAR_FROM_START:
                out.append(
                    f"{p.path} moved {decades:.2g} decades from its start ({model.start[i]:.4g} "
                    f"-> {p.value:.4g} {p.unit}): check the start and the units of the device file"
                )
    if not rank_ok:
        out.append(
            "the free parameters are not separately identifiable: the data determine only "
            + "; ".join(combos) + " and leave " + "; ".join(free_dirs)
            + " free (exponents of relative changes)"
        )  # fmt: skip
        return out
    names = list(params)
    for i in range(len(names)):
        for j in range(i + 1, len(names)):
            if abs(corr[i, j]) > HIGH_CORRELATION:
                out.append(
                    f"{names[i]} and {names[j]} are nearly not separable (correlation "
                    f"{corr[i, j]:+.4f}): the data determine mainly a combination of the two"
                )
    for p in params.values():
        half = 0.5 * (p.ci95[1] - p.ci95[0])
        if not half <= abs(p.value):
            out.append(
                f"{p.path} is poorly determined: its 95 % interval [{p.ci95[0]:.4g}, "
                f"{p.ci95[1]:.4g}] {p.unit} is wider than the value (relative half-width "
                f"{half / abs(p.value):.3g})"
            )
    for p in bounded:
        out.append(
            f"{p}: the 95 % profile interval reaches the search bound; the interval given is "
            "the Jacobian's"
        )
    return out


__all__ = ["FitResult", "FittedParameter", "SpeedData", "fit_device", "read_speed_csv"]
