"""Spectral tools of the harmonic-balance solver: differentiation, resampling, tail estimate."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from magswim.errors import ParameterError


def fourier_diff_matrix(m: int) -> np.ndarray:
    """Spectral differentiation matrix ``d/ds`` on ``m`` (odd) equispaced nodes of ``[0, 2 pi)``.

    ``D[j, k] = (-1)^(j-k) / (2 sin((j-k) pi/m))`` off the diagonal, 0 on it (Trefethen,
    *Spectral Methods in MATLAB*, ch. 3, odd number of points).
    """
    if m % 2 != 1:
        raise ParameterError("m", m, "an odd number of nodes")
    j = np.arange(m)
    diff = j[:, None] - j[None, :]
    with np.errstate(divide="ignore"):
        d = 0.5 * (-1.0) ** diff / np.sin(diff * np.pi / m)
    d[diff == 0] = 0.0
    return d


def resample(a: np.ndarray, m_new: int) -> np.ndarray:
    """Trigonometric interpolation of node values (P, M, n) onto ``m_new`` (odd) nodes."""
    m_old = a.shape[1]
    c = np.fft.rfft(a, axis=1) / m_old
    k_new = (m_new - 1) // 2
    out = np.zeros((a.shape[0], k_new + 1) + a.shape[2:], dtype=complex)
    k = min(k_new, c.shape[1] - 1)
    out[:, : k + 1] = c[:, : k + 1]
    return np.fft.irfft(out * m_new, n=m_new, axis=1)


def spectral_tail(a: np.ndarray) -> np.ndarray:
    """Size of the two highest harmonics relative to the largest one, per point (P,)."""
    c = np.abs(np.fft.rfft(a, axis=1))[:, 1:]  # (P, K, n)
    top = np.max(c, axis=(1, 2))
    tail = np.max(c[:, -2:], axis=(1, 2))
    with np.errstate(invalid="ignore", divide="ignore"):
        r = np.where(top > 0, tail / np.where(top > 0, top, 1.0), 0.0)
    return r


def antiperiodic_diff_matrix(m: int) -> np.ndarray:
    """Spectral differentiation matrix ``d/ds`` on ``m`` (even) equispaced nodes of ``[0, pi)``
    for half-wave antisymmetric functions (``a(s + pi) = -a(s)``: odd harmonics ``1..m-1``).

    It is the ``2m``-node matrix of :func:`fourier_diff_matrix`'s even-``M`` counterpart
    (``D[j, l] = (-1)^(j-l) cot((j-l) pi/(2m))/2``) folded by the antisymmetry, ``D[j, l] -
    D[j, l+m]``, which simplifies with ``cot x + tan x = 2/sin 2x`` to ``(-1)^(j-l)/sin((j-l)
    pi/m)`` off the diagonal and 0 on it.
    """
    if m % 2 != 0 or m < 2:
        raise ParameterError("m", m, "an even number of nodes (>= 2)")
    j = np.arange(m)
    diff = j[:, None] - j[None, :]
    with np.errstate(divide="ignore"):
        d = (-1.0) ** diff / np.sin(diff * np.pi / m)
    d[diff == 0] = 0.0
    return d


class Grid:
    """Collocation nodes of the harmonic-balance solver for ``K`` harmonics.

    ``symmetric=False``: ``M = 2K + 1`` nodes ``s_j = 2 pi j/M`` over the period, all harmonics
    ``0..K``. ``symmetric=True``: the orbit has the half-wave symmetry of the paper's field
    (``B(s + pi)`` is ``B(s)`` mirrored in ``x``, so ``a(s + pi) - a_ref = -(a(s) - a_ref)`` about
    the straight state ``a_ref``): only the odd harmonics ``1, 3, .., K - 1`` of ``a - a_ref``,
    on ``M = K`` nodes ``s_j = pi j/K`` of the half period (``K`` even; an odd ``K`` is rounded
    up). The symmetric grid has half the unknowns of the full one (an eighth of the LU cost).
    """

    def __init__(self, k: int, symmetric: bool) -> None:
        self.symmetric = bool(symmetric)
        if self.symmetric:
            self.k = k + (k % 2)
            self.m = self.k
            self.s = np.pi * np.arange(self.m) / self.m
            self.diff = antiperiodic_diff_matrix(self.m)
        else:
            self.k = k
            self.m = 2 * k + 1
            self.s = 2 * np.pi * np.arange(self.m) / self.m
            self.diff = fourier_diff_matrix(self.m)
        self.sin_s, self.cos_s = np.sin(self.s), np.cos(self.s)

    def full_nodes(self, a: np.ndarray, a_ref: np.ndarray) -> np.ndarray:
        """Node values over the whole period (P, M_full, n): the symmetric half mirrored."""
        if not self.symmetric:
            return a
        return np.concatenate([a, 2 * a_ref[:, None, :] - a], axis=1)

    def coefficients(self, a: np.ndarray, a_ref: np.ndarray) -> np.ndarray:
        """Complex Fourier coefficients ``c_k``, ``k = 0..K`` (P, K + 1, n), of the orbit with
        nodes ``a`` (P, M, n): ``a(s) = Re sum_k w_k c_k exp(i k s)``, ``w_0 = 1``, ``w_k = 2``."""
        full = self.full_nodes(a, a_ref)
        return np.fft.rfft(full, axis=1)[:, : self.k + 1] / full.shape[1]

    def nodes_from(self, c: np.ndarray, a_ref: np.ndarray) -> np.ndarray:
        """Node values (P, M, n) of the orbit with coefficients ``c`` (P, K', n) (truncated or
        zero-padded to this grid's harmonics; even harmonics dropped on a symmetric grid)."""
        P, kc, n = c.shape
        if self.symmetric:
            mf = 2 * self.m
            cc = np.zeros((P, mf // 2 + 1, n), dtype=complex)
            k = min(kc, self.k)
            cc[:, 1:k:2] = c[:, 1:k:2]
            return a_ref[:, None, :] + np.fft.irfft(cc * mf, n=mf, axis=1)[:, : self.m]
        cc = np.zeros((P, self.k + 1, n), dtype=complex)
        k = min(kc, self.k + 1)
        cc[:, :k] = c[:, :k]
        return np.fft.irfft(cc * self.m, n=self.m, axis=1)

    def resample(self, a: np.ndarray, a_ref: np.ndarray, other: Grid) -> np.ndarray:
        """Node values ``a`` on this grid interpolated onto the grid ``other``."""
        return other.nodes_from(self.coefficients(a, a_ref), a_ref)

    def tail(self, a: np.ndarray, a_ref: np.ndarray) -> np.ndarray:
        """:func:`spectral_tail` of the orbit (the same definition on both grids)."""
        return self.tail_of(self.coefficients(a, a_ref))

    @staticmethod
    def tail_of(coef: np.ndarray) -> np.ndarray:
        """:meth:`tail` from the coefficients (P, K + 1, n) of :meth:`coefficients`."""
        c = np.abs(coef)[:, 1:]
        top = np.max(c, axis=(1, 2))
        tail = np.max(c[:, -2:], axis=(1, 2))
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(top > 0, tail / np.where(top > 0, top, 1.0), 0.0)


@lru_cache(maxsize=64)
def grid_for(k: int, symmetric: bool) -> Grid:
    """The (cached, shared: do not modify) :class:`Grid` of ``k`` harmonics."""
    return Grid(k, symmetric)
