"""``magswim.model.generic_shape``: the generic evaluator's contract on N links."""

from __future__ import annotations

import numpy as np
import pytest

from magswim import ChainModel, Swimmer
from magswim.errors import NumericalError
from magswim.model.generic_shape import GenericShapeDynamics
from magswim.model.shape_contract import ShapeDynamics
from magswim.parameters.field import CustomField, OscillatingField


def test_rates_of_a_chain_are_its_equations_of_motion():
    m = ChainModel(Swimmer.chain(3, length=[1.0, 0.5, 0.8]), OscillatingField(1.0, 0.4, 2.0))
    dyn = GenericShapeDynamics(m)
    assert isinstance(dyn, ShapeDynamics) and dyn.n == 3 and not dyn.paper_field
    assert dyn.eps is None and dyn.straight_state() is None and dyn.subset([0]) is dyn
    rng = np.random.default_rng(5)
    s = rng.uniform(0, 6, (1, 4))
    a = rng.uniform(-1, 1, (1, 4, 3))
    r = dyn.rates(s, a, jacobian=True, gains=True)
    q = np.concatenate([np.zeros((1, 4, 2)), a], -1)
    qd = m.rhs(s / dyn.omega[:, None], q)
    np.testing.assert_array_equal(r.rates, qd[..., 2:])
    np.testing.assert_array_equal(r.xdot, qd[..., 0])
    # Stokes flow: the lab velocity is the gain times the shape rates
    xd = sum(g * r.rates[..., c] for c, g in enumerate(r.gain_x))
    np.testing.assert_allclose(xd, r.xdot, rtol=1e-11, atol=1e-13)
    # forward differences against central differences of the same rates: O(sqrt(eps_machine))
    h = 1e-6
    for c in range(3):
        up, dn = a.copy(), a.copy()
        up[..., c] += h
        dn[..., c] -= h
        fd = (dyn.rates(s, up).rates - dyn.rates(s, dn).rates) / (2 * h)
        np.testing.assert_allclose(r.jacobian[..., c], fd, rtol=1e-5, atol=1e-6)
    with pytest.raises(NumericalError):
        dyn.with_eps(np.ones(1))


def test_length_scale_and_mean_field():
    m = ChainModel(Swimmer.chain(3, length=[1.0, 0.5, 0.9]), OscillatingField(2.0, 0.5, 1.0))
    dyn = GenericShapeDynamics(m)
    assert dyn.length_scale()[0] == pytest.approx(0.25 * 0.8, rel=1e-15)  # eps^2 mean(l)
    assert [float(v[0]) for v in dyn.mean_field()] == [2.0, 0.0]
    odd = ChainModel(Swimmer(), CustomField(lambda t: np.stack([np.cos(t), np.sin(t)], -1), 6.0))
    assert GenericShapeDynamics(odd).mean_field() is None
