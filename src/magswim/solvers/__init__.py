"""Time integration and periodic steady states (layer 3: depends on model and parameters)."""

from magswim.solvers.integrate import Trajectory, simulate

__all__ = ["Trajectory", "simulate"]
