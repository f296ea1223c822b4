"""The spectral tools of the periodic solver (``_spectral``): exact differentiation, resampling."""

from __future__ import annotations

import numpy as np
import pytest

from magswim.solvers.periodic._spectral import fourier_diff_matrix


def test_fourier_differentiation_is_exact_for_trig_polynomials():
    m = 17
    s = 2 * np.pi * np.arange(m) / m
    f = np.sin(3 * s) + 0.5 * np.cos(8 * s)
    df = 3 * np.cos(3 * s) - 4 * np.sin(8 * s)
    np.testing.assert_allclose(fourier_diff_matrix(m) @ f, df, atol=1e-12)


def test_antiperiodic_differentiation_is_exact_for_odd_harmonics():
    from magswim.solvers.periodic._spectral import antiperiodic_diff_matrix

    m = 12  # odd harmonics 1..11 on the half period
    s = np.pi * np.arange(m) / m
    f = np.sin(3 * s) + 0.5 * np.cos(11 * s) - np.cos(s)
    df = 3 * np.cos(3 * s) - 5.5 * np.sin(11 * s) + np.sin(s)
    np.testing.assert_allclose(antiperiodic_diff_matrix(m) @ f, df, atol=1e-12)


def test_symmetric_grid_resampling_round_trip():
    from magswim.solvers.periodic._spectral import Grid

    ref = np.array([[np.pi, 0.0]])  # the flipped straight state: antisymmetric about it
    coarse, fine, full = Grid(8, True), Grid(16, True), Grid(12, False)

    def orbit(s):
        return ref[:, None, :] + np.stack([0.3 * np.sin(s), 0.1 * np.cos(5 * s)], -1)[None]

    a = orbit(coarse.s)
    np.testing.assert_allclose(coarse.resample(a, ref, fine), orbit(fine.s), atol=1e-14)
    np.testing.assert_allclose(coarse.resample(a, ref, full), orbit(full.s), atol=1e-14)
    c = coarse.coefficients(a, ref)
    assert np.all(c[0, 2::2] == 0)  # even harmonics (1 = mean a_ref is the 0th): none
    assert c[0, 0, 0] == pytest.approx(np.pi)
