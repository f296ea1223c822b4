"""Kinematics: how the generalised coordinates move the links (a model component).

A :class:`Kinematics` maps the coordinates ``q`` of a chain of ``N`` links to the links' frames
and velocities: the link-centre velocities ``u_i = J_i(q) qdot`` and angular velocities ``w =
G qdot``, and the generalised forces of the joint torques. A drag model and the magnetics use it
to build ``R(q)`` and ``F(q, t)``; the equations of motion ``R(q) qdot = F(q, t)`` are
assembled by :class:`~magswim.model.chain.ChainModel`.

:class:`PlanarChain` is the planar chain of :mod:`magswim.model.equations` (``q = (x, y, theta,
phi_1, ..., phi_{N-1})``, the chain extending from link 1 along ``+t_1``). A spatial chain would
be another implementation.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from magswim.model import equations as eq


@runtime_checkable
class Kinematics(Protocol):
    """The coordinates of a chain and how they move its links."""

    def n_coordinates(self, n_links: int) -> int:
        """Number of generalised coordinates of ``n_links`` links."""
        ...

    def frames(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Unit tangents and normals of the links, each ``(..., N, d)``."""
        ...

    def velocity_jacobians(self, q: np.ndarray, lengths: np.ndarray) -> np.ndarray:
        """``J`` ``(..., N, d, n_coords)`` with link-centre velocities ``u_i = J_i qdot``."""
        ...

    def angle_map(self, n_links: int) -> np.ndarray:
        """Constant ``G`` ``(N, n_coords)`` with link angular velocities ``w = G qdot``."""
        ...

    def joint_angles(self, q: np.ndarray) -> np.ndarray:
        """Joint angles ``(..., N-1)`` [rad]."""
        ...

    def joint_forces(self, torques: np.ndarray, batch: tuple[int, ...]) -> np.ndarray:
        """Generalised forces ``(*batch, n_coords)`` of joint torques ``(..., N-1)`` [N m]."""
        ...


class PlanarChain:
    """The planar chain of :mod:`magswim.model.equations` (paper, eqs. 1-3)."""

    def n_coordinates(self, n_links: int) -> int:
        return eq.n_coordinates(n_links)

    def frames(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return eq.frames(q)

    def velocity_jacobians(self, q: np.ndarray, lengths: np.ndarray) -> np.ndarray:
        return eq.velocity_jacobians(q, lengths)

    def angle_map(self, n_links: int) -> np.ndarray:
        return eq.angle_map(n_links)

    def joint_angles(self, q: np.ndarray) -> np.ndarray:
        return np.asarray(q, dtype=float)[..., 3:]

    def joint_forces(self, torques: np.ndarray, batch: tuple[int, ...]) -> np.ndarray:
        """``(0, 0, 0, tau_1, ..., tau_{N-1})``: joint ``j``'s torque acts on ``phi_j``."""
        n_joints = np.shape(torques)[-1]
        return np.concatenate(
            [np.zeros(batch + (3,)), np.broadcast_to(torques, batch + (n_joints,))], axis=-1
        )

    def __repr__(self) -> str:
        return "PlanarChain()"


__all__ = ["Kinematics", "PlanarChain"]
