"""What a time-march settled into: the stability of the settled orbit and its branch.

:func:`_classified` adds to a :func:`~magswim.gait.marching.march_gait` result the Floquet
multipliers of the settled orbit (eigenvalues of the period map's Jacobian; an unstable one
raises) and whether it is the periodic solver's orbit (the paper's straight-state branch) or
another, with the reason in the message.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from magswim._numerics import jacobian
from magswim.errors import NumericalError, SolverStatus
from magswim.gait.result import GaitResult
from magswim.model.chain import ChainModel

#: Spectral radius of the period map above which the marched orbit is unstable (1 up to the
#: finite-difference error of the map, whose step is 1e-6).
UNSTABLE_RADIUS = 1.0 + 1e-3

#: Shape distance [rad] below which the marched orbit is the periodic solver's orbit.
SAME_ORBIT = 1e-3


class _Run(Protocol):
    """What the classification reads of a march."""

    model: ChainModel
    mono: np.ndarray
    q_start: np.ndarray
    atol_X: float  # noqa: N815


def _periodic_reference(model: ChainModel):  # noqa: ANN202 - a PeriodicOrbit or None
    """The periodic solver's orbit at the same parameters (the paper's straight-state branch,
    or the flipped one), or ``None`` where it does not apply to the model."""
    from magswim.solvers.periodic import periodic_orbit

    try:
        with np.errstate(all="ignore"):
            return periodic_orbit(model)
    except (ValueError, RuntimeError, TypeError):  # a model the periodic solver does not take
        return None


def _straight_state_note(model: ChainModel) -> str:
    """``"; the straight state is unstable here ..."`` where the periodic solver says so."""
    ref = _periodic_reference(model)
    if ref is None:
        return ""
    flat = np.asarray(ref.status, dtype=object).ravel()
    if any(st is SolverStatus.UNSTABLE_PARAMETERS for st in flat):
        return (
            " (the straight state is unstable here: eq. 5 violated, the periodic method reports "
            "unstable_parameters)"
        )
    return ""


def _angle_distance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Largest distance between angle vectors, modulo 2 pi [rad]."""
    return np.max(np.abs(np.angle(np.exp(1j * (np.asarray(a) - np.asarray(b))))), axis=-1)


def _branch(run: _Run, X: np.ndarray, start: np.ndarray):  # noqa: ANN202, N803
    """The periodic solver's orbit at the march's parameters (or ``None``), the branch per point
    (``"straight"``: that orbit, ``"other"``, ``"unknown"`` without one) and its statuses."""
    ref = _periodic_reference(run.model)
    shape = np.shape(X)
    branch = np.full(shape, "unknown", dtype=object)
    ref_status = np.full(shape, None, dtype=object)
    if ref is not None:
        ref_status = np.asarray(ref.status, dtype=object).reshape(shape)
        ok = np.vectorize(lambda st: st.ok, otypes=[bool])(ref_status)
        X_ref = np.asarray(ref.X, dtype=float).reshape(shape)  # noqa: N806
        with np.errstate(all="ignore"):
            ref_start = ref.shape_at(0.0).reshape(shape + (start.shape[-1],))
            same = (_angle_distance(start, ref_start) <= SAME_ORBIT) | (
                np.abs(X - X_ref) <= np.maximum(1e-6 * np.abs(X_ref), 10 * run.atol_X)
            )
        branch = np.where(ok & same, "straight", "other").astype(object)
    return ref, branch, ref_status


def _branch_message(branch, ref, ref_status, start, radius) -> str:  # noqa: ANN001
    """What the message adds: the orbit's stability and, for another branch than the periodic
    solver's, why (the straight state unstable there, or two stable orbits coexisting)."""
    r_text = f"max |Floquet multiplier| = {float(np.max(radius)):.3g}"
    message = ""
    others = [i for i, b in enumerate(np.ravel(branch)) if b == "other"]
    if others:
        i = others[0]
        st = np.ravel(ref_status)[i]
        a = np.reshape(start, (-1, start.shape[-1]))[i]
        bend = ", ".join(f"{v:.3g}" for v in a[1:]) if a.size > 1 else ""
        where = f"{len(others)} of {branch.size} points: " if branch.shape else ""
        if st is SolverStatus.UNSTABLE_PARAMETERS or st is SolverStatus.UNSTABLE_ORBIT:
            why = (
                "the straight state is unstable here (eq. 5 violated), where the periodic "
                "method reports unstable_parameters"
                if st is SolverStatus.UNSTABLE_PARAMETERS
                else "the straight-state orbit is unstable here (the periodic method reports "
                "unstable_orbit)"
            )
            message += (
                f"; {where}a stable periodic orbit ({r_text}) of another branch, not the "
                f"paper's straight-state gait: {why}; at the period start the joint angle is "
                f"{bend} rad"
            )
        elif st is not None and st.ok:
            message += (
                f"; {where}a stable periodic orbit ({r_text}) other than the periodic method's "
                f"(X = {float(np.ravel(ref.X)[i]):.6g}): two stable orbits coexist and the "
                f"march from the initial state reached this one (joint angle {bend} rad at the "
                "period start)"
            )
        else:
            label = "n/a" if st is None else st.label
            message += f"; stable ({r_text}); the periodic method reports {label}"
    else:
        message += f"; stable ({r_text})"
        if ref is not None:
            message += ", the periodic method's orbit"
    return message


def _classified(result: GaitResult, run: _Run) -> GaitResult:
    """``result`` with what the march settled into: the Floquet multipliers of the settled
    orbit (eigenvalues of the period map's Jacobian), and whether the orbit is the periodic
    solver's (the straight-state branch) or another one; raises for an unstable orbit."""
    mult = np.linalg.eigvals(run.mono)
    order = np.argsort(-np.abs(mult), axis=-1)
    mult = np.take_along_axis(mult, order, axis=-1)
    radius = np.max(np.abs(mult), axis=-1)
    X = np.asarray(result.X, dtype=float)
    if np.any(radius > UNSTABLE_RADIUS):
        i = int(np.argmax(radius))
        raise NumericalError(
            f"time-marching settled X = {float(np.ravel(X)[i]):.6g} on an unstable orbit: the "
            f"period map has a Floquet multiplier of modulus {float(np.ravel(radius)[i]):.6g} "
            "> 1, so the state would not persist; no stable gait was reached",
            SolverStatus.UNSTABLE_ORBIT,
        )
    start = run.q_start[..., 2:]  # shape (theta_1, joint angles) at the start of the period
    ref, branch, ref_status = _branch(run, X, start)
    shape = np.shape(X)
    message = result.message + _branch_message(branch, ref, ref_status, start, radius)
    extra = dict(result.extra)
    extra.update(
        floquet_multipliers=mult.tolist() if not shape else mult,
        branch=str(branch.item()) if not shape else branch,
        periodic_status=(
            (None if ref_status.item() is None else ref_status.item().label)
            if not shape
            else ref_status
        ),
    )
    result.message = message
    result.extra = extra
    return result


def _linearised_period_map(q_start, t0, one_period, rtol, atol):  # noqa: ANN001, ANN201
    """Jacobian ``M`` of the one-period map of the shape coordinates at ``q_start``, its spectral
    radius, and the gradient of the period's displacement ``X`` with respect to the start shape,
    by finite differences (one batched integration of the perturbed states)."""

    def end_of(shape: np.ndarray) -> np.ndarray:
        """End shape and displacement ``(a_end, X)`` after one period from stacked starts."""
        pos = np.broadcast_to(q_start[..., :2], shape.shape[:-1] + (2,))
        end = one_period(np.concatenate([pos, shape], axis=-1), t0, rtol, atol)
        return np.concatenate([end[..., 2:], end[..., :1]], axis=-1)

    jac = jacobian(end_of, q_start[..., 2:], scheme="forward", step=1e-6, stacked=True)
    mono, grad = jac[..., :-1, :], jac[..., -1, :]
    radius = np.max(np.abs(np.linalg.eigvals(mono)), axis=-1)
    return radius, mono, grad


__all__: list[str] = []
