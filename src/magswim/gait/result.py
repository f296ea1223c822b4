"""The gait metrics of a periodic swimming stroke: displacement per cycle ``X`` and speed ``V``."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from magswim.errors import SolverStatus
from magswim.parameters import units
from magswim.parameters.field import OscillatingField


class PaperScales(NamedTuple):
    """The paper's normalisation of a gait: ``X/(eps^2 l)``, ``V t_m/(eps^2 l)``."""

    length: float  # l [model length]
    t_m: float  # [model time]
    eps: float | np.ndarray


@dataclass
class GaitResult:
    """Net motion per cycle of the periodic steady state.

    Attributes
    ----------
    X
        Net displacement per cycle along ``x`` (the constant field direction of the paper), in
        the model's length unit: metres for a :class:`~magswim.Swimmer` (whose values, given as
        numbers, Quantities or unit strings, are all held in SI), the link length ``l`` for
        :meth:`~magswim.ChainModel.dimensionless`; ``batch_shape`` array for a batched model,
        else a float. :attr:`X_norm` is the same in the paper's ``eps^2 l`` whatever the units.
    V
        Mean speed ``V = omega X/(2 pi) = X/T`` [m/s, or l/t_m]; :attr:`V_norm` in
        ``eps^2 l/t_m``.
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
    scales: PaperScales | None = field(default=None, repr=False)

    @property
    def success(self) -> bool:
        return self.status.ok

    @property
    def X_norm(self) -> np.ndarray | float | None:  # noqa: N802
        """``X/(eps^2 l)`` (paper, Fig. 2(a)); ``None`` where the model is not the paper's
        two-link swimmer in its field, or ``eps = 0``."""
        if self.scales is None:
            return None
        l, _, eps = self.scales
        with np.errstate(all="ignore"):
            out = np.where(np.asarray(eps) > 0, self.X / (np.asarray(eps) ** 2 * l), np.nan)
        return float(out) if np.ndim(out) == 0 else out

    @property
    def V_norm(self) -> np.ndarray | float | None:  # noqa: N802
        """``V/(eps^2 l/t_m)`` (paper, Fig. 2(b)); ``None`` as for :attr:`X_norm`."""
        if self.scales is None:
            return None
        l, t_m, eps = self.scales
        with np.errstate(all="ignore"):
            out = np.where(np.asarray(eps) > 0, self.V * t_m / (np.asarray(eps) ** 2 * l), np.nan)
        return float(out) if np.ndim(out) == 0 else out


def paper_scales(model) -> PaperScales | None:  # noqa: ANN001 - a ChainModel
    """:class:`PaperScales` of a model of the paper's swimmer (two equal links, ``h2 > 0``, the
    paper's field), for :attr:`GaitResult.X_norm`; ``None`` for any other model. The length and
    ``t_m`` are :func:`magswim.parameters.units.reference_scales` (the paper's for this swimmer);
    a batched dimensionless model is in its own units ``l = t_m = 1``."""
    if model.batch_shape:
        return PaperScales(1.0, 1.0, model.dimensionless_parameters["eps"])
    sw, f = model.swimmer, model.field
    if not (
        sw is not None
        and sw.is_two_link
        and isinstance(f, OscillatingField)
        and f.phase == 0.0
        and f.rotation == 0.0
        and sw.magnetizations[1] > 0
    ):
        return None
    s = units.reference_scales(sw, f.b_x)
    return PaperScales(s.length, s.t_m, f.eps)
