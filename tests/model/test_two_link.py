"""``magswim.model.two_link``: the closed-form evaluator's contract (gains, parameters, eps)."""

from __future__ import annotations

import numpy as np
import pytest

from magswim.errors import ParameterError
from magswim.model.generic_shape import GenericShapeDynamics
from magswim.model.shape_contract import ShapeDynamics
from magswim.model.two_link import TwoLinkShapeDynamics
from two_link_points import random_two_link


def test_gain_reproduces_the_lab_velocity():
    """``xdot = G_x(a) . adot`` (Stokes flow: the lab velocity is linear in the shape rates),
    with ``adot`` and ``xdot`` from the rates themselves; and the generic evaluator's gain (from
    the force rows of its R) is the same function."""
    rng = np.random.default_rng(21)
    p = random_two_link(rng, 5)
    dyn = TwoLinkShapeDynamics(**p)
    assert isinstance(dyn, ShapeDynamics) and dyn.gain_form
    s = rng.uniform(0, 2 * np.pi, (5, 6))
    a = rng.uniform(-2, 2, (5, 6, 2))
    r = dyn.rates(s, a, gains=True)
    gx, gy = dyn.lab_velocity_gain(a)
    np.testing.assert_allclose(np.sum(gx * r.rates, -1), r.xdot, rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(np.sum(gy * r.rates, -1), r.ydot, rtol=1e-12, atol=1e-13)
    np.testing.assert_array_equal(np.stack(r.gain_x, -1), gx)  # the same expressions
    ggx, ggy = GenericShapeDynamics(params=p).lab_velocity_gain(a)
    np.testing.assert_allclose(ggx, gx, rtol=1e-11, atol=1e-12)
    np.testing.assert_allclose(ggy, gy, rtol=1e-11, atol=1e-12)


def test_rates_are_affine_in_each_parameter_and_in_the_field():
    rng = np.random.default_rng(22)
    p = random_two_link(rng, 3)
    dyn = TwoLinkShapeDynamics(**p)
    a = rng.uniform(-1, 1, (3, 4, 2))
    s = rng.uniform(0, 6, (3, 4))
    for name in dyn.parameter_names:
        f = [dyn.with_parameter(name, np.full(3, v)).rates(s, a).rates for v in (0.0, 1.0, 3.0)]
        np.testing.assert_allclose(f[2] - f[0], 3 * (f[1] - f[0]), rtol=1e-12, atol=1e-12)
    with pytest.raises(ParameterError):
        dyn.with_parameter("l1", np.ones(3))
    one, zero = np.ones((3, 4)), np.zeros((3, 4))
    f0, f1, f2 = (
        dyn.rates(None, a, field=b).rates for b in ((zero, zero), (one, zero), (2 * one, zero))
    )
    np.testing.assert_allclose(f2 - f0, 2 * (f1 - f0), rtol=1e-12, atol=1e-12)


def test_subset_and_eps_keep_the_points():
    rng = np.random.default_rng(23)
    dyn = TwoLinkShapeDynamics(**random_two_link(rng, 5))
    s = rng.uniform(0, 6, (2, 3))
    a = rng.uniform(-1, 1, (2, 3, 2))
    sub = dyn.subset(np.array([1, 3]))
    assert sub.size == 2 and sub.paper_field and sub.b_x.tolist() == dyn.b_x[[1, 3]].tolist()
    np.testing.assert_array_equal(sub.eps, dyn.eps[[1, 3]])
    half = sub.with_eps(sub.eps / 2)
    np.testing.assert_array_equal(half.eps, sub.eps / 2)
    # the length scale eps^2 l, l the mean link length
    np.testing.assert_allclose(
        half.length_scale(), (sub.eps / 2) ** 2 * (sub.p["l1"] + sub.p["l2"]) / 2
    )
    assert half.rates(s, a).rates.shape == (2, 3, 2)
