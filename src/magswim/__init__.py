"""magswim: dynamics, analysis and design of magnetically actuated planar microswimmers.

The reference model is Gutman & Or, "Simple model of a planar undulating magnetic microswimmer":
two slender magnetized links joined by a torsion spring, driven by ``B(t) = b_x (1, eps sin(omega
t))`` in Stokes flow with resistive-force-theory drag. Layers, lowest first (see
``docs/CONTRIBUTING.md``):

``parameters`` -> ``model`` -> ``solvers`` -> ``gait`` -> ``theory`` -> ``design`` -> ``sweeps``
-> ``plotting`` -> ``paper`` -> ``cli``.

Everything a user calls is re-exported here, each name imported on first use (``import
magswim`` alone imports no NumPy: the command line installs its signal handlers first).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from magswim import theory
    from magswim.design import (
        DisplacementBound,
        Optimum,
        design_point,
        displacement_bound_case_I,
        exact_optimum,
        leading_order_optimum,
    )
    from magswim.design.waveform import WaveformOptimum, optimal_waveform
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
    from magswim.solvers.periodic.sensitivity import Sensitivity, orbit_sensitivity
    from magswim.sweeps import open_sweep, sweep

__version__ = "0.1.0"

#: Every public name, imported from its module on first use: ``import magswim`` (which every
#: ``magswim.x.y`` import and the command line run first) imports nothing heavy, the sweeps
#: (xarray, Dask) and the designs (scipy.optimize) only when used.
_LAZY = {
    "theory": "magswim",
    **dict.fromkeys(
        (
            "MagswimError",
            "NumericalError",
            "ParameterError",
            "SolverStatus",
            "TransientNotSettledError",
        ),
        "magswim.errors",
    ),
    **dict.fromkeys(
        ("GAIT_METHODS", "GaitResult", "march_gait", "measure_gait", "periodic_gait"),
        "magswim.gait",
    ),
    **dict.fromkeys(
        ("CallableJoint", "ChainModel", "JointLaw", "LinearSpring", "PreloadedSpring"),
        "magswim.model",
    ),
    **dict.fromkeys(
        (
            "CustomField",
            "DimensionlessGroups",
            "FourierField",
            "OscillatingField",
            "Swimmer",
            "dimensionless_groups",
            "drag_coefficient",
            "units",
        ),
        "magswim.parameters",
    ),
    **dict.fromkeys(
        ("PeriodicOrbit", "Trajectory", "periodic_orbit", "simulate"), "magswim.solvers"
    ),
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
    """The names of :data:`_LAZY`, imported from their module when first used (and then kept
    in the package's namespace)."""
    if name in _LAZY:
        import importlib

        if _LAZY[name] == "magswim":  # a sub-package
            value = importlib.import_module(f"magswim.{name}")
        else:
            value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'magswim' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))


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
