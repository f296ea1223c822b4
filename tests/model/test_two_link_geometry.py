"""``magswim.model.two_link_geometry``: the body-frame Schur complement against the generic R."""

from __future__ import annotations

import numpy as np

from magswim.model import equations as eq
from magswim.model.two_link_geometry import TwoLinkConstants, geometry
from two_link_points import random_two_link


def test_schur_complement_is_that_of_the_generic_resistance_matrix():
    """At ``theta = 0`` link 1's body frame is the lab frame, so ``S = Raa - Rap Rpp^-1 Rpa``
    and ``W = Rpp^-1 Rpa`` of :func:`magswim.model.equations.resistance_matrix` (another
    derivation of the same matrix) are the geometry's."""
    rng = np.random.default_rng(11)
    p = random_two_link(rng, 4)
    phi = rng.uniform(-2.5, 2.5, (4, 3))
    a = np.stack([np.zeros_like(phi), phi], axis=-1)
    g = geometry(TwoLinkConstants(p, 4), a)
    q = np.concatenate([np.zeros((4, 3, 3)), phi[..., None]], axis=-1)
    lengths = np.stack([p["l1"], p["l2"]], -1)[:, None, :]
    r = eq.resistance_matrix(q, lengths, p["c_t"][:, None], p["c_n"][:, None])
    rpp, rpa, raa = r[..., :2, :2], r[..., :2, 2:], r[..., 2:, 2:]
    w = np.linalg.solve(rpp, rpa)
    s = raa - np.swapaxes(rpa, -1, -2) @ w
    # entries O(1-10), two formulas of ~20 terms each: rounding
    for got, ref in ((g.stt, s[..., 0, 0]), (g.stp, s[..., 0, 1]), (g.spp, s[..., 1, 1]),
                     (g.wxt, w[..., 0, 0]), (g.wxp, w[..., 0, 1]), (g.wyt, w[..., 1, 0]),
                     (g.wyp, w[..., 1, 1])):  # fmt: skip
        np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-13)
    assert g.d_tt is None  # no derivative unless asked


def test_derivative_of_the_schur_complement_by_finite_differences():
    rng = np.random.default_rng(12)
    p = random_two_link(rng, 3)
    k = TwoLinkConstants(p, 3)
    a = rng.uniform(-2, 2, (3, 100, 2))  # 300 nodes: the closed-form derivative
    g = geometry(k, a, derivative=True)
    h = 1e-6
    up, dn = a.copy(), a.copy()
    up[..., 1] += h
    dn[..., 1] -= h
    gp, gm = geometry(k, up), geometry(k, dn)
    for d, name in ((g.d_tt, "stt"), (g.d_tp, "stp"), (g.d_pp, "spp")):
        fd = (getattr(gp, name) - getattr(gm, name)) / (2 * h)
        np.testing.assert_allclose(d, fd, rtol=1e-7, atol=1e-8)  # central differences, ~h^2
