"""Gait measurement by time-marching: integrate period after period until ``X`` settles."""

from __future__ import annotations

import numpy as np

from magswim import _validation as check
from magswim.errors import (
    NumericalError,
    ParameterError,
    SolverStatus,
    TransientNotSettledError,
)
from magswim.gait.result import GaitResult
from magswim.model.chain import ChainModel
from magswim.solvers.integrate import METHODS, initial_state, solve


def march_gait(
    model: ChainModel,
    q0: np.ndarray | None = None,
    *,
    rtol_X: float = 1e-8,
    atol_X: float = 1e-12,
    max_periods: int = 5000,
    min_periods: int = 3,
    method: str = "LSODA",
    rtol: float = 1e-10,
    atol: float = 1e-12,
    max_nfev_per_period: int = 100_000,
) -> GaitResult:
    """Displacement per cycle ``X`` and speed ``V`` by marching through the transient.

    Integrates one field period ``T`` at a time from ``q0`` (zeros by default) and measures the
    displacement ``X_k = x(kT) - x((k-1)T)`` of each period. It stops when two successive values
    agree, ``|X_k - X_{k-1}| <= max(rtol_X |X_k|, atol_X)`` (every point of a batch), and reports
    ``X = X_k`` and ``V = X/T = omega X/(2 pi)`` (paper, text before eq. 8).

    Parameters
    ----------
    model
        A model whose field has a period (``model.period``).
    q0
        Initial state; zeros by default.
    rtol_X, atol_X
        Settling tolerances on ``X`` (relative, and absolute [m] for ``X`` near 0).
    max_periods
        Time limit, in periods; :class:`~magswim.errors.TransientNotSettledError` beyond it.
    min_periods
        Periods always integrated before testing.
    method, rtol, atol
        Integrator settings (:func:`scipy.integrate.solve_ivp`).
    max_nfev_per_period
        Bound on right-hand side evaluations in one period; a runaway (e.g. an unstable swimmer
        whose joint spins ever faster, outside the stable region of eq. 5) stops there with a
        :class:`~magswim.errors.NumericalError`.

    Raises
    ------
    TransientNotSettledError
        When ``X`` has not settled within ``max_periods`` periods.
    NumericalError
        When the integrator fails.
    """
    period = model.period
    if period is None:
        raise ParameterError("field.period", None, "a periodic field (give CustomField a period)")
    if np.ndim(period) != 0:
        periods_arr = np.asarray(period)
        if not np.allclose(periods_arr, periods_arr.flat[0]):
            raise ParameterError("omega", "array", "a single frequency per batch for time-marching")
        period = float(periods_arr.flat[0])
    rtol_X = check.positive("rtol_X", rtol_X)
    atol_X = check.positive("atol_X", atol_X)
    if not isinstance(max_periods, int | np.integer) or max_periods < 2:
        raise ParameterError("max_periods", max_periods, "an integer >= 2")
    if not isinstance(min_periods, int | np.integer) or min_periods < 1:
        raise ParameterError("min_periods", min_periods, "an integer >= 1")
    if not isinstance(max_nfev_per_period, int | np.integer) or max_nfev_per_period < 1:
        raise ParameterError("max_nfev_per_period", max_nfev_per_period, "an integer >= 1")
    rtol = check.in_range("rtol", rtol, 1e-14, 1e-1)
    atol = check.positive("atol", atol)
    if method not in METHODS:
        raise ParameterError("method", method, f"one of {', '.join(METHODS)}")
    q = initial_state(model, q0)
    history: list[np.ndarray] = []
    nfev = 0
    t = 0.0
    for k in range(int(max_periods)):
        traj = solve(
            model,
            q,
            (t, t + period),
            t_eval=np.array([t + period]),
            method=method,
            rtol=rtol,
            atol=atol,
            max_nfev=max_nfev_per_period,
        )
        nfev += traj.nfev
        if not traj.success:
            raise NumericalError(
                f"integration failed in period {k + 1}: {traj.status.message}: {traj.message}",
                traj.status,
            )
        q_start, q = q, traj.q[-1]
        t += period
        history.append(q[..., 0] - q_start[..., 0])
        if k + 1 >= max(min_periods, 2):
            x_k, x_prev = history[-1], history[-2]
            if np.all(np.abs(x_k - x_prev) <= np.maximum(rtol_X * np.abs(x_k), atol_X)):
                disp = q[..., 0:2] - q_start[..., 0:2]
                X = x_k if np.ndim(x_k) else float(x_k)
                rot = q[..., 2] - q_start[..., 2]
                return GaitResult(
                    X=X,
                    V=X / period,
                    displacement=disp,
                    rotation=rot if np.ndim(rot) else float(rot),
                    period=period,
                    method="march",
                    status=SolverStatus.SUCCESS,
                    message=f"X settled after {k + 1} periods",
                    periods=k + 1,
                    nfev=nfev,
                    history=np.array(history),
                    extra={"final_state": q, "t_final": t},
                )
    change = float(np.max(np.abs(history[-1] - history[-2])))
    raise TransientNotSettledError(
        f"the transient did not settle within {max_periods} periods (t = {t:.6g}): "
        f"|X| = {float(np.max(np.abs(history[-1]))):.6g}, change over the last period "
        f"{change:.3g} > max({rtol_X:g}|X|, {atol_X:g}); increase max_periods or loosen rtol_X",
        SolverStatus.NOT_SETTLED,
    )
