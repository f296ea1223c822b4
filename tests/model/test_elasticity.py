"""``magswim.model.elasticity``: joint laws one by one and the linear-spring fast path agree."""

from __future__ import annotations

import numpy as np

from magswim.model.elasticity import Elasticity, Joints
from magswim.model.joints import CallableJoint, LinearSpring


def test_linear_fast_path_equals_the_laws():
    laws = (LinearSpring(0.5), LinearSpring(-2.0))
    fast, slow = Joints(laws, np.array([0.5, -2.0])), Joints(laws, None)
    assert isinstance(fast, Elasticity)
    phi = np.random.default_rng(0).uniform(-1, 1, (4, 2))
    np.testing.assert_array_equal(fast.torques(phi), slow.torques(phi))
    np.testing.assert_array_equal(fast.torques(phi), -np.array([0.5, -2.0]) * phi)


def test_any_law_per_joint():
    cubic = CallableJoint(lambda p: -(p**3))
    j = Joints((LinearSpring(1.0), cubic), None)
    phi = np.array([[0.5, 2.0]])
    np.testing.assert_array_equal(j.torques(phi), [[-0.5, -8.0]])
