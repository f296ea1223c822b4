"""magswim.design.leading_optimum: the NumPy leading-order optimiser against an independent
maximum (Rosenbrock), SciPy's optimiser run here, and the SymPy closed forms; no SciPy import."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from scipy import optimize

from magswim import theory
from magswim.design import leading_optimum as lo
from magswim.errors import NumericalError
from magswim.theory import symbolic as s


def _v3(p: np.ndarray) -> np.ndarray:
    return np.asarray(theory.V_max_norm(alpha=p[:, 0], beta=p[:, 1], where_unstable=0.0))


def test_newton_finds_the_rosenbrock_maximum():
    # independent: -(1 - x)^2 - 100 (y - x^2)^2 has its only maximum at (1, 1) (by hand),
    # from the classic start (-1.2, 1) through the non-concave valley
    def f(p: np.ndarray) -> np.ndarray:
        return -((1 - p[:, 0]) ** 2) - 100 * (p[:, 1] - p[:, 0] ** 2) ** 2

    x, fx, nfev, ok = lo._newton(f, np.array([-1.2, 1.0]), lambda p: True)
    assert ok and nfev > 0
    # the O(h^4) stencil is exact for this quartic up to rounding ~1e-16/h = 1e-13; the maximum
    # is well conditioned (Hessian eigenvalues 0.4 and 1000), so x is good to ~1e-12
    np.testing.assert_allclose(x, [1.0, 1.0], atol=1e-10)
    assert fx == pytest.approx(0.0, abs=1e-20)


@pytest.mark.parametrize(("case", "closed"), [("I", s.case_I_optimum), ("II", s.case_II_optimum)])
def test_cases_I_and_II_are_the_closed_forms_to_1e_10(case, closed):
    # independent: the SymPy closed forms alpha = 5 (I), beta = 1/3 (II). Newton on a gradient
    # accurate to ~1e-13 over a curvature ~1e-2 places the maximum to ~1e-11 (measured 7e-13
    # and 3e-12); 1e-10 leaves a margin
    num, ref = lo.leading_order_optimum(case), closed()
    assert num.alpha == pytest.approx(float(ref.alpha), abs=1e-10)
    assert num.beta == pytest.approx(float(ref.beta), abs=1e-10)
    assert num.V_norm == pytest.approx(float(ref.V), rel=1e-14)


def test_case_III_matches_scipy_and_the_closed_form():
    three = lo.leading_order_optimum("III")
    # second method: scipy.optimize (SLSQP within the stable region from a generic start, then a
    # Nelder-Mead polish, as the earlier SciPy implementation did) run here
    res = optimize.minimize(
        lambda p: -float(_v3(p[None])[0]),
        np.array([0.0, 0.3]),
        method="SLSQP",
        bounds=[(-50.0, 500.0), (-1 + 1e-9, 1 - 1e-9)],
        options={"ftol": 1e-15, "maxiter": 500},
    )
    res = optimize.minimize(
        lambda p: -float(_v3(p[None])[0]), res.x, method="Nelder-Mead",
        options={"xatol": 1e-10, "fatol": 1e-16},
    )  # fmt: skip
    # the maximum is flat: values agree to rounding; SciPy compares values only, so it places
    # the maximum to ~sqrt(1e-16/curvature) ~ 1e-7 (measured 7e-8 in alpha), the bound here
    assert three.V_norm == pytest.approx(-res.fun, rel=1e-13)
    assert three.V_norm >= -res.fun - 1e-16
    np.testing.assert_allclose([three.alpha, three.beta], res.x, rtol=1e-6, atol=1e-6)
    # the exact reference: the SymPy closed form; Newton on the O(h^4) gradient places it to
    # ~1e-10 (measured 2.5e-10 in alpha, 2.5e-11 in beta)
    ref = s.case_III_optimum()
    assert three.alpha == pytest.approx(float(ref.alpha), abs=1e-9)
    assert three.beta == pytest.approx(float(ref.beta), abs=1e-9)
    assert three.omega == pytest.approx(float(ref.omega_v), abs=1e-9)


def test_newton_reports_an_inadmissible_start_as_not_converged():
    # (1, -0.3) has det A = 1 - 4.8 - 0.3 < 0: outside eq. (5), no admissible ascent from there
    x, _, _, ok = lo._newton(_v3, np.array([1.0, -0.3]), lo._admissible_III)
    assert not ok and not theory.is_stable(alpha=x[0], beta=x[1])


def test_case_III_raises_when_no_start_converges(monkeypatch):
    monkeypatch.setattr(lo, "CASE_III_STARTS", ((1.0, -0.3), (0.0, -0.5)))
    with pytest.raises(NumericalError, match="case III"):
        lo.leading_order_optimum("III")


def test_importing_the_designs_imports_no_scipy():
    # magswim optimize --case starts in the time of NumPy: neither the design package nor the
    # command module may import scipy (scipy.optimize pulls scipy.linalg, ~0.4 s)
    code = (
        "import sys, magswim.design, magswim.cli.commands.optimize; "
        "magswim.design.leading_order_optimum('III'); "
        "print(sorted(m for m in ('scipy', 'scipy.optimize', 'scipy.linalg', 'sympy', "
        "'magswim.solvers') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
