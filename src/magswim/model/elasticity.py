"""Elasticity: the joint laws of a chain (a model component).

An :class:`Elasticity` gives the joint torques ``tau_j(phi)`` [N m] at the joint angles (the
torque joint ``j`` exerts on the links distal to it); the kinematics turns them into generalised
forces. :class:`Joints` is one :class:`~magswim.model.joints.JointLaw` per joint, with a fast
path when every joint is a linear spring ``tau = -k phi`` (the paper's).
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from magswim.model.joints import JointLaw


@runtime_checkable
class Elasticity(Protocol):
    """Joint torques of a chain."""

    def torques(self, phi: np.ndarray) -> np.ndarray:
        """Torques ``(..., N-1)`` [N m] at joint angles ``phi`` ``(..., N-1)`` [rad]."""
        ...


class Joints:
    """One joint law per joint; ``linear_stiffness`` (``(..., N-1)`` [N m/rad]) when every law
    is a linear spring (then ``tau = -k phi`` in one array operation)."""

    def __init__(self, laws: tuple[JointLaw, ...], linear_stiffness: np.ndarray | None) -> None:
        self.laws = laws
        self.linear_stiffness = linear_stiffness

    def torques(self, phi: np.ndarray) -> np.ndarray:
        if self.linear_stiffness is not None:
            return -self.linear_stiffness * phi
        return np.stack([j.torque(phi[..., i]) for i, j in enumerate(self.laws)], axis=-1)

    def __repr__(self) -> str:
        return f"Joints({self.laws!r})"


__all__ = ["Elasticity", "Joints"]
