"""The swimmer's gait branches: eq. 5's boundary and the held-out example's pitchfork."""

from __future__ import annotations

import numpy as np
import pytest

from magswim import ChainModel, periodic_orbit
from magswim.continuation import gait_branch, straight_state_loss
from magswim.theory import leading_order as lo

EXAMPLE = dict(alpha=-2.46, beta=0.186, omega=0.24174366589426918)


def test_straight_state_loss_is_the_boundary_of_eq_5():
    # eq. 5: det = alpha + 16 beta + alpha beta changes sign at alpha = -16 beta/(1 + beta)
    value, kind = straight_state_loss(alpha=-2.0, beta=0.186, vary="alpha", span=(-3.0, -2.0))
    assert kind == "fold"
    assert value == pytest.approx(-16 * 0.186 / 1.186, rel=1e-10)  # bisection to 1e-12
    assert lo.determinant(alpha=value, beta=0.186) == pytest.approx(0.0, abs=1e-10)
    value, kind = straight_state_loss(alpha=-2.46, beta=0.5, vary="beta", span=(0.0, 0.5))
    assert value == pytest.approx(2.46 / (16 - 2.46), rel=1e-10)
    assert straight_state_loss(alpha=5.0, beta=0.0, vary="beta", span=(0.0, 1.0)) is None


def _mu_max(eps: float) -> float:
    """The largest multiplier by the periodic solver's own Magnus integration of the monodromy
    (on the half period with the symmetry): a second method beside the branch's Hill's
    method on the whole period."""
    orbit = periodic_orbit(ChainModel.dimensionless(**EXAMPLE, eps=eps), floquet="magnus")
    return float(np.abs(orbit.floquet_multipliers).max())


def test_held_out_example_pitchfork_checked_by_the_magnus_multipliers():
    br = gait_branch(**EXAMPLE, eps=0.27, vary="eps", span=(0.27, 0.3), switch=False)
    (pf,) = br.bifurcations
    assert pf.type == "pitchfork"
    # the other method: the Magnus monodromy either side (0.1 % in eps) crosses 1 there
    assert _mu_max(pf.value * (1 - 1e-3)) < 1 < _mu_max(pf.value * (1 + 1e-3))
    # and at the located value it is 1 to the Magnus scheme's accuracy (~1e-7 at 256 steps)
    assert _mu_max(pf.value) == pytest.approx(1.0, abs=1e-6)
    # the critical mode breaks the symmetry: the half-period multiplier is -1, not +1
    half = pf.point.half_multipliers
    assert half[np.argmin(np.abs(np.abs(half) - 1))].real == pytest.approx(-1.0, abs=1e-8)


def test_no_gait_at_the_start_is_refused():
    with pytest.raises(ValueError, match="gait"):
        gait_branch(alpha=-8.0, beta=0.186, eps=0.1, omega=0.24, vary="eps", span=(0.05, 0.6))
    with pytest.raises(ValueError, match="range"):
        gait_branch(**EXAMPLE, eps=0.9, vary="eps", span=(0.05, 0.6))
    with pytest.raises(ValueError, match="vary"):
        gait_branch(**EXAMPLE, eps=0.1, vary="gamma", span=(0.05, 0.6))


@pytest.mark.parametrize("side", [-1, 1])
def test_pitchfork_checked_by_the_marched_period_map(side):
    # a third method: march a small perturbation of the orbit (magswim.solvers.integrate, LSODA
    # at rtol 1e-12) over whole periods; its growth per period is the leading multiplier of the
    # period map (the other is ~1e-40 and gone after one period), < 1 before the pitchfork and
    # > 1 after it, equal to the branch's Hill multiplier to the march's ~1e-5
    from magswim.solvers.integrate import simulate

    br = gait_branch(**EXAMPLE, eps=0.28, vary="eps", span=(0.28, 0.29), switch=False)
    (pf,) = br.bifurcations
    eps = pf.value * (1 + side * 1e-2)
    model = ChainModel.dimensionless(**EXAMPLE, eps=eps)
    orbit = periodic_orbit(model)
    c = orbit.coefficients
    a0 = np.real(c[0] + 2 * c[1:].sum(axis=0))  # the orbit at t = 0
    T = float(orbit.period)
    q0 = np.array([0.0, 0.0, a0[0], a0[1] + 1e-6])
    tr = simulate(model, (0, 4 * T), q0, t_eval=np.arange(5) * T, rtol=1e-12, atol=1e-14)
    dev = np.linalg.norm(tr.q[:, 2:] - a0, axis=1)
    growth = dev[2:] / dev[1:-1]
    mu = _mu_max(eps)
    assert (growth < 1).all() if side < 0 else (growth > 1).all()
    assert growth == pytest.approx(mu, rel=2e-5)


def test_gait_pitchfork_in_alpha_tends_to_eq_5_as_eps_goes_to_0():
    # the gait continued in alpha loses stability where the straight state does, up to O(eps^2)
    # (the orbit's amplitude is O(eps)): the located pitchforks at eps = 0.02 and 0.04 differ
    # from eq. 5's alpha = -16 beta/(1 + beta) by a ratio of 4, and their Richardson
    # extrapolation to eps = 0 leaves the O(eps^4) term, measured 1.4e-6 (bound 1e-5)
    boundary = -16 * 0.186 / 1.186
    found = []
    for eps in (0.02, 0.04):
        br = gait_branch(**EXAMPLE, eps=eps, vary="alpha", span=(-2.6, -2.46), switch=False)
        (pf,) = br.bifurcations
        assert pf.type == "pitchfork"
        found.append(pf.value)
    assert (found[1] - boundary) / (found[0] - boundary) == pytest.approx(4.0, rel=0.02)
    assert (4 * found[0] - found[1]) / 3 == pytest.approx(boundary, abs=1e-5)
