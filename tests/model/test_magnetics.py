"""``magswim.model.magnetics``: the link moments' forces are minus the gradient of the energy."""

from __future__ import annotations

import numpy as np

from magswim.model import equations as eq
from magswim.model.body import LinkBody
from magswim.model.kinematics import PlanarChain
from magswim.model.magnetics import LinkMoments, Magnetics


def test_forces_are_the_gradient_of_the_magnetic_energy():
    """``U = -sum_i h_i t_i . B`` (a moment along each link), so ``F = -dU/dq``: an independent
    route to eq. (3)'s torques summed through the kinematics."""
    h = np.array([0.4, -1.0, 2.0])
    body = LinkBody(np.ones(3), h, np.asarray(1.0), np.asarray(2.0))
    B = np.array([0.7, -0.3])
    q = np.random.default_rng(2).uniform(-2, 2, 5)
    assert isinstance(LinkMoments(), Magnetics)
    f = LinkMoments().forces(q, B, body, PlanarChain())

    def energy(z: np.ndarray) -> float:
        t, _ = eq.frames(z)
        return float(-np.sum(h * (t @ B)))

    d = 1e-6
    grad = [(energy(q + d * e) - energy(q - d * e)) / (2 * d) for e in np.eye(5)]
    np.testing.assert_allclose(f, -np.array(grad), atol=1e-9)  # central differences, ~d^2
