"""magswim: dynamics, analysis and design of magnetically actuated planar microswimmers.

The reference model is Gutman & Or, "Simple model of a planar undulating magnetic microswimmer":
two slender magnetized links joined by a torsion spring, driven by ``B(t) = b_x (1, eps sin(omega
t))`` in Stokes flow with resistive-force-theory drag. Layers, lowest first:

``parameters`` -> ``model`` -> ``solvers`` -> ``gait`` -> ``analysis`` -> ``presentation``.
"""

from magswim.errors import (
    MagswimError,
    NumericalError,
    ParameterError,
    SolverStatus,
    TransientNotSettledError,
)
from magswim.gait import GAIT_METHODS, GaitResult, march_gait, measure_gait, periodic_gait
from magswim.model import CallableJoint, ChainModel, JointLaw, LinearSpring
from magswim.parameters import (
    CustomField,
    DimensionlessGroups,
    OscillatingField,
    Swimmer,
    dimensionless_groups,
    drag_coefficient,
)
from magswim.solvers import Trajectory, simulate

__version__ = "0.1.0"

__all__ = [
    "GAIT_METHODS",
    "CallableJoint",
    "ChainModel",
    "CustomField",
    "DimensionlessGroups",
    "GaitResult",
    "JointLaw",
    "LinearSpring",
    "MagswimError",
    "NumericalError",
    "OscillatingField",
    "ParameterError",
    "SolverStatus",
    "Swimmer",
    "TransientNotSettledError",
    "Trajectory",
    "dimensionless_groups",
    "drag_coefficient",
    "march_gait",
    "measure_gait",
    "periodic_gait",
    "simulate",
]
