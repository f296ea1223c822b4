"""``magswim.model.device``: a device file's model, with the joint law of each joint."""

from __future__ import annotations

import math

from magswim.model.device import device_model, joint_law
from magswim.model.joints import LinearSpring
from magswim.parameters.device import load_device


def test_device_model_is_its_swimmer_in_its_field():
    dev = load_device("example")
    m = device_model(dev, 5.0)
    assert m.n_links == dev.n_links and m.swimmer == dev.swimmer()
    assert math.isclose(m.period, 1 / 5.0, rel_tol=1e-15)  # T = 2 pi/(2 pi f): rounding
    assert all(isinstance(j, LinearSpring) for j in m.joints)
    assert m.joints[0].k == joint_law(dev.joints[0]).k == dev.joints[0].stiffness
    m2 = device_model(dev.with_values({"field.b_y": 0.5 * dev.field.b_x}), 5.0)
    assert m2.field.eps == 0.5  # b_y/b_x from the file's values
