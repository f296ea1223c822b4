"""Adjoint sensitivities of the periodic orbit: ``dX/dp`` and ``dV/dp`` at one extra solve.

The harmonic-balance solver (:func:`~magswim.solvers.periodic.periodic_orbit`) finds the node
values ``a`` (``M = 2K + 1`` phases ``s_j = 2 pi j/M``, ``n`` shape coordinates) that solve

    R(a, p) = omega (D (x) I) a - f(s, a; p) = 0,

and returns the displacement per cycle ``X(a, p)``. At a converged orbit the implicit-function
theorem gives ``da/dp = -(dR/da)^-1 dR/dp``, so

    dX/dp = dX/dp|_a - lambda^T dR/dp,    (dR/da)^T lambda = dX/da|_p:

one linear solve with the transposed Newton matrix ``omega D (x) I - blockdiag(df/da)`` gives the
gradient with respect to *every* parameter at once (the adjoint method). ``X`` is the number the
solver returns: for the closed-form two-link dynamics the line integral
``X = (2 pi/M) sum_j (G_x(a_j) - G_x(a_ref)) . (D a)_j`` (see
:meth:`~magswim.model.shape_dynamics.TwoLinkShapeDynamics.lab_velocity_gain`), otherwise
``X = (T/M) sum_j xdot(s_j, a_j)``; the gradient is exact for the discrete equations at the
orbit's ``K`` (to rounding and the solver's Newton tolerance).

``dR/dp`` per parameter:

* waveform coefficients (``bx_mean, bx_cos_n, bx_sin_n, by_mean, by_cos_n, by_sin_n``, in units
  of ``b_x``): the shape rates are affine in the field, ``f = f_0(a) + F_x(a) b_x(s) +
  F_y(a) b_y(s)`` (the rates in unit fields, ``rates(field=...)``, give ``F_x, F_y``), so
  ``df/dc = b_x F_y(a_j) sin(n s_j)`` for ``c = by_sin_n`` and likewise for the others;
* ``omega``: the field is a function of the phase ``s`` only, so ``dR/domega = D a``;
* ``eps``: it scales the oscillating part of the field (``by_sin_1`` for the paper's field);
* the joint stiffness ``k`` and the magnetic moments ``h1, h2`` of a two-link swimmer (physical
  or dimensionless), and ``alpha``, ``beta`` for models from :meth:`ChainModel.dimensionless`
  (``k = alpha/16``, ``h1 = beta``): ``f`` is affine in each of ``k, h1, h2`` at fixed ``a``
  (the generalised forces are linear in them and the resistance does not depend on them).

The Jacobians ``df/da`` and ``dG_x/da`` are taken by complex-step differentiation for the
closed-form two-link dynamics (exact to rounding), by central differences otherwise.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from magswim.errors import ParameterError
from magswim.model.chain import ChainModel
from magswim.model.shape_contract import ShapeDynamics
from magswim.model.shape_dynamics import shape_dynamics
from magswim.parameters.field import FourierField, OscillatingField
from magswim.solvers.periodic._spectral import fourier_diff_matrix
from magswim.solvers.periodic.orbit import periodic_orbit
from magswim.solvers.periodic.result import PeriodicOrbit

#: Names of the waveform coefficients whose gradients are returned (arrays ``batch + (H,)`` for
#: the harmonics, ``batch`` for the means).
COEFFICIENTS = ("bx_mean", "bx_cos", "bx_sin", "by_mean", "by_cos", "by_sin")

#: Relative step of the central differences used where no complex step is available.
_CENTRAL = 1e-5


@dataclass
class Sensitivity:
    """Gradients of the displacement per cycle and of the speed of periodic orbits.

    Attributes
    ----------
    X, V
        Displacement per cycle [length] and speed [length/time] (as the solver returned them),
        shape ``batch``.
    dX, dV
        Gradients by parameter name: ``"omega"`` [length time], ``"eps"``, the waveform
        coefficients of :data:`COEFFICIENTS` (per unit of ``b_x``; the harmonics have a trailing
        axis ``n = 1..harmonics``); for two-link models ``"k"`` (joint stiffness), ``"h1"``,
        ``"h2"`` (magnetic moments) in the model's units, and for models from
        :meth:`ChainModel.dimensionless` also ``"alpha"`` and ``"beta"``. NaN where the orbit did
        not converge.
    harmonics
        Number of field harmonics ``H`` the coefficient gradients cover.
    """

    X: np.ndarray
    V: np.ndarray
    dX: dict[str, np.ndarray]
    dV: dict[str, np.ndarray]
    harmonics: int


def _field_coefficients(model: ChainModel, size: int) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """The model's field as Fourier coefficients (units of ``b_x``): means (P,), harmonics
    (P, H); and ``b_x`` (P,)."""
    f = model.field
    if isinstance(f, FourierField):
        shape = model.batch_shape
        out = {}
        for k in COEFFICIENTS:
            v = np.asarray(getattr(f, k), dtype=float)
            tail = v.shape[len(f.batch_shape) :]
            out[k] = np.broadcast_to(v, shape + tail).reshape((size,) + tail)
        return out, np.full(size, float(f.b_x))
    eps = np.asarray(getattr(f, "eps", np.nan), dtype=float)
    phase = float(getattr(f, "phase", 0.0))
    if isinstance(f, OscillatingField):
        if f.rotation:
            raise ParameterError("field.rotation", f.rotation, "0 for sensitivities")
        b_x = f.b_x
    elif hasattr(f, "eps") and hasattr(f, "omega") and not isinstance(f, FourierField):
        b_x = 1.0  # the batched paper field of ChainModel.dimensionless
    else:
        raise ParameterError(
            "field", type(f).__name__, "the paper's OscillatingField or a FourierField"
        )
    eps = np.broadcast_to(eps, model.batch_shape).reshape(size)
    out = {
        "bx_mean": np.ones(size),
        "by_mean": np.zeros(size),
        "bx_cos": np.zeros((size, 1)),
        "bx_sin": np.zeros((size, 1)),
        "by_cos": (eps * np.sin(phase))[:, None],
        "by_sin": (eps * np.cos(phase))[:, None],
    }
    return out, np.full(size, float(b_x))


def _nodes(orbit_coeffs: np.ndarray, k: int) -> np.ndarray:
    """Node values (P, M, n) at ``M = 2k + 1`` phases from the orbit's Fourier coefficients."""
    m = 2 * k + 1
    return np.fft.irfft(orbit_coeffs[:, : k + 1] * m, n=m, axis=1)


def _field_responses(dyn: ShapeDynamics, a: np.ndarray) -> tuple[np.ndarray, ...]:
    """``f_0, F_x, F_y`` (P, M, n) and ``x_0, X_x, X_y`` (P, M): the shape rates and the lab
    x velocity are affine in the field, ``f = f_0 + F_x b_x + F_y b_y``."""
    zero = np.zeros(a.shape[:2])
    one = np.ones(a.shape[:2])
    f0, _, x0 = dyn.rates(None, a, field=(zero, zero))[:3]
    f1, _, x1 = dyn.rates(None, a, field=(one, zero))[:3]
    f2, _, x2 = dyn.rates(None, a, field=(zero, one))[:3]
    return f0, f1 - f0, f2 - f0, x0, x1 - x0, x2 - x0


def _state_jacobians(dyn: ShapeDynamics, s: np.ndarray, a: np.ndarray):  # noqa: ANN202
    """``df/da`` (P, M, n, n) and the derivative of the x integrand with respect to ``a``:
    ``dG_x/da`` (P, M, n, n) for the line integral of a closed-form gain, ``dxdot/da`` (P, M, n)
    otherwise. By a complex step where the evaluator takes complex states, else by central
    differences."""
    n = a.shape[-1]
    if dyn.gain_form and dyn.complex_step:
        h = 1e-30
        jf, jg = [], []
        for c in range(n):
            z = a.astype(complex)
            z[..., c] += 1j * h
            jf.append(dyn.rates(s, z, velocities=False).rates.imag / h)
            jg.append(dyn.lab_velocity_gain(z)[0].imag / h)
        return np.stack(jf, axis=-1), np.stack(jg, axis=-1)
    jf, jx = [], []
    for c in range(n):
        step = _CENTRAL * (1.0 + np.abs(a[..., c]))
        ap, am = a.copy(), a.copy()
        ap[..., c] += step
        am[..., c] -= step
        fp, _, xp = dyn.rates(s, ap)[:3]
        fm, _, xm = dyn.rates(s, am)[:3]
        jf.append((fp - fm) / (2 * step[..., None]))
        jx.append((xp - xm) / (2 * step))
    return np.stack(jf, axis=-1), np.stack(jx, axis=-1)


def _param_rates(dyn: ShapeDynamics, s: np.ndarray, a: np.ndarray, name: str, value: float):  # noqa: ANN202
    """``f`` with the parameter ``name`` (of ``dyn.parameter_names``) set to ``value`` (the
    rates are affine in it)."""
    d = dyn.with_parameter(name, np.full(dyn.size, value))
    return d.rates(s, a, velocities=False).rates


def _adjoint(sub: ShapeDynamics, a: np.ndarray, om: np.ndarray, line_integral: bool):  # noqa: ANN202
    """Phases ``s`` (P, M), the spectral derivative ``da`` (P, M, n) of the orbit nodes ``a``
    and the adjoint ``lambda`` (P, M, n) of ``X`` for the collocation residual: ``J^T lambda =
    dX/da`` (``X`` the line integral of the gain, or ``T mean xdot``)."""
    P, m, n = a.shape
    s = np.broadcast_to(2 * np.pi * np.arange(m) / m, (P, m))
    d = fourier_diff_matrix(m)
    da = np.einsum("jk,pkc->pjc", d, a)
    jf, jx = _state_jacobians(sub, s, a)
    # dX/da at fixed p
    if line_integral:
        gx = sub.lab_velocity_gain(a)[0]
        g0 = sub.lab_velocity_gain(np.mean(a, axis=1, keepdims=True))[0]
        gx = gx - g0
        gX = (2 * np.pi / m) * (
            np.einsum("pjck,pjc->pjk", jx, da) + np.einsum("ij,pic->pjc", d, gx)
        )  # noqa: N806
    else:
        gX = (2 * np.pi / om)[:, None, None] / m * jx  # noqa: N806
    big = np.broadcast_to(om[:, None, None] * np.kron(d, np.eye(n)), (P, m * n, m * n))
    big = np.array(big)
    blk = np.arange(m)[:, None] * n + np.arange(n)[None, :]
    big[:, blk[:, :, None], blk[:, None, :]] -= jf
    lam = np.linalg.solve(np.swapaxes(big, 1, 2), gX.reshape(P, m * n, 1))
    return s, da, lam.reshape(P, m, n)


def _coefficient_gradients(  # noqa: PLR0913
    sub: ShapeDynamics,
    a: np.ndarray,
    om: np.ndarray,
    b_x: np.ndarray,
    harmonics: int,
    line_integral: bool,
    total: Callable[..., np.ndarray],
) -> dict[str, np.ndarray]:
    """``dX`` with respect to the waveform coefficients (``bx_mean``, ..., ``by_sin``) of the
    orbits ``a`` (P, M, n): the rates are affine in the field, so ``df/dc`` is a field response
    times the coefficient's basis function at the nodes; ``total`` adds the adjoint term."""
    m = a.shape[1]
    _, Fx, Fy, _, Xx, Xy = _field_responses(sub, a)  # noqa: N806
    per = (2 * np.pi / om / m)[:, None]  # T/M for the explicit x-velocity term
    bx = b_x[:, None]
    basis = {"mean": [np.ones(m)]}
    nn = np.arange(1, harmonics + 1)[:, None] * np.arange(m)[None, :] * (2 * np.pi / m)
    basis["cos"], basis["sin"] = list(np.cos(nn)), list(np.sin(nn))
    out = {}
    for comp, F, Xc in (("bx", Fx, Xx), ("by", Fy, Xy)):  # noqa: N806
        for kind, rows in basis.items():
            vals = []
            for row in rows:
                w = bx * row[None, :]  # d(field)/d(coefficient) at the nodes (P, M)
                expl = 0.0 if line_integral else np.sum(per * Xc * w, axis=1)
                vals.append(total(F * w[..., None], expl))
            out[f"{comp}_{kind}"] = vals[0] if kind == "mean" else np.stack(vals, axis=-1)
    return out


def _eps_gradient(
    coef: dict[str, np.ndarray],
    dX: dict[str, np.ndarray],
    harmonics: int,  # noqa: N803
) -> np.ndarray:
    """``dX/deps`` (P,): ``eps`` scales the oscillating part of the field, so ``dX/deps =
    sum_c (c/eps) dX/dc`` over the harmonic coefficients ``c`` (NaN where ``eps = 0``)."""
    harm = ("bx_cos", "bx_sin", "by_cos", "by_sin")
    eps = np.sqrt(sum(np.sum(np.square(coef[k]), axis=-1) for k in harm))
    deps = np.zeros(eps.shape)
    for k in harm:
        c = coef[k]
        h = min(c.shape[-1], harmonics)
        deps = deps + np.sum(c[:, :h] * dX[k][:, :h], axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(eps > 0, deps / np.where(eps > 0, eps, 1.0), np.nan)


def orbit_sensitivity(
    model: ChainModel,
    orbit: PeriodicOrbit | None = None,
    *,
    harmonics: int | None = None,
    **options: object,
) -> Sensitivity:
    """Gradients of ``X`` and ``V`` of the periodic orbit(s) of ``model`` by the adjoint method.

    Parameters
    ----------
    model
        A :class:`ChainModel` in the paper's field or a
        :class:`~magswim.parameters.field.FourierField` (batched two-link models from
        :meth:`ChainModel.dimensionless`, or one swimmer of any N).
    orbit
        The converged orbit of ``model`` (:func:`periodic_orbit`); solved here if not given.
    harmonics
        Number ``H`` of field harmonics whose coefficient gradients are returned (default: the
        field's own, at least 1); gradients for harmonics the field does not contain are the
        directions in which to add them.
    **options
        Passed to :func:`periodic_orbit` when ``orbit`` is not given.

    Returns
    -------
    Sensitivity
        ``X, V`` and their gradients (see :class:`Sensitivity`).

    Examples
    --------
    >>> import numpy as np
    >>> from magswim import ChainModel
    >>> from magswim.solvers.periodic.sensitivity import orbit_sensitivity
    >>> model = ChainModel.dimensionless(alpha=5.0, beta=0.0, eps=0.4, omega=np.sqrt(5))
    >>> sens = orbit_sensitivity(model)
    >>> round(0.4 * float(sens.dX["eps"]) / float(sens.X), 3)  # 2 for X ~ eps^2 (leading order)
    1.908
    """
    if not isinstance(model, ChainModel):
        raise ParameterError("model", model, "a magswim ChainModel")
    if orbit is None:
        orbit = periodic_orbit(model, **options)  # type: ignore[arg-type]
    dyn = shape_dynamics(model)
    P = dyn.size
    coef, b_x = _field_coefficients(model, P)
    H = max(coef["by_sin"].shape[-1], 1) if harmonics is None else int(harmonics)
    if H < 1:
        raise ParameterError("harmonics", harmonics, "an integer >= 1")
    two_link = dyn.gain_form  # X is the line integral of a closed-form gain
    affine = list(dyn.parameter_names)
    dimless = "k" in affine and getattr(model, "dimensionless_parameters", None) is not None
    names = ["omega", "bx_mean", "by_mean", *affine] + (["alpha", "beta"] if dimless else [])
    dX = {k: np.full(P, np.nan) for k in names}
    dX |= {k: np.full((P, H), np.nan) for k in ("bx_cos", "bx_sin", "by_cos", "by_sin")}
    X = np.asarray(orbit.X, dtype=float).reshape(P)
    omega = np.asarray(dyn.omega, dtype=float).reshape(P)
    coeffs = np.asarray(orbit.coefficients).reshape((P,) + orbit.coefficients.shape[-2:])
    ok = np.asarray(orbit.success).reshape(P) & np.isfinite(X)
    kh = np.asarray(orbit.n_harmonics).reshape(P)
    for k in np.unique(kh[ok]):
        pts = np.flatnonzero(ok & (kh == k))
        sub = dyn.subset(pts)
        a = _nodes(coeffs[pts], int(k))
        om = omega[pts]
        s, da, lam = _adjoint(sub, a, om, two_link)

        def total(
            df: np.ndarray, dx_explicit: np.ndarray | float = 0.0, lam: np.ndarray = lam
        ) -> np.ndarray:
            # dX/dp = dX/dp|_a + lambda . df/dp  (dR/dp = -df/dp)
            return dx_explicit + np.sum(lam * df, axis=(1, 2))

        dX["omega"][pts] = (0.0 if two_link else -X[pts] / om) - np.sum(lam * da, axis=(1, 2))
        for key, v in _coefficient_gradients(sub, a, om, b_x[pts], H, two_link, total).items():
            dX[key][pts] = v
        # f is affine in each of k, h1, h2 at fixed a: df/dp = f(p = 1) - f(p = 0)
        for name in affine:
            d_f = _param_rates(sub, s, a, name, 1.0) - _param_rates(sub, s, a, name, 0.0)
            dX[name][pts] = total(d_f)
        if dimless:  # k = alpha/16, h1 = beta (h2 = 1)
            dX["alpha"][pts] = dX["k"][pts] / 16.0
            dX["beta"][pts] = dX["h1"][pts]
    dX["eps"] = _eps_gradient(coef, dX, H)
    dV = {k: (omega.reshape((P,) + (1,) * (v.ndim - 1)) / (2 * np.pi)) * v for k, v in dX.items()}
    dV["omega"] = X / (2 * np.pi) + dV["omega"]
    shape = model.batch_shape

    def shaped(v: np.ndarray) -> np.ndarray:
        out = v.reshape(shape + v.shape[1:])
        return out[()] if out.ndim == 0 else out

    return Sensitivity(
        X=shaped(X),
        V=shaped(np.asarray(orbit.V, dtype=float).reshape(P)),
        dX={k: shaped(v) for k, v in dX.items()},
        dV={k: shaped(v) for k, v in dV.items()},
        harmonics=H,
    )


__all__ = ["COEFFICIENTS", "Sensitivity", "orbit_sensitivity"]
