"""Continuation on toy shape dynamics whose bifurcations are known in closed form."""

from __future__ import annotations

import numpy as np
import pytest

from magswim.continuation import continue_branch
from magswim.model.shape_contract import Rates
from magswim.solvers.periodic.collocation import phases


class Toy:
    """A one-point shape dynamics ``da/dt = f(s, a; p)`` given by ``rhs`` and its Jacobian."""

    n, size = 2, 1
    eps = b_x = None
    gain_form = complex_step = False
    parameter_names = ()

    def __init__(self, p, rhs, jac, omega=1.0, symmetric=False):
        self.p, self._rhs, self._jac = p, rhs, jac
        self.omega = np.array([omega])
        self.paper_field = symmetric

    def rates(self, s, a, *, jacobian=False, velocities=True, gains=False, field=None):
        f = self._rhs(s[0], a[0], self.p)[None]
        j = self._jac(s[0], a[0], self.p)[None] if jacobian else None
        return Rates(rates=f, jacobian=j)


def start(family, p, k=16):
    """A start on the nodes (the corrector makes it exact)."""
    return np.zeros((2 * k + 1, 2)), family


def fold_family(p):
    # a1' = -a1 + sin s (slaved); a2' = p - 1 - a2^2: orbits a2 = +-sqrt(p - 1), a fold at p = 1
    def rhs(s, a, p):
        return np.stack([-a[:, 0] + np.sin(s), p - 1 - a[:, 1] ** 2], axis=-1)

    def jac(s, a, p):
        j = np.zeros(a.shape + (2,))
        j[:, 0, 0] = -1.0
        j[:, 1, 1] = -2 * a[:, 1]
        return j

    return Toy(p, rhs, jac)


def test_fold_located_at_its_closed_form_and_passed():
    s = phases(16)
    nodes = np.stack([(np.sin(s) - np.cos(s)) / 2, np.ones_like(s)], axis=-1)  # exact at p = 2
    br = continue_branch(fold_family, nodes, 2.0, (0.5, 3.0), switch=False)
    folds = [b for b in br.bifurcations if b.type == "fold"]
    # closed form: p = 1 (a2 = 0); the test asks 1e-8 relative, the location gives ~1e-12
    assert len(folds) == 1 and folds[0].value == pytest.approx(1.0, rel=1e-8)
    # both branches followed through the fold: a2 = +sqrt(p - 1) stable, -sqrt(p - 1) unstable
    for pt in br.points:
        a2 = pt.nodes[:, 1].mean()
        assert abs(abs(a2) - np.sqrt(max(pt.value - 1, 0))) < 1e-9
        assert pt.stable == (a2 > 0)
    assert {np.sign(pt.nodes[:, 1].mean()) for pt in br.points if pt.value > 1.5} == {-1, 1}
    # the exact multiplier of a2: exp(-2 a2 T), T = 2 pi (Hill's method is spectral)
    pt = br.points[len(br.points) // 3]
    a2 = pt.nodes[:, 1].mean()
    assert np.abs(pt.multipliers).max() == pytest.approx(
        max(np.exp(-2 * a2 * 2 * np.pi), np.exp(-2 * np.pi)), rel=1e-9
    )


OMEGA_PD = 1.0


def pd_family(p):
    # x' = R(s/2) A R(-s/2) x + (sin s, 0), A = diag(p, -1): in y = R(-s/2) x the system is
    # y' = (A - omega/2 J) y, and the monodromy is R(pi) exp(B T) = -exp(B T), B = A - omega/2 J:
    # a multiplier -1 where det B = omega^2/4 - p = 0, i.e. p = omega^2/4 (period doubling)
    def mat(s, p):
        c, si = np.cos(s / 2), np.sin(s / 2)
        r = np.array([[c, -si], [si, c]]).transpose(2, 0, 1)
        a = np.diag([p, -1.0])
        return r @ a @ r.transpose(0, 2, 1)

    def rhs(s, a, p):
        return np.einsum("mij,mj->mi", mat(s, p), a) + np.stack([np.sin(s), 0 * s], axis=-1)

    def jac(s, a, p):
        return mat(s, p)

    return Toy(p, rhs, jac, omega=OMEGA_PD)


def test_period_doubling_located_at_its_closed_form():
    nodes = np.zeros((33, 2))
    br = continue_branch(pd_family, nodes, 0.0, (-0.5, 0.5), switch=False)
    pds = [b for b in br.bifurcations if b.type == "period_doubling"]
    # closed form p = omega^2/4; located to 1e-8 relative as the issue asks
    assert len(pds) == 1 and pds[0].value == pytest.approx(OMEGA_PD**2 / 4, rel=1e-8)
    assert pds[0].multipliers[0] == pytest.approx(-1.0, abs=1e-8)
    assert not [b for b in br.bifurcations if b.type in ("fold", "branch_point")]


def pitchfork_family(p):
    # a1' = -a1 + sin s, a2' = (p - 1) a2 - a2^3: f(s + pi, -a) = -f(s, a) (the half-wave
    # symmetry); the symmetric orbit has a2 = 0, and a2 = +-sqrt(p - 1) (constant: not
    # antisymmetric) bifurcate at p = 1: a symmetry-breaking pitchfork, multiplier exp((p-1)T)
    def rhs(s, a, p):
        return np.stack([-a[:, 0] + np.sin(s), (p - 1) * a[:, 1] - a[:, 1] ** 3], axis=-1)

    def jac(s, a, p):
        j = np.zeros(a.shape + (2,))
        j[:, 0, 0] = -1.0
        j[:, 1, 1] = p - 1 - 3 * a[:, 1] ** 2
        return j

    return Toy(p, rhs, jac, symmetric=True)


def test_symmetry_breaking_pitchfork_and_the_switched_branch():
    s = phases(16)
    nodes = np.stack([(np.sin(s) - np.cos(s)) / 2, 0 * s], axis=-1)
    br = continue_branch(pitchfork_family, nodes, 0.5, (0.0, 2.0))
    pf = [b for b in br.bifurcations if b.type == "pitchfork"]
    assert len(pf) == 1 and pf[0].value == pytest.approx(1.0, rel=1e-8)  # closed form p = 1
    # no fold: the symmetric branch crosses p = 1 (its multiplier exp((p - 1) 2 pi) through +1)
    assert not [b for b in br.bifurcations if b.type == "fold"]
    # the switched branch: a2 = +-sqrt(p - 1) (closed form), stable, not symmetric
    side = [pt for pt, bid in zip(br.points, br.branch_ids, strict=True) if bid == 1]
    assert len(side) > 3
    for pt in side[1:]:
        assert abs(pt.nodes[:, 1].mean()) == pytest.approx(np.sqrt(pt.value - 1), abs=1e-9)
        assert pt.stable and not pt.symmetric
    main = [pt for pt, bid in zip(br.points, br.branch_ids, strict=True) if bid == 0]
    assert all(pt.symmetric and pt.stable == (pt.value < 1) for pt in main)


def test_start_outside_the_span_is_refused():
    with pytest.raises(ValueError, match="start_value"):
        continue_branch(fold_family, np.zeros((33, 2)), 5.0, (0.5, 3.0))


def ns_family(p):
    # a' = B a + (sin s, 0), B = [[p - 1, -0.3], [0.3, p - 1]]: multipliers exp((p - 1 +- 0.3 i) T),
    # T = 2 pi, a complex pair through the unit circle at p = 1 (Neimark-Sacker)
    b = np.array([[p - 1, -0.3], [0.3, p - 1]])

    def rhs(s, a, p):
        return a @ b.T + np.stack([np.sin(s), 0 * s], axis=-1)

    def jac(s, a, p):
        return np.broadcast_to(b, a.shape + (2,)).copy()

    return Toy(p, rhs, jac)


def test_neimark_sacker_located_at_its_closed_form():
    br = continue_branch(ns_family, np.zeros((33, 2)), 0.5, (0.0, 1.5), switch=False)
    ns = [b for b in br.bifurcations if b.type == "neimark_sacker"]
    assert len(ns) == 1 and ns[0].value == pytest.approx(1.0, rel=1e-8)  # closed form p = 1
    mu = ns[0].multipliers
    # the pair on the unit circle at the angle 0.3 T = 0.6 pi (closed form)
    assert np.abs(mu) == pytest.approx([1.0, 1.0], abs=1e-8)
    assert abs(np.angle(mu[0])) == pytest.approx(0.6 * np.pi, abs=1e-8)
    assert {b.type for b in br.bifurcations} == {"neimark_sacker"}
