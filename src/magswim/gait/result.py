"""The gait metrics of a periodic swimming stroke: displacement per cycle ``X`` and speed ``V``."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from magswim.errors import SolverStatus


@dataclass
class GaitResult:
    """Net motion per cycle of the periodic steady state.

    Attributes
    ----------
    X
        Net displacement per cycle along ``x`` (the constant field direction of the paper) [m];
        ``batch_shape`` array for a batched model, else a float.
    V
        Mean speed ``V = omega X/(2 pi) = X/T`` [m/s].
    displacement
        Net displacement vector per cycle ``(dx, dy)`` [m], shape ``batch_shape + (2,)``.
    rotation
        Net rotation of link 1 per cycle [rad] (0 for a periodic gait).
    period
        Period ``T`` of the field [s].
    method
        ``"march"`` (time-marching from the initial state) or ``"periodic"`` (periodic orbit).
    status
        :class:`~magswim.errors.SolverStatus`.
    message
        Readable outcome.
    periods
        Number of periods integrated (time-marching).
    nfev
        Right-hand side evaluations.
    history
        Displacement per cycle of each integrated period [m] (time-marching), shape
        ``(periods,) + batch_shape``.
    extra
        Method-specific information (e.g. Floquet multipliers, number of harmonics).
    """

    X: np.ndarray | float
    V: np.ndarray | float
    displacement: np.ndarray
    rotation: np.ndarray | float
    period: float
    method: str
    status: SolverStatus = SolverStatus.SUCCESS
    message: str = ""
    periods: int = 0
    nfev: int = 0
    history: np.ndarray | None = field(default=None, repr=False)
    extra: dict = field(default_factory=dict, repr=False)

    @property
    def success(self) -> bool:
        return self.status.ok
