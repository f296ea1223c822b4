"""``magswim.model.kinematics``: the planar chain against finite differences of its geometry."""

from __future__ import annotations

import numpy as np

from magswim.model import equations as eq
from magswim.model.kinematics import Kinematics, PlanarChain


def test_velocity_jacobians_are_the_derivatives_of_the_link_centres():
    kin = PlanarChain()
    assert isinstance(kin, Kinematics) and kin.n_coordinates(4) == 6
    rng = np.random.default_rng(0)
    lengths = np.array([1.0, 0.6, 1.4, 0.8])
    q = rng.uniform(-2, 2, 6)
    jac = kin.velocity_jacobians(q, lengths)
    h = 1e-6
    for c in range(6):
        dq = np.zeros(6)
        dq[c] = h
        fd = (eq.link_centers(q + dq, lengths) - eq.link_centers(q - dq, lengths)) / (2 * h)
        # central differences of trigonometric functions of O(1): error ~ h^2 ~ 1e-12
        np.testing.assert_allclose(jac[..., c], fd, atol=1e-9)
    ang = eq.link_angles(q)
    for c in range(6):  # w = G qdot: the derivative of the link angles
        e = np.zeros(6)
        e[c] = 1.0
        np.testing.assert_allclose(kin.angle_map(4) @ e, eq.link_angles(q + e) - ang, atol=1e-14)


def test_joint_forces_do_the_virtual_work_of_the_joint_torques():
    kin = PlanarChain()
    tau = np.array([[0.3, -1.2], [2.0, 0.5]])  # (batch 2, 2 joints)
    f = kin.joint_forces(tau, (2,))
    qdot = np.random.default_rng(1).normal(size=(2, 5))
    phidot = kin.joint_angles(qdot)  # the joint rates are the last coordinates' rates
    np.testing.assert_allclose(np.sum(f * qdot, -1), np.sum(tau * phidot, -1), rtol=1e-14)
