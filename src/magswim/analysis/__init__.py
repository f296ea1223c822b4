"""Analysis: perturbation theory (``symbolic``, ``theory``, ``next_order``), optimal designs
(``designs``) and parameter sweeps. ``symbolic`` and ``next_order`` import SymPy and are not
imported here; use ``from magswim.analysis import symbolic``."""

# perturbation theory and optimal designs (issue 3)
from magswim.analysis.designs import (
    OptimalDesign,
    displacement_bound_case_I,
    optimal_design,
    table_one_row,
)
from magswim.analysis.theory import (
    V_max_norm,
    V_norm,
    X_max_norm,
    X_norm,
    eigenvalues,
    is_stable,
    omega_v,
    omega_x,
)

__all__ = [
    "OptimalDesign",
    "V_max_norm",
    "V_norm",
    "X_max_norm",
    "X_norm",
    "displacement_bound_case_I",
    "eigenvalues",
    "is_stable",
    "omega_v",
    "omega_x",
    "optimal_design",
    "table_one_row",
]
