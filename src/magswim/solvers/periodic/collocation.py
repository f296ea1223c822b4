"""Public collocation tools of the harmonic-balance solver, for callers outside the package.

:mod:`magswim.continuation` builds its extended (orbit + parameter) Newton system on the same
discretisation as :func:`~magswim.solvers.periodic.periodic_orbit`: ``M = 2K + 1`` equispaced
phases of the whole period and the exact spectral differentiation matrix of trigonometric
interpolation. These functions expose that discretisation without the private modules.
"""

from __future__ import annotations

import numpy as np

from magswim.solvers.periodic._newton import newton_matrix, operator_for
from magswim.solvers.periodic._spectral import fourier_diff_matrix, grid_for


def phases(k: int) -> np.ndarray:
    """The ``M = 2k + 1`` collocation phases ``s_j = 2 pi j/M`` of the whole period [rad]."""
    return grid_for(int(k), False).s


def diff_matrix(k: int) -> np.ndarray:
    """Spectral differentiation matrix ``d/ds`` (M, M) on :func:`phases` ``(k)``."""
    return fourier_diff_matrix(2 * int(k) + 1)


def collocation_matrix(k: int, omega: float, jac: np.ndarray) -> np.ndarray:
    """The harmonic-balance Newton matrix ``omega I (x) D - [J_j]`` (Mn, Mn) of one orbit.

    ``jac`` (M, n, n) is ``df/da`` at the nodes; the unknowns are ordered component by
    component (index ``c M + j``), as in :func:`nodes_from_coefficients`'s transposed
    flattening ``a.T.ravel()``."""
    jac = np.asarray(jac, dtype=float)
    op = operator_for(int(k), False, jac.shape[-1])
    return newton_matrix(op, np.array([float(omega)]), jac[None])[0]


def nodes_from_coefficients(coefficients: np.ndarray, k: int) -> np.ndarray:
    """Node values (M, n) on :func:`phases` ``(k)`` of an orbit with the complex Fourier
    coefficients (K' + 1, n) of :attr:`PeriodicOrbit.coefficients` (truncated or padded)."""
    c = np.asarray(coefficients)
    return grid_for(int(k), False).nodes_from(c[None], np.zeros((1, c.shape[-1])))[0]


__all__ = ["collocation_matrix", "diff_matrix", "nodes_from_coefficients", "phases"]
