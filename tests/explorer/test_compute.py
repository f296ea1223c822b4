"""What the explorer shows (magswim.explorer.compute), checked against independent sources:
closed forms of the leading order, the command line, the device curve in physical units, and
a second method (time-marching over the period against the spectral X)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from magswim.cli.main import main
from magswim.design.curve import device_curve
from magswim.errors import ParameterError, SolverStatus
from magswim.explorer import compute
from magswim.parameters.device import load_device


def cli_json(argv, capsys) -> dict:  # noqa: ANN001
    assert main([*argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_point_matches_the_command_line(capsys) -> None:
    p = compute.point(compute.dimensionless_inputs(alpha=3.0, beta=0.2, eps=0.5, omega=1.7))
    ref = cli_json(["gait", "--alpha", "3", "--beta", "0.2", "--eps", "0.5", "--omega", "1.7"],
                   capsys)  # fmt: skip
    # the same periodic solver through two code paths: agreement to rounding; the CLI prints
    # solved values to 10 significant digits (docs/output.md), a relative error of at most 5e-10
    assert p.status == compute.STABLE and p.ok
    assert p.X_norm == pytest.approx(ref["X_norm"], rel=6e-10)
    assert p.V_norm == pytest.approx(ref["V_norm"], rel=6e-10)


def test_point_at_small_eps_is_the_leading_order() -> None:
    # eq. (8) is the eps -> 0 limit; the relative correction is O(eps^2), a few 1e-3 at 0.05
    a, b, w = 5.0, 0.0, math.sqrt(5.0)
    p = compute.point(compute.dimensionless_inputs(alpha=a, beta=b, eps=0.05, omega=w))
    # closed form at omega_v = sqrt(D): V = (1 - beta) D/T^2 = 5/100
    assert p.leading_V_norm == pytest.approx(0.05, rel=1e-12)
    assert p.V_norm == pytest.approx(0.05, rel=1e-2)


def test_device_point_matches_the_device_curve_in_physical_units() -> None:
    dev = load_device("example")
    inp = compute.device_inputs(dev, 14.6)
    # docs/units.md: t_m = 0.04 s, alpha = 6, beta = 0.2, eps = 0.8 for this device
    assert (inp.t_m, inp.alpha, inp.beta, inp.eps) == pytest.approx((0.04, 6.0, 0.2, 0.8))
    p = compute.point(inp)
    ref = device_curve(dev, [14.6])
    assert p.V_m_per_s == pytest.approx(float(ref.V_m_per_s[0]), rel=1e-8)
    assert p.V_body_lengths_per_s == pytest.approx(p.V_m_per_s / 20e-6, rel=1e-12)


def test_status_outside_eq5() -> None:
    # D = alpha + 16 beta + alpha beta = -4 < 0: eq. (5) violated
    p = compute.point(compute.dimensionless_inputs(alpha=-4.0, beta=0.0, eps=0.4, omega=1.0))
    assert p.status == compute.OUTSIDE_EQ5 and not p.ok
    assert math.isnan(p.V_norm) and "eq. (5)" in p.message
    assert (
        compute.frames(compute.dimensionless_inputs(alpha=-4, beta=0, eps=0.4, omega=1), p) is None
    )


@pytest.mark.parametrize(
    "status, shown",
    [(SolverStatus.SUCCESS, compute.STABLE), (SolverStatus.UNSTABLE_ORBIT, compute.UNSTABLE_ORBIT),
     (SolverStatus.NOT_CONVERGED, "not converged")],
)  # fmt: skip
def test_status_words(status, shown) -> None:  # noqa: ANN001
    assert compute._status(5.0, 0.0, status) == shown


def test_curve_is_batched_exact_and_leading_order() -> None:
    inp = compute.dimensionless_inputs(alpha=5.0, beta=0.0, eps=0.4, omega=1.0)
    c = compute.curve(inp)
    assert c.omega.size == compute.CURVE_POINTS and c.failed == 0
    # centred on omega_v = sqrt(5) (eq. 10) in log scale
    assert math.exp(np.mean(np.log(c.omega))) == pytest.approx(math.sqrt(5.0), rel=1e-12)
    # the leading order there is eq. (8): omega^2 D/Psi with D = 5, -T = 10
    w = c.omega
    np.testing.assert_allclose(c.leading, w**2 * 5 / ((w**2 - 5) ** 2 + 100 * w**2), rtol=1e-12)
    # each batched exact point is the single-point solve at that frequency
    for k in (0, 17, 39):
        single = compute.point(compute.dimensionless_inputs(alpha=5, beta=0, eps=0.4, omega=w[k]))
        assert c.exact[k] == pytest.approx(single.V_norm, rel=1e-8)
    # moving omega alone reuses the curve (cached by alpha, beta, eps)
    assert compute.curve(compute.dimensionless_inputs(alpha=5, beta=0, eps=0.4, omega=3)) is c


def test_speed_map_is_fig3() -> None:
    m = compute.speed_map()
    j = int(np.argmin(np.abs(m.alpha - 5.0)))
    i = int(np.argmin(np.abs(m.beta - 0.0)))
    a, b = m.alpha[j], m.beta[i]
    D, T = a + 16 * b + a * b, a + 5 * b + 5
    assert m.V[i, j] == pytest.approx((1 - b) * D / T**2, rel=1e-12)
    # alpha < 0 at beta = 0 makes D < 0: outside eq. (5), no value
    assert np.isnan(m.V[i, np.argmin(np.abs(m.alpha + 3.0))])
    # the optima: case I alpha = 5 (paper, after eq. 10), case II beta = 1/3 with V = 0.08
    assert m.optima["I"][:2] == pytest.approx((5.0, 0.0), abs=1e-6)
    assert m.optima["II"][1:] == pytest.approx((1 / 3, 0.08), abs=1e-6)


@pytest.mark.parametrize("a, b, e, w", [(5.0, 0.0, 0.4, 2.2), (0.5, 0.2, 0.6, 0.2)])
def test_frames_are_one_period_of_the_periodic_gait(a, b, e, w) -> None:  # noqa: ANN001
    from magswim.plotting.animation import animation_data

    inp = compute.dimensionless_inputs(alpha=a, beta=b, eps=e, omega=w)
    p = compute.point(inp)
    fr = compute.frames(inp, p)
    assert fr.ends.shape == (compute.FRAMES + 1, 2, 2, 2)
    # a second method: time-marching the equations of motion over the period (solve_ivp,
    # through the animation module) from the orbit's state at t = 0; both are far more accurate
    # than 1e-7 l (they agree to ~1e-9 l here)
    q0 = np.concatenate([[0.0, 0.0], p.orbit.shape_at(0.0)])
    marched, _ = animation_data(compute.model_of(inp), periods=1,
                                frames_per_period=compute.FRAMES, q0=q0)  # fmt: skip
    np.testing.assert_allclose(fr.trail, marched.trail, atol=1e-7)
    np.testing.assert_allclose(fr.ends, marched.ends, atol=1e-7)
    # the drift over the period is the orbit's X (spectral quadrature of the same velocity)
    assert fr.trail[-1, 0] - fr.trail[0, 0] == pytest.approx(p.X, rel=1e-9)
    # the shape returns to itself after one period (a periodic gait, not the start from rest)
    d0, d1 = fr.ends[0] - fr.trail[0], fr.ends[-1] - fr.trail[-1]
    np.testing.assert_allclose(d0, d1, atol=1e-5)
    # B(t)/b_x = (1, eps sin(omega t)): (1, 0) at t = 0 and (1, eps) a quarter period later
    np.testing.assert_allclose(fr.field[0], [1.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(fr.field[compute.FRAMES // 4], [1.0, e], atol=1e-12)


@pytest.mark.parametrize(
    "kwargs, name",
    [(dict(alpha=5, beta=0, eps=-0.1, omega=1), "eps"),
     (dict(alpha=5, beta=0, eps=0.4, omega=0), "omega"),
     (dict(alpha=float("nan"), beta=0, eps=0.4, omega=1), "alpha")],
)  # fmt: skip
def test_invalid_dimensionless_input(kwargs, name) -> None:  # noqa: ANN001
    with pytest.raises(ParameterError, match=name):
        compute.dimensionless_inputs(**kwargs)


def test_invalid_device_input() -> None:
    dev = load_device("example")
    with pytest.raises(ParameterError, match="frequency"):
        compute.device_inputs(dev, 0.0)
    with pytest.raises(ParameterError, match="magnetic_moment"):
        compute.device_inputs(dev.with_values({"link2.magnetic_moment": 0.0}), 10.0)
