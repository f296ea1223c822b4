"""``magswim.model.shape_contract``: both evaluators follow the contract's rules."""

from __future__ import annotations

import numpy as np
import pytest

from magswim.model.generic_shape import GenericShapeDynamics
from magswim.model.shape_contract import Rates, ShapeDynamics
from magswim.model.two_link import TwoLinkShapeDynamics
from two_link_points import random_two_link


@pytest.mark.parametrize("kind", [TwoLinkShapeDynamics, GenericShapeDynamics])
def test_rates_has_what_was_asked_for(kind):
    p = random_two_link(np.random.default_rng(31), 3)
    dyn = TwoLinkShapeDynamics(**p) if kind is TwoLinkShapeDynamics else kind(params=p)
    assert isinstance(dyn, ShapeDynamics)
    s = np.zeros((3, 5))
    a = np.full((3, 5, 2), 0.1)
    r = dyn.rates(s, a, velocities=False)
    assert isinstance(r, Rates) and r.rates.shape == (3, 5, 2)
    assert r.jacobian is None and r.xdot is None and r.ydot is None and r.gain_x is None
    full = dyn.rates(s, a, jacobian=True, gains=True)
    assert full.jacobian.shape == (3, 5, 2, 2) and full.xdot.shape == (3, 5)
    assert len(full.gain_x) == 2 and full.gain_x[0].shape == (3, 5)
    # the same rates however asked for (rule 2)
    np.testing.assert_array_equal(r.rates, full.rates)
