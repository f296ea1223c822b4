"""magswim: dynamics, analysis and design of magnetically actuated planar microswimmers.

The reference model is Gutman & Or, "Simple model of a planar undulating magnetic microswimmer":
two slender magnetized links joined by a torsion spring, driven by ``B(t) = b_x (1, eps sin(omega
t))`` in Stokes flow with resistive-force-theory drag. Layers, lowest first (see
``docs/CONTRIBUTING.md``):

``parameters`` -> ``model`` -> ``solvers`` -> ``gait`` -> ``theory`` -> ``design`` -> ``sweeps``
-> ``plotting`` -> ``paper`` -> ``cli``.

Everything a user calls is re-exported here. ``sweep`` (xarray, Dask) and the designs
(scipy.optimize) are imported on first use.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from magswim import theory
from magswim.errors import (
    MagswimError,
    NumericalError,
    ParameterError,
    SolverStatus,
    TransientNotSettledError,
)
from magswim.gait import GAIT_METHODS, GaitResult, march_gait, measure_gait, periodic_gait
from magswim.model import CallableJoint, ChainModel, JointLaw, LinearSpring, PreloadedSpring
from magswim.parameters import (
    CustomField,
    DimensionlessGroups,
    FourierField,
    OscillatingField,
    Swimmer,
    dimensionless_groups,
    drag_coefficient,
    units,
)
from magswim.solvers import PeriodicOrbit, Trajectory, periodic_orbit, simulate

if TYPE_CHECKING:
    from magswim.design import (
        DisplacementBound,
        Optimum,
        design_point,
        displacement_bound_case_I,
        exact_optimum,
        leading_order_optimum,
    )
    from magswim.design.waveform import WaveformOptimum, optimal_waveform
    from magswim.solvers.periodic.sensitivity import Sensitivity, orbit_sensitivity
    from magswim.sweeps import open_sweep, sweep

__version__ = "0.1.0"

#: Names imported on first use: the sweeps need xarray and Dask, the designs scipy.optimize
#: (``import magswim`` and the command line stay fast).
_LAZY = {
    "sweep": "magswim.sweeps",
    "open_sweep": "magswim.sweeps",
    **dict.fromkeys(
        (
            "DisplacementBound",
            "Optimum",
            "design_point",
            "displacement_bound_case_I",
            "exact_optimum",
            "leading_order_optimum",
        ),
        "magswim.design",
    ),
    **dict.fromkeys(("WaveformOptimum", "optimal_waveform"), "magswim.design.waveform"),
    **dict.fromkeys(("Sensitivity", "orbit_sensitivity"), "magswim.solvers.periodic.sensitivity"),
}


def __getattr__(name: str) -> object:
    """The names of :data:`_LAZY`, imported from their module when first used."""
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'magswim' has no attribute {name!r}")


__all__ = [
    "GAIT_METHODS",
    "CallableJoint",
    "ChainModel",
    "CustomField",
    "FourierField",
    "DimensionlessGroups",
    "DisplacementBound",
    "GaitResult",
    "JointLaw",
    "LinearSpring",
    "MagswimError",
    "NumericalError",
    "OscillatingField",
    "Optimum",
    "ParameterError",
    "PeriodicOrbit",
    "PreloadedSpring",
    "Sensitivity",
    "SolverStatus",
    "Swimmer",
    "TransientNotSettledError",
    "Trajectory",
    "WaveformOptimum",
    "design_point",
    "dimensionless_groups",
    "displacement_bound_case_I",
    "drag_coefficient",
    "exact_optimum",
    "leading_order_optimum",
    "march_gait",
    "measure_gait",
    "optimal_waveform",
    "orbit_sensitivity",
    "open_sweep",
    "periodic_gait",
    "periodic_orbit",
    "simulate",
    "sweep",
    "theory",
    "units",
]
