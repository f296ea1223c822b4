"""The result of a fit: :class:`FitResult` and :class:`FittedParameter`.

Part of :mod:`magswim.design.fit` (which re-exports both).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import stats

from magswim._numerics import jacobian
from magswim.design.curve import device_curve
from magswim.design.fit_data import SpeedData
from magswim.parameters.device import Device
from magswim.parameters.quantities import key_suffix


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
            pv = parameter_values(x, self.log_scaled, self.sign, self.scale)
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


def parameter_values(
    x: np.ndarray, log: np.ndarray, sign: np.ndarray, scale: np.ndarray
) -> np.ndarray:
    """Parameter values from the fitted variables: ``sign exp(x)`` or ``x scale``."""
    with np.errstate(over="ignore"):
        return np.where(log, sign * np.exp(np.where(log, x, 0.0)), x * scale)


__all__ = ["FitResult", "FittedParameter"]
