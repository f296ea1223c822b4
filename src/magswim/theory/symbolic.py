"""Perturbation theory of the two-link swimmer, derived by computer algebra (paper, eqs. 4-10).

This module builds the resistive-force-theory equations of motion (paper, eqs. 1-3) with SymPy
**on its own** (it does not call the numeric core of :mod:`magswim.model.equations`) and expands
them for a small field oscillation ``B = b_x (1, eps sin(omega t))``.

Construction (:func:`rft_equations`). Coordinates ``q = (x, y, theta, phi)``; link 1 (the rear
link) has centre ``r_1 = (x, y)`` and tangent ``t_1 = (cos theta, sin theta)``; the chain extends
along ``+t_1``, so link 2's centre is ``r_2 = r_1 + (l/2) t_1 + (l/2) t_2`` with ``t_2`` at angle
``theta + phi``. With ``u_i = J_i qdot`` (``J_i = d r_i/d q``) and link angular velocities
``w = G qdot``, the virtual-work (generalised force) balance of eq. (1) is

    R(q) qdot = F(q, B),   R = sum_i l J_i^T (c_t t_i t_i^T + c_n n_i n_i^T) J_i
                                 + (c_n l^3/12) G^T G,
    F = G^T (tau_1, tau_2) + (0, 0, 0, -k phi),   tau_i = h_i z.(t_i x B).

Expansion (:func:`expanded_vector_field`). Put ``theta = eps Theta``, ``phi = eps Phi`` and
``B = (1, eps S)`` (``S = sin(omega t)``), Taylor-expand the entries of ``R`` and ``F`` in the
bookkeeping parameter ``eps`` and solve ``R qdot = F`` order by order:
``R_0 f_n = F_n - sum_{k=1}^{n-1} R_k f_{n-k}``. The unknown velocities enter linearly, so this
needs only the inverse of the constant matrix ``R_0`` and is much faster than solving the trig
system. ``f_n(Theta, Phi, S)`` is the homogeneous degree-``n`` part of ``qdot`` and the
perturbation series ``q = eps q_1 + eps^2 q_2 + ...`` obeys

* order 1: ``d/dt (theta_1, phi_1) = A (theta_1, phi_1) + b sin(omega t)`` (eq. 4), ``x_1' = 0``;
* order 2: ``x_2' = f_2,x(theta_1, phi_1, sin omega t)`` (eq. 6); the angles have no
  even-order terms (the equations are odd under ``y, theta, phi, B_y -> -y, -theta, -phi, -B_y``),
  hence ``x_3' = 0``.

Units: magswim's dimensionless system ``l = t_m = b_x = h2 = 1`` (``c_t = 3/4, c_n = 3/2,
k = alpha/16, h1 = beta``); :func:`time_scales` derives ``t_m`` and ``t_k`` in general symbols,
which justifies that choice. Every expensive derivation is cached with
:func:`functools.lru_cache` (the order-4 expansion takes a few seconds once per process).
"""

from __future__ import annotations

# the derivation in three modules (the expansion, the optima, the time scales), one namespace
from magswim.theory.symbolic_expansion import (
    MAX_ORDER,
    B_x,
    B_y,
    Equations,
    Phi,
    S,
    SteadyStateX2,
    Theta,
    _eps_coefficients,  # noqa: F401 - used by next_order
    _taylor_trig,  # noqa: F401 - used by next_order
    alpha,
    beta,
    displacement,
    eigenvalues,
    eps,
    expanded_vector_field,
    first_order_steady_state,
    first_order_steady_state_parts,
    first_order_translation,
    linear_system,
    omega,
    phi,
    rft_equations,
    second_order_angles,
    speed,
    speed_parts,
    stability_conditions,
    t,
    theta,
    trace_det,
    x,
    x2_rate,
    x2_steady_state,
    y,
)
from magswim.theory.symbolic_optima import (
    ClosedFormOptimum,
    case_I_optimum,
    case_II_optimum,
    case_III_optimum,
    case_III_stationarity,
    displacement_at_omega_x,
    displacement_bound_case_I,
    omega_v_condition,
    omega_v_squared,
    omega_x_condition,
    omega_x_squared,
    psi,
    psi_trace_det,
    speed_at_omega_v,
)
from magswim.theory.symbolic_scales import (
    TimeScales,
    time_scales,
)

__all__ = [
    "B_x",
    "B_y",
    "MAX_ORDER",
    "Phi",
    "S",
    "Theta",
    "alpha",
    "beta",
    "eps",
    "omega",
    "phi",
    "t",
    "theta",
    "x",
    "y",
    "ClosedFormOptimum",
    "Equations",
    "SteadyStateX2",
    "TimeScales",
    "case_III_optimum",
    "case_III_stationarity",
    "case_II_optimum",
    "case_I_optimum",
    "displacement",
    "displacement_at_omega_x",
    "displacement_bound_case_I",
    "eigenvalues",
    "expanded_vector_field",
    "first_order_steady_state",
    "first_order_steady_state_parts",
    "first_order_translation",
    "linear_system",
    "omega_v_condition",
    "omega_v_squared",
    "omega_x_condition",
    "omega_x_squared",
    "psi",
    "psi_trace_det",
    "rft_equations",
    "second_order_angles",
    "speed",
    "speed_at_omega_v",
    "speed_parts",
    "stability_conditions",
    "time_scales",
    "trace_det",
    "x2_rate",
    "x2_steady_state",
]
