"""The characteristic times derived in general symbols (magswim.theory.symbolic_scales)."""

from __future__ import annotations

import sympy as sp

from magswim.theory import symbolic as s

a, b, w = s.alpha, s.beta, s.omega


def test_time_scales_equal_paper():
    l, c_t, k, h2, b_x = sp.symbols("l c_t k h2 b_x", positive=True)
    ts = s.time_scales()
    assert sp.simplify(ts.t_m - 4 * c_t * l**3 / (3 * b_x * h2)) == 0
    assert sp.simplify(ts.t_k - c_t * l**3 / (12 * k)) == 0
    printed_joint = -6 * k * (3 + sp.cos(s.phi)) / (c_t * l**3 * (3 - sp.cos(s.phi))) * s.phi
    assert sp.simplify(ts.joint_rate - printed_joint) == 0
    # magswim's units l = c_t * 4/3 ... : l = 1, c_t = 3/4, b_x = h2 = 1 give t_m = 1, alpha = 16 k
    assert ts.t_m.subs({l: 1, c_t: sp.Rational(3, 4), b_x: 1, h2: 1}) == 1
    assert (
        sp.simplify((ts.t_m / ts.t_k).subs({l: 1, c_t: sp.Rational(3, 4), b_x: 1, h2: 1})) == 16 * k
    )
