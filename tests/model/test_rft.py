"""``magswim.model.rft``: local resistive-force theory dissipates what eq. (1) says it does."""

from __future__ import annotations

import numpy as np
import pytest

from magswim.errors import ParameterError
from magswim.model import equations as eq
from magswim.model.body import Body, LinkBody
from magswim.model.drag import DragModel
from magswim.model.kinematics import PlanarChain
from magswim.model.rft import LocalRFT


def test_dissipation_is_the_sum_of_the_link_drag_powers():
    """``qdot^T R qdot`` against the power of eq. (1)'s forces on each link, computed from the
    link velocities by finite differences of the positions (another route)."""
    rng = np.random.default_rng(3)
    lengths = np.array([1.0, 0.5, 1.5])
    body = LinkBody(lengths, np.zeros(3), np.asarray(0.8), np.asarray(1.9))
    assert isinstance(body, Body) and body.n_links == 3 and isinstance(LocalRFT(), DragModel)
    q, qdot = rng.uniform(-1, 1, 5), rng.normal(size=5)
    r = LocalRFT().resistance(q, body, PlanarChain())
    h = 1e-6
    u = (eq.link_centers(q + h * qdot, lengths) - eq.link_centers(q - h * qdot, lengths)) / (2 * h)
    t, n = eq.frames(q)
    w = eq.angle_map(3) @ qdot
    ut, un = np.sum(u * t, -1), np.sum(u * n, -1)
    power = np.sum(lengths * (0.8 * ut**2 + 1.9 * un**2) + 1.9 * lengths**3 / 12 * w**2)
    # central differences: relative error ~ h^2
    assert qdot @ r @ qdot == pytest.approx(power, rel=1e-9)
    np.testing.assert_allclose(r, r.T, atol=1e-15)


def test_rft_is_planar():
    body = LinkBody(np.ones(2), np.zeros(2), np.asarray(1.0), np.asarray(2.0))
    with pytest.raises(ParameterError, match="kinematics"):
        LocalRFT().resistance(np.zeros(4), body, object())
