"""The result of the periodic solver: :class:`PeriodicOrbit`, and :func:`raise_for_status`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from magswim.errors import NumericalError, SolverStatus, codes_of, ok


@dataclass
class PeriodicOrbit:
    """Periodic steady state(s) of the swimmer, one per parameter point.

    Arrays have the model's ``batch_shape`` as leading shape (``()`` for one point).

    Attributes
    ----------
    X, Y
        Net displacement per cycle along ``x`` and ``y`` [length]; NaN where ``status`` is not
        success (the status says why).
    V
        Mean speed ``X/T = omega X/(2 pi)`` [length/time].
    period
        Field period ``T`` [time].
    coefficients
        Complex Fourier coefficients of the shape orbit, shape ``batch + (K_max + 1, n)``: the
        orbit is ``a(t) = Re sum_k w_k c_k exp(i k omega t)`` with ``w_0 = 1``, ``w_k = 2``.
    n_harmonics
        Number of harmonics ``K`` used per point (adaptive).
    spectral_tail
        Relative size of the two highest harmonics (the truncation error estimate).
    floquet_multipliers
        Eigenvalues of the orbit's monodromy matrix, ``batch + (n,)``, by decreasing modulus.
    status
        :class:`SolverStatus` per point (object array; a scalar for one point).
    iterations
        Newton iterations at the final number of harmonics.
    residual
        Max collocation residual at the solution [rad/time].
    nfev
        Number of right-hand side evaluations (per node, per point).
    X_error
        Error estimate of ``X`` [length]: rounding of the mean, and where the drift is a small
        difference the change of ``X`` on a second set of nodes (``None`` if not computed).
    floquet
        How ``floquet_multipliers`` were computed: ``"hill"`` (eigenvalues of the
        harmonic-balance Newton matrix) or ``"magnus"`` (Magnus integration of the monodromy).
    symmetric
        The orbits were solved with the half-wave symmetry of the paper's field (odd harmonics;
        the even ones in ``coefficients`` are exactly zero, ``Y = 0``).
    """

    X: np.ndarray
    Y: np.ndarray
    V: np.ndarray
    period: np.ndarray
    coefficients: np.ndarray
    n_harmonics: np.ndarray
    spectral_tail: np.ndarray
    floquet_multipliers: np.ndarray
    status: np.ndarray
    iterations: np.ndarray
    residual: np.ndarray
    nfev: int = 0
    X_error: np.ndarray | None = None
    floquet: str = "hill"
    symmetric: bool = False

    @property
    def status_codes(self) -> np.ndarray:
        """Statuses as their stable integer values (:class:`~magswim.errors.SolverStatus`)."""
        return codes_of(np.asarray(self.status, dtype=object))

    @property
    def success(self) -> np.ndarray:
        """Boolean array: the point converged to a stable orbit."""
        return ok(np.asarray(self.status, dtype=object))

    @property
    def all_ok(self) -> bool:
        return all(s.ok for s in np.asarray(self.status, dtype=object).ravel())

    def summary(self) -> str:
        """One readable line: counts of each status, with their messages."""
        flat = np.asarray(self.status, dtype=object).ravel()
        parts = []
        for st in SolverStatus:
            n = int(sum(1 for s in flat if s is st))
            if n:
                parts.append(f"{n} {st.label} ({st.message})" if not st.ok else f"{n} converged")
        return "; ".join(parts)

    def shape_at(self, t: np.ndarray | float) -> np.ndarray:
        """Shape coordinates ``(theta, phi...)`` [rad] of the orbit at times ``t`` (of one
        unbatched orbit, or broadcasting against the batch): ``batch + np.shape(t) + (n,)``."""
        t = np.asarray(t, dtype=float)
        c = np.asarray(self.coefficients)
        bshape = c.shape[:-2]
        omega = (2 * np.pi / np.asarray(self.period, dtype=float)).reshape(bshape + (1,) * t.ndim)
        k = np.arange(c.shape[-2])
        w = np.where(k == 0, 1.0, 2.0)
        powers = np.exp(1j * (omega * t)[..., None] * k)  # batch + t + (K+1,)
        cw = (c * w[:, None]).reshape(bshape + (1,) * t.ndim + c.shape[-2:])
        return np.real(np.sum(powers[..., None] * cw, axis=-2))


def raise_for_status(orbit: PeriodicOrbit) -> None:
    """Raise :class:`NumericalError` when any point of ``orbit`` failed (message says why)."""
    if orbit.all_ok:
        return
    flat = np.asarray(orbit.status, dtype=object).ravel()
    first = next(s for s in flat if not s.ok)
    raise NumericalError(f"periodic solver: {orbit.summary()}", first)
