"""A new drag model plugs in without editing ``src/``: a toy isotropic drag defined here alone.

Isotropic drag (``c_n = c_t = c`` on every link, force ``-c l_i u_i``) makes the net force
``-c sum_i l_i u_i = -c d/dt (sum_i l_i r_i)``; zero net force (no inertia) means the
length-weighted centroid of the links never moves. Over one period of a periodic stroke the
shape returns, so link 1's centre returns too: the displacement per cycle is ``X = 0`` (and
``Y = 0``) for every field and every chain, whatever the magnetisations and joints. That exact
zero is the independent expected value; the periodic solver and the time-marcher both run on
the toy model through the public :class:`~magswim.model.drag.DragModel` protocol.
"""

from __future__ import annotations

import numpy as np
import pytest

from magswim import ChainModel, Swimmer
from magswim.gait.marching import march_gait
from magswim.model.drag import DragModel
from magswim.parameters.field import FourierField, OscillatingField
from magswim.solvers.periodic import periodic_orbit


class IsotropicDrag:
    """``f_i = -c l_i u_i``, ``M_i = -c l_i^3 w_i/12`` with ``c = body.c_t`` (``c_n`` unused):
    ``R = sum_i c l_i J_i^T J_i + c l_i^3/12 G_i^T G_i`` through the kinematics alone."""

    def resistance(self, q, body, kinematics):  # noqa: ANN001, ANN201
        q = np.asarray(q, dtype=float)
        lengths = np.asarray(body.lengths, dtype=float)
        c = np.asarray(body.c_t, dtype=float)[..., None] * lengths  # (..., N)
        jac = kinematics.velocity_jacobians(q, lengths)  # (..., N, 2, n)
        g = kinematics.angle_map(lengths.shape[-1])  # (N, n)
        r = np.einsum("...i,...ikc,...ikd->...cd", c, jac, jac)
        return r + np.einsum("...i,ic,id->...cd", c * lengths**2 / 12.0, g, g)


CHAIN = Swimmer.chain(3, length=[1.0, 0.7, 1.3], magnetization=[0.0, 0.3, 1.0],
                      stiffness=[1.0, 0.6], c_t=0.9)  # fmt: skip
FIELDS = [
    OscillatingField(1.0, 0.6, 1.7),
    FourierField(1.0, 0.9, bx_cos=[0.2], by_sin=[0.5, 0.15], by_cos=[0.0, 0.1]),
]


def test_the_toy_model_is_a_drag_model_and_matches_rft_at_equal_coefficients():
    assert isinstance(IsotropicDrag(), DragModel)
    iso = Swimmer.chain(3, length=[1.0, 0.7, 1.3], c_t=0.9, drag_ratio=1.0)
    model, toy = ChainModel(iso), ChainModel(iso, drag=IsotropicDrag())
    q = np.random.default_rng(4).uniform(-1.5, 1.5, (6, 5))
    # local RFT with c_n = c_t is the same physics by another formula: rounding only
    np.testing.assert_allclose(toy.resistance(q), model.resistance(q), rtol=1e-13, atol=1e-13)


@pytest.mark.parametrize("field", FIELDS, ids=["paper", "fourier"])
def test_isotropic_drag_does_not_swim_periodic_solver(field):
    orbit = periodic_orbit(ChainModel(CHAIN, field, drag=IsotropicDrag()))
    assert orbit.status.ok and not orbit.symmetric
    # |X| against the size of the integrand it is the mean of: rounding, ~1e-16 of it
    swim = periodic_orbit(ChainModel(CHAIN, field))  # the same chain with slender-rod drag
    assert abs(float(orbit.X)) < 1e-11 * abs(float(swim.X))
    assert abs(float(orbit.Y)) < 1e-11 * abs(float(swim.X))
    assert abs(float(swim.X)) > 1e-3  # the control swims, so the zero is not trivial


def test_isotropic_drag_does_not_swim_marcher():
    # two unequal links, a stiff joint: the transient settles in a few periods (a second)
    two = Swimmer((1.0, 0.6), (0.0, 1.0), (2.0,), 0.75)
    gait = march_gait(ChainModel(two, FIELDS[0], drag=IsotropicDrag()), atol_X=1e-10)
    # the marcher's X is accurate to max(rtol_X |X|, atol_X) (its contract): 0 to 1e-10
    assert gait.success and abs(gait.X) <= 1e-10
