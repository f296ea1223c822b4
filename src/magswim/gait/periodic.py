"""Gait measurement from the periodic orbit itself (harmonic balance), without a transient."""

from __future__ import annotations

import numpy as np

from magswim.errors import SolverStatus
from magswim.gait.result import GaitResult, paper_scales
from magswim.model.chain import ChainModel
from magswim.solvers.periodic import PeriodicOrbit, periodic_orbit, raise_for_status


def periodic_gait(
    model: ChainModel,
    *,
    raise_on_failure: bool | None = None,
    guess: PeriodicOrbit | None = None,
    **options: object,
) -> GaitResult:
    """Displacement per cycle ``X`` and speed ``V = X/T`` from the periodic steady state.

    Solves for the ``T``-periodic orbit of the shape dynamics directly
    (:func:`magswim.solvers.periodic.periodic_orbit`: Fourier collocation and Newton, adaptive in
    the number of harmonics, on the half period where the paper's field makes the orbit half-wave
    symmetric) and integrates ``xdot`` over it, spectrally exactly; the Floquet multipliers come
    from Hill's method (``floquet="magnus"`` integrates the monodromy matrix instead).

    Parameters
    ----------
    model
        One swimmer (any N) or a batched :meth:`ChainModel.dimensionless` model.
    raise_on_failure
        Raise :class:`~magswim.errors.NumericalError` when a point fails (default: for an
        unbatched model). Otherwise failed points have ``X = V = NaN`` and their status in
        ``extra["point_status"]``; ``status`` is the first failure's.
    guess
        Warm start: the ``extra["orbit"]`` of a neighbouring solve.
    **options
        Passed to :func:`~magswim.solvers.periodic.periodic_orbit` (``n_harmonics``,
        ``tail_tol``, ...).

    Returns
    -------
    GaitResult
        ``method = "periodic"``; ``extra`` holds ``n_harmonics``, ``floquet_multipliers``
        (complex), ``spectral_tail``, ``point_status`` and the :class:`PeriodicOrbit`.

    Examples
    --------
    >>> import numpy as np
    >>> from magswim import ChainModel, periodic_gait
    >>> model = ChainModel.dimensionless(alpha=5.0, beta=0.0, eps=0.4, omega=np.sqrt(5))
    >>> gait = periodic_gait(model)
    >>> round(gait.X / 0.4**2, 6), round(gait.V / 0.4**2, 6)
    (0.134124, 0.047732)
    """
    orbit = periodic_orbit(model, guess=guess, **options)  # type: ignore[arg-type]
    if raise_on_failure is None:
        raise_on_failure = not model.batch_shape
    if raise_on_failure:
        raise_for_status(orbit)
    flat = np.asarray(orbit.status, dtype=object).ravel()
    failures = [s for s in flat if not s.ok]
    status = failures[0] if failures else SolverStatus.SUCCESS
    X, Y = orbit.X, orbit.Y
    disp = np.stack([np.asarray(X), np.asarray(Y)], axis=-1)
    period = orbit.period
    scalar = not model.batch_shape
    mult = orbit.floquet_multipliers
    nh = orbit.n_harmonics
    if scalar:
        message = (
            f"periodic orbit with {int(nh)} harmonics, max |Floquet multiplier| = "
            f"{float(np.max(np.abs(mult))):.3g}"
        )
    else:
        message = orbit.summary()
    return GaitResult(
        X=float(X) if scalar else X,
        V=float(orbit.V) if scalar else orbit.V,
        displacement=disp,
        rotation=0.0 if scalar else np.zeros(model.batch_shape),
        period=float(period) if scalar else period,
        method="periodic",
        status=status,
        message=message,
        periods=0,
        nfev=orbit.nfev,
        extra={
            "n_harmonics": int(nh) if scalar else nh,
            "floquet_multipliers": mult.tolist() if scalar else mult,
            "spectral_tail": orbit.spectral_tail,
            "point_status": orbit.status,
            "orbit": orbit,
        },
        scales=paper_scales(model),
    )
