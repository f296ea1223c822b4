"""Floquet multipliers of a periodic orbit: Hill's method, or the monodromy by a Magnus scheme.

The variational equation ``da/dt = J(t) a`` along a ``T``-periodic orbit has solutions
``exp(lambda t) p(t)`` with ``p`` periodic; the multipliers are ``mu = exp(lambda T)`` and the
orbit is stable when ``max |mu| < 1``.

* **Hill's method** (:func:`hill_multipliers`): ``p`` solves ``J p - omega dp/ds = lambda p``,
  so the exponents are the eigenvalues of minus the harmonic-balance Newton matrix ``omega D -
  [J_j]`` itself. Each exponent appears with its copies ``lambda + i k omega`` (``k`` integer:
  the same ``mu``); the truncated matrix resolves the copies whose eigenvectors lie in the low
  harmonics, i.e. those with the smallest imaginary part, so the ``n`` eigenvalues closest to
  the real axis (in the strip ``|Im lambda| <= omega/2``) are taken. On the half-wave symmetric
  grid (odd harmonics) the copies are ``lambda + i (2k + 1) omega`` and the strip is
  ``|Im lambda - omega| <= omega``. No integration: the eigenvalues of a matrix the solver
  already has.
* **Magnus** (:func:`magnus_multipliers`): the monodromy matrix by the 4th-order Magnus
  exponential over one period, exact for frozen coefficients and so stable for stiff problems;
  on the symmetric grid ``J`` has period ``T/2`` and the monodromy is the square of the
  half-period one.
"""

from __future__ import annotations

import math

import numpy as np

from magswim.solvers.periodic._spectral import Grid

#: Parameter points per block of the batched eigenvalue and Magnus computations.
BLOCK = 1024


def _by_modulus(mu: np.ndarray) -> np.ndarray:
    order = np.argsort(-np.abs(mu), axis=-1)
    if mu.ndim == 2:  # fancy indexing: the same as take_along_axis, fewer calls
        return mu[np.arange(mu.shape[0])[:, None], order]
    return np.take_along_axis(mu, order, axis=-1)


def hill_multipliers(big: np.ndarray, omega: np.ndarray, grid: Grid) -> np.ndarray:
    """Floquet multipliers (P, n), by decreasing modulus, from the Newton matrices ``big``
    (P, Mn, Mn) of the orbits on ``grid`` (frequencies ``omega`` (P,)): Hill's method."""
    P, N, _ = big.shape
    n = N // grid.m
    if P > BLOCK:
        return np.concatenate(
            [
                hill_multipliers(big[i : i + BLOCK], omega[i : i + BLOCK], grid)
                for i in range(0, P, BLOCK)
            ]
        )
    with np.errstate(all="ignore"):
        if P == 1 and math.isfinite(float(big.sum())):  # one point: fewer calls
            lam = np.linalg.eigvals(-big).astype(complex)
        else:
            lam = np.full((P, N), np.nan + 0j)
            finite = np.all(np.isfinite(big), axis=(1, 2))
            if np.any(finite):
                lam[finite] = np.linalg.eigvals(-big[finite])
        centre = omega[:, None] if grid.symmetric else 0.0
        dist = np.abs(lam.imag - centre)
        if not np.isfinite(dist).all():
            dist = np.nan_to_num(dist, nan=np.inf)
        pick = np.argsort(dist, axis=-1)[:, :n]
        lam = lam[np.arange(P)[:, None], pick]
        period = 2 * np.pi / omega[:, None]
        # exp(lambda T): the imaginary parts are 2 pi (k + phase), kept exactly by rint
        turns = lam.imag * period / (2 * np.pi)
        phase = 2 * np.pi * (turns - np.rint(turns))
        mu = np.exp(lam.real * period) * np.exp(1j * phase)
    return _by_modulus(mu)


def magnus_multipliers(
    jac_nodes: np.ndarray, omega: np.ndarray, grid: Grid, n_steps: int
) -> np.ndarray:
    """Floquet multipliers (P, n), by decreasing modulus, from the Jacobian ``df/da`` at the
    nodes of ``grid`` (P, M, n, n) of orbits of frequency ``omega`` (P,), by the Magnus scheme
    with ``n_steps`` steps per period."""
    if grid.symmetric:
        # J(s + pi) = J(s): the half-period problem in u = 2 s (nodes u_j = 2 pi j/M, rate
        # d/du = J/(2 omega)); monodromy over T = (monodromy over T/2)^2
        phi = monodromy(jac_nodes, 2 * omega, max(n_steps // 2, 1))
        with np.errstate(invalid="ignore", over="ignore"):
            nu = np.linalg.eigvals(phi)
        return _by_modulus(nu * nu)
    phi = monodromy(jac_nodes, omega, n_steps)
    with np.errstate(invalid="ignore", over="ignore"):
        mu = np.linalg.eigvals(phi)
    return _by_modulus(mu)


def floquet_multipliers(jac_nodes: np.ndarray, omega: np.ndarray, n_steps: int) -> np.ndarray:
    """Floquet multipliers (P, n) by the Magnus scheme from the Jacobian at the ``M`` (odd)
    nodes of the whole period (P, M, n, n)."""
    m = jac_nodes.shape[1]
    return magnus_multipliers(jac_nodes, omega, Grid((m - 1) // 2, False), n_steps)


def monodromy(jac_nodes: np.ndarray, omega: np.ndarray, n_steps: int) -> np.ndarray:
    """Monodromy matrix of ``da/dt = J(t) a`` over one period, (P, n, n).

    ``J`` is known at ``M`` equispaced nodes of the period (P, M, n, n) and trigonometrically
    interpolated (by FFT) to the two Gauss points of each of ``n_steps`` steps; each step is the
    4th-order Magnus exponential ``exp(h/2 (J1 + J2) + sqrt(3) h^2/12 [J2, J1])`` (exact for
    constant J: stable when stiff); the steps are multiplied pairwise (a balanced product tree).
    """
    P, m, n, _ = jac_nodes.shape
    if P > BLOCK:
        return np.concatenate(
            [
                monodromy(jac_nodes[i : i + BLOCK], omega[i : i + BLOCK], n_steps)
                for i in range(0, P, BLOCK)
            ]
        )
    L = max(int(n_steps), m)  # at least as fine as the nodes (no aliasing)
    jh = np.fft.rfft(jac_nodes, axis=1)  # (P, K+1, n, n), unnormalised
    if m % 2 == 0:
        jh[:, -1] = 0.0  # the Nyquist term of an even grid is not a resolved harmonic
    kk = np.arange(jh.shape[1])
    h = 2 * np.pi / L  # in phase s = omega t
    g = 0.5 / math.sqrt(3.0)
    pad = np.zeros((P, L // 2 + 1, n, n), dtype=complex)
    jq = []
    for off in ((0.5 - g) * h, (0.5 + g) * h):  # the two Gauss points of step i: i h + off
        pad[:, : kk.size] = jh * np.exp(1j * kk * off)[:, None, None] * (L / m)
        jq.append(np.fft.irfft(pad, n=L, axis=1) / omega[:, None, None, None])  # d/ds = J/omega
    j1, j2 = jq
    comm = j2 @ j1 - j1 @ j2
    big_omega = 0.5 * h * (j1 + j2) + (math.sqrt(3.0) * h * h / 12.0) * comm
    steps = expm(big_omega)  # (P, L, n, n)
    size = 1 << (L - 1).bit_length()
    if size > L:
        steps = np.concatenate([steps, np.broadcast_to(np.eye(n), (P, size - L, n, n))], axis=1)
    while steps.shape[1] > 1:
        steps = steps[:, 1::2] @ steps[:, 0::2]  # later steps multiply from the left
    return steps[:, 0]


def expm(a: np.ndarray) -> np.ndarray:
    """Matrix exponential of a stack of real matrices (closed form for 2 x 2)."""
    if a.shape[-1] != 2:
        import scipy.linalg

        return scipy.linalg.expm(a)
    tr = 0.5 * (a[..., 0, 0] + a[..., 1, 1])
    dl = a - tr[..., None, None] * np.eye(2)
    d2 = dl[..., 0, 0] ** 2 + dl[..., 0, 1] * dl[..., 1, 0]  # eigenvalues tr +- sqrt(d2)
    d = np.sqrt(np.abs(d2))
    with np.errstate(over="ignore", under="ignore", invalid="ignore", divide="ignore"):
        # d2 >= 0: e^tr (cosh d I + sinh d / d Dl) written without overflowing cosh
        ep, em = np.exp(tr + d), np.exp(tr - d)
        sinhc = np.where(d > 1e-8, 0.5 * (ep - em) / np.where(d > 1e-8, d, 1.0), np.exp(tr))
        coshp = 0.5 * (ep + em)
        # d2 < 0: e^tr (cos d I + sin d / d Dl)
        et = np.exp(tr)
        sinc = np.where(d > 1e-8, np.sin(d) / np.where(d > 1e-8, d, 1.0), 1.0) * et
        cosp = np.cos(d) * et
    pos = d2 >= 0
    c0 = np.where(pos, coshp, cosp)
    c1 = np.where(pos, sinhc, sinc)
    return c0[..., None, None] * np.eye(2) + c1[..., None, None] * dl
