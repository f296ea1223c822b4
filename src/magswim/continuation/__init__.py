"""Continuation of periodic gaits: branches, their Floquet multipliers, located bifurcations.

:func:`~magswim.continuation.branch.continue_branch` follows the periodic orbits of any forced
shape dynamics in one parameter by pseudo-arclength continuation;
:func:`~magswim.continuation.gaits.gait_branch` does it for the two-link swimmer in ``alpha``,
``beta``, ``eps`` or ``omega``. See ``docs/continuation.md``.
"""

from magswim.continuation.branch import (
    BIFURCATION_TYPES,
    Bifurcation,
    Branch,
    BranchPoint,
    continue_branch,
)
from magswim.continuation.gaits import (
    PARAMETERS,
    gait_branch,
    gait_family,
    gait_measures,
    straight_state_loss,
)

__all__ = [
    "BIFURCATION_TYPES",
    "PARAMETERS",
    "Bifurcation",
    "Branch",
    "BranchPoint",
    "continue_branch",
    "gait_branch",
    "gait_family",
    "gait_measures",
    "straight_state_loss",
]
