"""Periodic steady state of the forced shape dynamics by harmonic balance (no transient).

:func:`periodic_orbit` (the driver, :mod:`~magswim.solvers.periodic.orbit`) returns a
:class:`PeriodicOrbit` (:mod:`~magswim.solvers.periodic.result`). The private modules hold the
spectral tools (``_spectral``), the batched Newton iteration and continuation (``_newton``) and
the Floquet multipliers (``_floquet``).
"""

from magswim.solvers.periodic.orbit import FLOQUET_METHODS, HARMONIC_LEVELS, periodic_orbit
from magswim.solvers.periodic.result import PeriodicOrbit, raise_for_status

__all__ = [
    "FLOQUET_METHODS",
    "HARMONIC_LEVELS",
    "PeriodicOrbit",
    "periodic_orbit",
    "raise_for_status",
]
