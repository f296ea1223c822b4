"""The shape-dynamics contract: what the periodic solver, the adjoint and Floquet see of a model.

The velocities of eq. (3) do not depend on the position ``(x, y)``: the *shape* coordinates
``a = (theta, phi_1, ..., phi_{N-1})`` obey a closed, periodically forced ODE ``da/dt = f(s, a)``
(phase ``s = omega t``) and ``(xdot, ydot)`` are slaved to it. An evaluator of that ODE for ``P``
parameter points at once implements :class:`ShapeDynamics`; every solver that works on the shape
ODE (:mod:`magswim.solvers.periodic`: harmonic balance, Newton, continuation in ``eps``,
Floquet multipliers, adjoint sensitivities) uses this protocol and nothing else of the model.

Rules for implementers (each evaluator of :mod:`magswim.model` follows them):

1. Arrays are batched over points first: phases ``s`` (P, M), states ``a`` (P, M, n), rates
   (P, M, n), Jacobians (P, M, n, n), lab velocities (P, M). ``P = size``; ``n`` shape
   coordinates.
2. :meth:`ShapeDynamics.rates` returns a :class:`Rates`; what was not asked for is ``None``.
   ``field=(bx, by)`` evaluates in a given field (P, M) instead of the model's at ``s``: the
   rates are affine in the field (the adjoint and the linear-response guess use this).
3. Capabilities are attributes, not types: ``gain_form`` (the lab velocity is ``G(a) . adot``
   with :meth:`ShapeDynamics.lab_velocity_gain` in closed form, so ``X`` is a line integral),
   ``complex_step`` (evaluations accept complex states), ``paper_field`` (the field is
   ``b_x (1, eps sin s)`` per point: half-wave symmetric orbits), ``eps`` (per-point amplitudes
   that :meth:`ShapeDynamics.with_eps` rescales, or ``None``: no continuation in ``eps``) and
   ``parameter_names`` (per-point parameters that :meth:`ShapeDynamics.with_parameter` sets,
   and on which the rates depend affinely).
4. :meth:`ShapeDynamics.subset` keeps the points ``idx`` (an evaluator of one model may return
   itself for ``idx = [0]``).
"""

from __future__ import annotations

from typing import NamedTuple, Protocol, runtime_checkable

import numpy as np


class Rates(NamedTuple):
    """What :meth:`ShapeDynamics.rates` returns (``None`` where not asked for).

    Attributes
    ----------
    rates
        Shape rates ``da/dt`` (P, M, n) [rad per unit time].
    jacobian
        ``d(da/dt)/da`` (P, M, n, n), with ``jacobian=True``.
    xdot, ydot
        Lab velocities of link 1's centre (P, M), with ``velocities=True``.
    gain_x, gain_y
        With ``gains=True``: ``xdot = sum_c gain_x[c] adot_c`` (and ``ydot`` with ``gain_y``),
        one (P, M) array per shape coordinate ``c``; ``gains="x"`` gives ``gain_x`` alone (what
        the drift along ``x`` needs).
    """

    rates: np.ndarray
    jacobian: np.ndarray | None = None
    xdot: np.ndarray | None = None
    ydot: np.ndarray | None = None
    gain_x: tuple[np.ndarray, ...] | None = None
    gain_y: tuple[np.ndarray, ...] | None = None


@runtime_checkable
class ShapeDynamics(Protocol):
    """A batched evaluator of the shape ODE ``da/dt = f(s, a)`` (module docstring: the rules)."""

    #: number of shape coordinates ``n``
    n: int
    #: number of parameter points ``P``
    size: int
    #: angular frequency per point (P,) [1/unit time]: ``s = omega t``
    omega: np.ndarray
    #: per-point field amplitudes (P,) that :meth:`with_eps` replaces, or ``None``
    eps: np.ndarray | None
    #: per-point reference field (P,) of ``b_x (1, eps sin s)`` (``None`` unless ``eps`` is given)
    b_x: np.ndarray | None
    #: the lab velocity has a closed-form gain (:meth:`lab_velocity_gain`)
    gain_form: bool
    #: evaluations accept complex states (complex-step derivatives)
    complex_step: bool
    #: the field is ``b_x (1, eps sin s)`` at every point
    paper_field: bool
    #: per-point parameters :meth:`with_parameter` sets (the rates are affine in each)
    parameter_names: tuple[str, ...]

    def rates(
        self,
        s: np.ndarray | None,
        a: np.ndarray,
        *,
        jacobian: bool = False,
        velocities: bool = True,
        gains: bool | str = False,
        field: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> Rates:
        """Shape rates at phases ``s`` (P, M) and states ``a`` (P, M, n) (``s`` may be ``None``
        with ``field``), with the Jacobian, lab velocities and gains on request."""
        ...

    def subset(self, idx: np.ndarray) -> ShapeDynamics:
        """The points ``idx`` alone."""
        ...

    def with_eps(self, eps: np.ndarray) -> ShapeDynamics:
        """The same points with field amplitudes ``eps`` (P,) (only where ``eps`` is not
        ``None``)."""
        ...

    def with_parameter(self, name: str, value: np.ndarray) -> ShapeDynamics:
        """The same points with the parameter ``name`` (of ``parameter_names``) set to
        ``value`` (P,)."""
        ...

    def mean_field(self) -> tuple[np.ndarray, np.ndarray] | None:
        """Mean field ``(b_x, b_y)`` per point (P,), or ``None`` when the field has no
        constant mean to linearise about."""
        ...

    def straight_state(self) -> tuple[np.ndarray, np.ndarray] | None:
        """Closed form at the straight state ``a = 0`` in the paper's field: the Jacobian
        (P, n, n) in the mean field and the rates (P, n) in the unit field ``(0, 1)``; ``None``
        for an evaluator without one."""
        ...

    def lab_velocity_gain(self, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``G_x, G_y`` (P, M, n) with ``xdot = G_x(a) . adot`` (``gain_form`` evaluators)."""
        ...

    def length_scale(self) -> np.ndarray:
        """``eps^2 l`` per point (P,): the natural size of the displacement per cycle."""
        ...


__all__ = ["Rates", "ShapeDynamics"]
