"""Adjoint sensitivities of the periodic orbit against central finite differences of the solver.

Tolerance (relative 1e-6 of the gradient's scale): the finite difference is a central difference
with relative step ``h = 1e-4``, Richardson-extrapolated with ``h/2`` (truncation error
``O(h^4) ~ 1e-16`` times the fifth derivative: without the extrapolation the ``O(h^2)`` error of
a small gradient, e.g. ``dX/dbeta`` near the case-III optimum, reaches 2e-6); the rounding noise
of ``X`` (about ``1e-14`` relative, the solver's Newton tolerance 1e-13 on the orbit) divided by
``h`` adds ``~1e-10``; the adaptive choice of the number of harmonics may differ between the two
perturbed solves, which changes ``X`` by less than the spectral tail (``1e-12``). The adjoint
itself is exact for the discrete equations (complex-step Jacobians), so 1e-6 has a wide margin
and still catches any missing term (each is at least 1e-3 of the gradient).
"""

from __future__ import annotations

import numpy as np
import pytest

from magswim import ChainModel, FourierField
from magswim.errors import ParameterError
from magswim.parameters.field import CustomField
from magswim.parameters.swimmer import Swimmer
from magswim.solvers.periodic import periodic_orbit
from magswim.solvers.periodic.sensitivity import orbit_sensitivity

H_REL = 1e-4


def _central(fun, x0: float) -> float:
    h = H_REL * max(1.0, abs(x0))
    d1 = (fun(x0 + h) - fun(x0 - h)) / (2 * h)
    d2 = (fun(x0 + h / 2) - fun(x0 - h / 2)) / h
    return (4 * d2 - d1) / 3  # Richardson: the O(h^2) terms cancel


PAPER = dict(alpha=5.0, beta=0.0, eps=0.4, omega=np.sqrt(5.0))
CASE_III = dict(alpha=-2.7, beta=0.45, eps=0.3, omega=1.8)


@pytest.mark.parametrize("point", [PAPER, CASE_III], ids=["case-I", "case-III"])
def test_paper_field_gradients_match_finite_differences(point):
    sens = orbit_sensitivity(ChainModel.dimensionless(**point))

    def X(name):
        def f(v):
            model = ChainModel.dimensionless(**{**point, name: v})
            return float(periodic_orbit(model).X)

        return f

    for name in ("alpha", "beta", "eps", "omega"):
        fd = _central(X(name), point[name])
        assert abs(float(sens.dX[name]) - fd) <= 1e-6 * max(abs(fd), 1e-3 * abs(sens.X)), name


WAVE = dict(by_sin=[0.3, 0.1, 0.05], by_cos=[0.0, 0.1, 0.0], bx_cos=[0.05], bx_sin=[0.0, 0.02])


def _wave_X(omega=2.0, **changes):
    coef = {**WAVE, **changes}
    field = FourierField(1.0, omega, **coef)
    return float(periodic_orbit(ChainModel.dimensionless(alpha=3.0, beta=0.2, field=field)).X)


def test_waveform_coefficient_gradients_match_finite_differences():
    field = FourierField(1.0, 2.0, **WAVE)
    sens = orbit_sensitivity(ChainModel.dimensionless(alpha=3.0, beta=0.2, field=field))
    scale = max(abs(v).max() for v in map(np.asarray, sens.dX.values()))
    for name in ("bx_cos", "bx_sin", "by_cos", "by_sin"):
        base = np.asarray(getattr(field, name))
        for i in range(base.size):

            def f(v, i=i, name=name, base=base):
                c = base.copy()
                c[i] = v
                return _wave_X(**{name: list(c)})

            fd = _central(f, float(base[i]))
            assert abs(sens.dX[name][i] - fd) <= 1e-6 * scale, (name, i)
    for name, base in (("bx_mean", 1.0), ("by_mean", 0.0)):
        fd = _central(lambda v, name=name: _wave_X(**{name: v}), base)
        assert abs(sens.dX[name] - fd) <= 1e-6 * scale, name
    fd = _central(lambda w: _wave_X(omega=w), 2.0)
    assert abs(sens.dX["omega"] - fd) <= 1e-6 * scale
    # eps scales the whole oscillating part: dX/deps = sum_c (c/eps) dX/dc (chain rule)
    eps = field.eps
    fd = _central(
        lambda e: _wave_X(**{k: list(np.asarray(getattr(field, k)) * e / eps) for k in WAVE}), eps
    )
    assert abs(sens.dX["eps"] - fd) <= 1e-6 * scale


def test_speed_gradient_includes_the_frequency():
    # V = X omega/(2 pi): dV/domega = X/(2 pi) + omega/(2 pi) dX/domega
    sens = orbit_sensitivity(ChainModel.dimensionless(**PAPER))

    def V(w):
        return float(periodic_orbit(ChainModel.dimensionless(**{**PAPER, "omega": w})).V)

    fd = _central(V, PAPER["omega"])
    assert abs(sens.dV["omega"] - fd) <= 1e-6 * abs(sens.V)
    fd_eps = _central(lambda e: float(periodic_orbit(ChainModel.dimensionless(
        **{**PAPER, "eps": e})).V), PAPER["eps"])  # fmt: skip
    assert abs(sens.dV["eps"] - fd_eps) <= 1e-6 * abs(fd_eps)


def test_batch_equals_single_points():
    batch = ChainModel.dimensionless(alpha=[5.0, -2.7], beta=[0.0, 0.45], eps=0.3, omega=1.8)
    sens = orbit_sensitivity(batch, harmonics=3)
    for i, (a, b) in enumerate([(5.0, 0.0), (-2.7, 0.45)]):
        one = orbit_sensitivity(ChainModel.dimensionless(alpha=a, beta=b, eps=0.3, omega=1.8),
                                harmonics=3)  # fmt: skip
        for k, v in one.dX.items():
            # the same arithmetic on a sub-batch: equal to rounding
            np.testing.assert_allclose(sens.dX[k][i], v, rtol=1e-9, atol=1e-15)
        assert sens.dX["by_sin"].shape == (2, 3)


def test_paper_field_gradient_equals_its_fourier_form():
    # the paper's field is FourierField(by_sin=[eps]); its eps-gradient is the by_sin_1 gradient
    paper = orbit_sensitivity(ChainModel.dimensionless(**PAPER), harmonics=2)
    field = FourierField(1.0, PAPER["omega"], by_sin=[0.4, 0.0])
    four = orbit_sensitivity(ChainModel.dimensionless(alpha=5.0, beta=0.0, field=field))
    np.testing.assert_allclose(paper.dX["eps"], paper.dX["by_sin"][0], rtol=1e-12)
    for k in ("by_sin", "by_cos", "bx_cos", "omega"):
        np.testing.assert_allclose(paper.dX[k], four.dX[k], rtol=1e-8, atol=1e-14)


@pytest.mark.slow
def test_three_link_generic_path_matches_finite_differences():
    swimmer = Swimmer.chain(3, magnetization=[0.0, 0.5, 1.0], stiffness=[0.4, 0.3], c_t=0.75)

    def model(omega=1.5, b1=0.3):
        return ChainModel(swimmer, FourierField(1.0, omega, by_sin=[b1, 0.1]))

    sens = orbit_sensitivity(model())
    fd = _central(lambda v: float(periodic_orbit(model(b1=v)).X), 0.3)
    # central-difference Jacobians of the generic core (step 1e-5: error ~1e-10 relative)
    assert abs(sens.dX["by_sin"][0] - fd) <= 1e-6 * abs(fd)
    fd = _central(lambda w: float(periodic_orbit(model(omega=w)).X), 1.5)
    assert abs(sens.dX["omega"] - fd) <= 1e-6 * abs(fd)


def test_physical_two_link_parameters_match_finite_differences():
    # the example device in SI units: X ~ 1e-7 m, k ~ 1e-17 N m, h ~ 1e-14 A m^2
    from magswim.parameters.field import OscillatingField

    base = dict(k=1.875e-17, h1=2e-15, h2=1e-14)

    def model(**kw):
        p = base | kw
        sw = Swimmer.two_link(l=1e-5, k=p["k"], h1=p["h1"], h2=p["h2"], c_t=1.5e-3)
        return ChainModel(sw, OscillatingField(5e-3, 0.8, 2 * np.pi * 14.0))

    sens = orbit_sensitivity(model())
    for name, v in base.items():
        h = H_REL * v  # relative steps: the values are far from 1 in SI units
        fd = (float(periodic_orbit(model(**{name: v + h})).X)
              - float(periodic_orbit(model(**{name: v - h})).X)) / (2 * h)  # fmt: skip
        assert abs(float(sens.dX[name]) - fd) <= 1e-6 * abs(fd), name


def test_bad_input():
    with pytest.raises(ParameterError, match="harmonics"):
        orbit_sensitivity(ChainModel.dimensionless(**PAPER), harmonics=0)
    with pytest.raises(ParameterError, match="model"):
        orbit_sensitivity("not a model")  # type: ignore[arg-type]
    custom = CustomField(
        lambda t: np.stack(np.broadcast_arrays(1.0, 0.3 * np.sin(t)), -1), 2 * np.pi
    )
    with pytest.raises(ParameterError, match="field"):
        orbit_sensitivity(ChainModel(Swimmer(), custom))


def test_failed_points_give_nan_gradients():
    # beta = -0.9, alpha = 0: D = 16 beta < 0, eq. (5) violated, no orbit
    batch = ChainModel.dimensionless(alpha=[5.0, 0.0], beta=[0.0, -0.9], eps=0.3, omega=1.8)
    sens = orbit_sensitivity(batch)
    assert np.isfinite(sens.dX["alpha"][0]) and np.isnan(sens.dX["alpha"][1])
