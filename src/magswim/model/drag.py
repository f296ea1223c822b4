"""The drag model: the hydrodynamic resistance of a body (a model component).

A :class:`DragModel` maps the body's velocities to the drag forces through the resistance
matrix ``R(q)`` of the generalised coordinates: the generalised drag force is ``-R(q) qdot``,
so the equations of motion (no inertia) are ``R(q) qdot = F(q, t)``, ``F`` the magnetic and
joint forces (:class:`~magswim.model.chain.ChainModel` assembles them). ``R`` must be symmetric
positive definite (dissipation).

Implementations are modules of their own: local resistive-force theory (the paper's eq. 1) is
:class:`magswim.model.rft.LocalRFT`. A new drag model is a new module implementing
:class:`DragModel`, passed as ``ChainModel(swimmer, field, drag=...)``: the solvers work on
the assembled equations and need no edit (``docs/CONTRIBUTING.md`` has a worked example).
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from magswim.model.body import Body
from magswim.model.kinematics import Kinematics


@runtime_checkable
class DragModel(Protocol):
    """Resistance ``R(q)`` of a body moving with the kinematics ``kinematics``."""

    def resistance(self, q: np.ndarray, body: Body, kinematics: Kinematics) -> np.ndarray:
        """``R(q)`` ``(..., n_coords, n_coords)`` at states ``q`` ``(..., n_coords)``, in
        units of force per generalised velocity (N s/m for the positions, N m s for the
        angles)."""
        ...


__all__ = ["DragModel"]
