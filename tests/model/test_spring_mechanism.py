"""The pre-loaded spring of Fig. 4 as a joint law (magswim.model.spring_mechanism)."""

import numpy as np
import pytest

from magswim.errors import ParameterError
from magswim.model.chain import ChainModel
from magswim.model.joints import JointLaw
from magswim.model.spring_mechanism import PreloadedSpring, neutral_free_length
from magswim.parameters.field import OscillatingField
from magswim.parameters.swimmer import Swimmer

SPRINGS = [
    PreloadedSpring(k_tilde=1.0, l0=0.325, b=0.5),  # stretched: destabilizing
    PreloadedSpring(k_tilde=2.5, l0=1.7, b=0.6),  # compressed: stabilizing
    PreloadedSpring(k_tilde=0.3, l0=0.0, b=1.0),  # zero free length
]
PHI = np.linspace(-3.0, 3.0, 121)


@pytest.mark.parametrize("spring", SPRINGS)
def test_torque_is_minus_energy_gradient(spring):
    # Independent route: central differences of U(phi). Truncation error h^2 |U'''|/6 <~ 1e-11
    # and rounding ~1e-16 |U|/h ~ 1e-11 for h = 1e-5, so 1e-8 is a safe bound.
    h = 1e-5
    fd = -(spring.energy(PHI + h) - spring.energy(PHI - h)) / (2 * h)
    np.testing.assert_allclose(spring.torque(PHI), fd, atol=1e-8)


@pytest.mark.parametrize("spring", SPRINGS)
def test_dtorque_is_torque_gradient(spring):
    h = 1e-5  # same error budget as above
    fd = (spring.torque(PHI + h) - spring.torque(PHI - h)) / (2 * h)
    np.testing.assert_allclose(spring.dtorque(PHI), fd, atol=1e-8)


@pytest.mark.parametrize("spring", SPRINGS)
def test_torque_matches_paper_sqrt_form(spring):
    # d/dphi of b sqrt(2+2cos phi) is -b sin(phi)/sqrt(2+2cos phi): the paper's U differentiated
    # by hand without the half-angle identity the module uses; equal to rounding.
    s = np.sqrt(2 + 2 * np.cos(PHI))
    tau = spring.k_tilde * (spring.b * s - spring.l0) * spring.b * np.sin(PHI) / s
    np.testing.assert_allclose(spring.torque(PHI), tau, rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("spring", SPRINGS)
def test_effective_stiffness_and_cubic_term(spring):
    k = spring.effective_stiffness
    assert k == pytest.approx(0.5 * spring.k_tilde * spring.b * (spring.l0 - 2 * spring.b))
    assert -spring.dtorque(np.array(0.0)) == pytest.approx(k, rel=1e-12)
    # tau + k phi = c3 phi^3 + O(phi^5): the relative remainder shrinks like phi^2.
    for phi in (1e-2, 1e-3):
        rem = spring.torque(np.array(phi)) + k * phi
        assert rem == pytest.approx(spring.cubic_coefficient * phi**3, rel=10 * phi**2)


def test_sign_of_stiffness_follows_preload():
    b = 0.4
    assert PreloadedSpring(1.0, 0.5 * b, b).effective_stiffness < 0
    assert PreloadedSpring(1.0, 0.5 * b, b).is_destabilizing
    assert PreloadedSpring(1.0, 3 * b, b).effective_stiffness > 0
    assert PreloadedSpring(1.0, neutral_free_length(b), b).effective_stiffness == 0
    assert PreloadedSpring(2.0, 0.5, 0.5).pretension == pytest.approx(1.0)


def test_with_stiffness_round_trip_and_limits():
    s = PreloadedSpring.with_stiffness(-0.16875, k_tilde=1.0, b=0.5)
    assert s.effective_stiffness == pytest.approx(-0.16875, rel=1e-14)
    assert s.l0_over_b == pytest.approx(2 - 2 * 0.16875 / 0.25)
    with pytest.raises(ParameterError, match="k"):
        PreloadedSpring.with_stiffness(-0.3, k_tilde=1.0, b=0.5)  # needs l0 < 0
    with pytest.raises(ParameterError, match="k_tilde"):
        PreloadedSpring(0.0, 1.0, 1.0)
    with pytest.raises(ParameterError, match="l0"):
        PreloadedSpring(1.0, -1.0, 1.0)
    with pytest.raises(ParameterError, match="b"):
        PreloadedSpring(1.0, 1.0, float("nan"))


def test_periodic_in_phi_and_odd():
    s = SPRINGS[0]
    np.testing.assert_allclose(s.torque(PHI + 2 * np.pi), s.torque(PHI), atol=1e-13)
    np.testing.assert_allclose(s.torque(-PHI), -s.torque(PHI), atol=1e-15)


def test_is_a_joint_law_of_the_chain_model():
    s = SPRINGS[0]
    assert isinstance(s, JointLaw)
    model = ChainModel(Swimmer.from_dimensionless(-2.7, 0.45), OscillatingField(), joints=[s])
    q = np.array([[0.0, 0.0, 0.1, 0.3], [0.0, 0.0, 0.0, -0.7]])
    np.testing.assert_allclose(model.joint_torques(q)[:, 0], s.torque(q[:, 3]))
    assert np.all(np.isfinite(model.rhs(0.3, q)))
