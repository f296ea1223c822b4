"""The waveform optimiser: the optimum's speed by an independent method, the coil limit on a
finer grid, the leading-order limits (RMS: one harmonic; peak: the quadratic form's optimum), bad
input."""

from __future__ import annotations

import math

import numpy as np
import pytest

from magswim import ChainModel, march_gait, theory
from magswim.design.waveform import (
    WaveformOptimum,
    leading_order_waveform,
    optimal_waveform,
    peak_values,
)
from magswim.design.waveform_problem import WaveformProblem, waveform_swimmer
from magswim.errors import ParameterError
from magswim.parameters.field import MAX_HARMONICS
from magswim.theory import waveform as lo


@pytest.fixture(scope="module")
def case_I_peak() -> WaveformOptimum:  # noqa: N802
    return optimal_waveform(alpha=5.0, beta=0.0, eps_max=0.4, harmonics=3)


def _dense_by(opt: WaveformOptimum, n: int = 200_001) -> np.ndarray:
    s = np.linspace(0, 2 * np.pi, n)
    return opt.field().components(s)[1]


def test_optimum_speed_is_reproduced_by_time_marching(case_I_peak):
    opt = case_I_peak
    model = ChainModel.dimensionless(alpha=5.0, beta=0.0, field=opt.field())
    # time marching with the generic N-link core and the field's B(t): an independent method,
    # settled to rtol_X = 1e-9 (its stated accuracy), compared at 1e-6 as the issue asks
    gait = march_gait(model, rtol_X=1e-9)
    assert gait.V / opt.eps_max**2 == pytest.approx(opt.V_norm, rel=1e-6)


def test_peak_limit_holds_on_a_finer_grid(case_I_peak):
    opt = case_I_peak
    by = _dense_by(opt)
    # 200001 phases (800x the optimisation grid): the limit holds to rounding, and is active
    assert np.max(np.abs(by)) <= opt.eps_max * (1 + 1e-12)
    assert np.max(np.abs(by)) == pytest.approx(opt.eps_max, rel=1e-6)
    assert opt.max_abs_b_y == pytest.approx(np.max(np.abs(by)), rel=1e-9)


def test_optimum_beats_the_sinusoid_and_flattens_it(case_I_peak):
    opt = case_I_peak
    assert opt.gain > 1.2
    assert opt.floquet_max < 1
    # the best sinusoid, independently: a scan of the exact V over omega at eps = 0.4
    w = np.linspace(1.5, 3.5, 201)
    v = ChainModel.dimensionless(alpha=5.0, beta=0.0, eps=0.4, omega=w)
    from magswim import periodic_orbit

    vs = periodic_orbit(v).V / 0.4**2
    # the scan's maximum (spacing 0.01: error ~ V'' h^2/8 ~ 1e-6) is below the refined one
    assert np.max(vs) <= opt.V_norm_sinusoid * (1 + 1e-9)
    assert np.max(vs) == pytest.approx(opt.V_norm_sinusoid, rel=1e-4)
    # square-like: the third harmonic has the sign that flattens the peaks of sin
    assert opt.by_sin[2] * opt.by_sin[0] > 0


def test_rms_leading_order_optimum_is_one_harmonic_at_omega_v():
    # theory: sum_n r_n^2 g(n omega) with sum r_n^2 <= 1 is largest with all of the power in
    # one harmonic at n omega = omega_v; the optimiser starts from random mixtures of all four
    for a, b in [(5.0, 0.0), (-2.7, 0.45)]:
        w, c, s, v = leading_order_waveform(alpha=a, beta=b, harmonics=4, constraint="rms")
        p = c**2 + s**2
        n = int(np.argmax(p)) + 1
        assert p[n - 1] / p.sum() > 1 - 1e-9
        assert n * w == pytest.approx(theory.omega_v(alpha=a, beta=b), rel=1e-6)
        assert v == pytest.approx(theory.V_max_norm(alpha=a, beta=b), rel=1e-10)


def test_rms_exact_optimum_at_small_amplitude_is_the_best_sinusoid():
    opt = optimal_waveform(alpha=5.0, beta=0.0, eps_max=0.05, harmonics=3, constraint="rms")
    p = np.square(opt.by_cos) + np.square(opt.by_sin)
    n = int(np.argmax(p)) + 1
    # one harmonic: at eps_max = 0.05 the nonlinear terms may move O(eps^4) ~ 1e-5 of the power
    # (measured: 2e-6 into the third harmonic); the leading order moves none
    assert p[n - 1] / p.sum() > 1 - 1e-4
    # the same field as the best sinusoid: the same speed up to that O(eps^4) gain, and the
    # frequency of the harmonic is the sinusoid's
    assert 1 - 1e-9 < opt.gain < 1 + 1e-4
    assert n * opt.omega == pytest.approx(opt.omega_sinusoid, rel=1e-3)
    assert opt.rms_b_y <= 0.05 / math.sqrt(2) * (1 + 1e-9)


def test_peak_exact_optimum_tends_to_the_leading_order_one():
    # at eps_max = 0.02 the O(eps^2) corrections are ~1e-3 relative
    eps = 0.02
    opt = optimal_waveform(alpha=5.0, beta=0.0, eps_max=eps, harmonics=3)
    w, c, s, v = leading_order_waveform(alpha=5.0, beta=0.0, harmonics=3)
    assert opt.V_norm == pytest.approx(v, rel=2e-3)
    sign = np.sign(opt.by_sin[0] * s[0])
    np.testing.assert_allclose(np.array(opt.by_sin) / eps, sign * s, atol=2e-2)
    assert opt.omega == pytest.approx(w, rel=2e-2)
    # and the leading-order gain over the sinusoid: V(optimal)/V_max (eq. 10)
    assert opt.gain == pytest.approx(v / theory.V_max_norm(alpha=5.0, beta=0.0), rel=3e-3)


def test_vary_bx_respects_the_field_magnitude():
    opt = optimal_waveform(alpha=5.0, beta=0.0, eps_max=0.3, harmonics=2, vary_bx=True)
    s = np.linspace(0, 2 * np.pi, 100_001)
    bx, by = opt.field().components(s)
    assert np.max(np.hypot(bx, by)) <= opt.max_field * (1 + 1e-12)
    assert opt.max_field == pytest.approx(math.sqrt(1 + 0.3**2))
    assert opt.V_norm > opt.V_norm_sinusoid
    assert opt.bx_cos is not None and len(opt.bx_cos) == 2


def test_leading_order_speed_of_the_optimum_matches_its_quadratic_form():
    w, c, s, v = leading_order_waveform(alpha=0.0, beta=1 / 3, harmonics=5)
    assert peak_values(c, s)[0] == pytest.approx(1.0, rel=1e-12)
    assert v == pytest.approx(lo.leading_order_speed(alpha=0.0, beta=1 / 3, omega=w, by_cos=c,
                                                     by_sin=s), rel=1e-14)  # fmt: skip
    assert v > theory.V_max_norm(alpha=0.0, beta=1 / 3)


def test_peak_values_against_a_dense_grid():
    rng = np.random.default_rng(5)
    c, s, xc, xs = (rng.normal(size=4) * 0.3 for _ in range(4))
    t = np.linspace(0, 2 * np.pi, 400_001)
    n = np.arange(1, 5)
    by = np.cos(np.outer(t, n)) @ c + np.sin(np.outer(t, n)) @ s
    bx = 1 + np.cos(np.outer(t, n)) @ xc + np.sin(np.outer(t, n)) @ xs
    py, pb = peak_values(c, s, xc, xs, n=64)
    # Newton-refined maxima are at least the dense-grid maxima and exceed them by at most the
    # grid's sampling error (h^2 |f''|/8 ~ 1e-10)
    assert np.max(np.abs(by)) <= py * (1 + 1e-14) and py - np.max(np.abs(by)) < 1e-9
    assert np.max(np.hypot(bx, by)) <= pb * (1 + 1e-14) and pb - np.max(np.hypot(bx, by)) < 1e-9


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(harmonics=0), "harmonics"),
        (dict(eps_max=0.0), "eps_max"),
        (dict(eps_max=-0.1), "eps_max"),
        (dict(constraint="energy"), "constraint"),
        (dict(alpha=-10.0), "alpha"),  # -T = alpha + 5 < 0: eq. (5) violated
        (dict(max_field=1.2), "max_field"),  # only with vary_bx
        (dict(vary_bx=True, max_field=0.9), "max_field"),
        (dict(max_frequency=-1.0), "max_frequency"),
        # issue 21: the limits of the work (harmonics) and of the computed range, not a hang or
        # a ZeroDivisionError (eps_max**2 = 0) or NumPy's overflow
        (dict(harmonics=MAX_HARMONICS + 1), r"harmonics=10: must be an integer in \[1, 9\]"),
        (dict(harmonics=1000), "harmonics"),
        (dict(eps_max=1e-320), r"eps_max=.*in \[0.001, 10\]"),
        (dict(eps_max=1e300), "eps_max"),
        (dict(max_frequency=1e-320), r"max_frequency=.*in \[1e-12, 1e\+12\]"),
        (dict(vary_bx=True, max_field=1e300), "max_field"),
        (dict(maxiter=0), "maxiter"),
    ],
)
def test_bad_input(kwargs, match):
    args = dict(alpha=5.0, beta=0.0, eps_max=0.4, harmonics=2) | kwargs
    with pytest.raises(ParameterError, match=match):
        optimal_waveform(**args)


def test_bad_input_swimmer():
    with pytest.raises(ParameterError, match="alpha"):
        optimal_waveform(alpha=5.0)
    with pytest.raises(ParameterError, match="alpha"):
        optimal_waveform(alpha=5.0, beta=0.0, device="example")


def test_three_link_chain_in_a_fourier_field():
    # the generic N-link path of the periodic solver in a waveform, against time-marching
    from magswim import FourierField, Swimmer, periodic_orbit

    swimmer = Swimmer.chain(3, magnetization=[0.0, 0.5, 1.0], stiffness=[0.4, 0.3], c_t=0.75)
    field = FourierField(1.0, 1.5, by_sin=[0.3, 0.0, 0.08], bx_cos=[0.0, 0.05])
    model = ChainModel(swimmer, field)
    orbit = periodic_orbit(model)
    assert orbit.status.ok
    # two independent methods; marching settled to 1e-9 relative
    assert float(orbit.X) == pytest.approx(march_gait(model, rtol_X=1e-9).X, rel=1e-7)


@pytest.mark.slow
def test_three_link_device_optimum_is_reproduced_by_marching():
    from device_texts import THREE_LINK
    from magswim.parameters.device import parse_device

    device = parse_device(THREE_LINK, "three.toml")
    opt = optimal_waveform(device=device, eps_max=0.4, harmonics=3)
    assert opt.gain >= 1.0 and opt.floquet_max < 1
    assert math.isnan(opt.alpha)  # three links: no (alpha, beta)
    model = ChainModel(device.swimmer(), opt.field(device.field.b_x))
    gait = march_gait(model, rtol_X=1e-9, atol_X=1e-18)
    v_norm = gait.V * opt.t_m / (opt.eps_max**2 * opt.length)
    assert v_norm == pytest.approx(opt.V_norm, rel=1e-6)
    assert np.max(np.abs(_dense_by(opt))) <= 0.4 * (1 + 1e-12)


@pytest.mark.parametrize("constraint", ["rms", "peak"])
def test_an_optimum_outside_the_limit_is_projected_onto_it(constraint):
    # issue 21: SLSQP may end a little outside the limit ("Positive directional derivative for
    # linesearch"); the returned optimum is scaled onto it, whatever the optimiser's last step
    from magswim.design.waveform import _limit_excess, _project

    sw = waveform_swimmer(5.0, 0.0, None)
    prob = WaveformProblem(sw, 3, constraint, 0.05, None, False, (-1.0, 2.0))
    fine = 16 * prob.s.size
    for over in (1e-9, 1e-3, 0.5):
        x = prob.pack(2.0, [0.0, 0.0, 0.004], [0.05 * (1 + over), 0.0, -0.01])
        assert _limit_excess(prob, x, fine) > 0
        y, factor = _project(prob, x, fine)
        assert 0 < factor < 1
        _, c, s, _, _ = prob.unpack(y)
        if constraint == "rms":  # exactly within the limit, and on it to rounding
            rms = math.sqrt(0.5 * float(np.sum(c**2 + s**2)))
            assert rms <= 0.05 / math.sqrt(2)
            assert rms == pytest.approx(0.05 / math.sqrt(2), rel=1e-14)
        else:  # the peak on the verification grid (refined by Newton) and on a dense one
            assert peak_values(c, s, n=fine)[0] <= 0.05
            t = np.linspace(0, 2 * np.pi, 200_001)
            by = np.sin(np.outer(t, [1, 2, 3])) @ s + np.cos(np.outer(t, [1, 2, 3])) @ c
            assert np.max(np.abs(by)) <= 0.05 * (1 + 1e-14)
        # the shape is kept: only the oscillation is scaled
        assert np.allclose(y[1:], x[1:] * factor, rtol=0, atol=1e-18) and y[0] == x[0]
    inside = prob.pack(2.0, [0.0], [0.04])
    assert _project(prob, inside, fine)[1] == 1.0


def test_a_low_frequency_bound_is_honoured_by_the_leading_order():
    # issue 21: --max-frequency=1e-9 gave SciPy's "An upper bound is less than the
    # corresponding lower bound" (the leading order's own bounds); now the search is the two
    # decades below the bound
    w, c, s, v = leading_order_waveform(alpha=5.0, beta=0.0, harmonics=2, max_frequency=1e-3)
    assert 1e-5 * (1 - 1e-12) <= w <= 1e-3 * (1 + 1e-12)
    assert v > 0 and peak_values(c, s)[0] <= 1 + 1e-12
