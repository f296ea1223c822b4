"""Plots of a device in its own units: its speed-frequency curve, and a fit to measured data.

Every axis carries the unit the device is described in (:class:`DisplayUnits`: a device in
``um``, ``mT``, ``Hz`` gets ``µm/s`` and ``Hz``), tick labels are plain numbers (no offset, no
``x10^n`` factor), the y limits hug the data (within 10 % of its range) and the legends sit
outside the axes, so they never cover a curve.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import FixedLocator, NullFormatter, ScalarFormatter

from magswim.parameters.device_units import DisplayUnits, display_units, unit_label
from magswim.plotting.style import COLORS, new_figure, save

#: Head room above (and below) the data, as a fraction of its range.
MARGIN = 0.05


def log_axis(ax, lo: float, hi: float, unit: str = "Hz") -> None:  # noqa: ANN001
    """Log x axis from ``lo`` to ``hi`` with plain labelled ticks at 1-2-5 (1-9 when the range
    holds fewer than three of those) and unlabelled minor ticks between."""
    ax.set_xscale("log")
    ax.set_xlim(lo, hi)
    decades = np.arange(np.floor(np.log10(lo)) - 1, np.ceil(np.log10(hi)) + 1)
    ticks: list[float] = []
    for mantissas in ((1, 2, 5), (1, 2, 3, 4, 5, 6, 7, 8, 9)):
        ticks = [m * 10**d for d in decades for m in mantissas if lo <= m * 10**d <= hi]
        if len(ticks) >= 3:
            break
    if len(ticks) >= 2:
        ax.xaxis.set_major_locator(FixedLocator(ticks))
        ax.set_xticks(ticks)
        ax.set_xticklabels([f"{t:g}" for t in ticks])
    minor = [m * 10**d for d in decades for m in range(1, 10) if lo <= m * 10**d <= hi]
    ax.xaxis.set_minor_locator(FixedLocator(minor))
    ax.xaxis.set_minor_formatter(NullFormatter())


def plain_y(ax) -> None:  # noqa: ANN001
    """Plain y tick labels: no offset and no scientific factor above the axis."""
    fmt = ScalarFormatter(useOffset=False)
    fmt.set_scientific(False)
    ax.yaxis.set_major_formatter(fmt)


def hug_y(ax, values: np.ndarray, *, floor: float | None = 0.0) -> None:  # noqa: ANN001
    """y limits within :data:`MARGIN` of the finite ``values``' range (down to ``floor``, when
    the data lie above it, so a speed axis starts at 0)."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return
    lo, hi = float(v.min()), float(v.max())
    if floor is not None and lo > floor:
        lo = floor
    span = hi - lo if hi > lo else max(abs(hi), 1.0)
    ax.set_ylim(lo - (MARGIN * span if floor is None or lo < floor else 0.0), hi + MARGIN * span)


def _shade_failures(ax, f: np.ndarray, ok: np.ndarray) -> bool:  # noqa: ANN001
    """Shade the frequency intervals where no stable gait exists; ``True`` if any."""
    shaded = False
    edges = np.sqrt(f[1:] * f[:-1]) if f.size > 1 else f
    lo = np.concatenate([[f[0]], edges])
    hi = np.concatenate([edges, [f[-1]]])
    for i in np.flatnonzero(~ok):
        ax.axvspan(lo[i], hi[i], color="0.85", lw=0, label=None if shaded else "no stable gait")
        shaded = True
    return shaded


def _outside_legend(fig: Figure, ax) -> None:  # noqa: ANN001
    """The legend of ``ax`` below the figure's axes (constrained layout makes room for it)."""
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=2, fontsize=7)


def curve_figure(
    curve,  # noqa: ANN001 - a magswim.design.curve.SpeedCurve
    *,
    units: DisplayUnits | None = None,
    best: tuple[float, float] | None = None,
    best_label: str = "best",
    start=None,  # noqa: ANN001 - the SpeedCurve of the starting device
    start_best: tuple[float, float] | None = None,
    title: str | None = None,
) -> Figure:
    """Exact ``V(f)`` on a log-frequency axis in the device's units, the leading order dashed,
    a marked point (``best``, default the curve's fastest grid point) and, for a design,
    the starting device's curve (``start``) and its best point (``start_best``) beside it.
    Frequencies without a stable gait are shaded; the axes span the curve's frequencies."""
    u = units or display_units(curve.device)
    sv = u.value(1.0, u.speed)  # SI speed -> display unit
    sf = u.value(1.0, u.frequency)
    f, ok = curve.frequency_Hz * sf, curve.ok
    fig, axes = new_figure(width=4.6, height=3.3)
    ax = axes[0, 0]
    _shade_failures(ax, f, ok)
    exact = np.where(ok, curve.V_m_per_s, np.nan) * sv
    shown = [exact]
    name = curve.device.name
    ax.plot(f, exact, color=COLORS[0], label=f"exact: {name}" if start is not None else "exact")
    if curve.V_leading_m_per_s is not None:
        shown.append(curve.V_leading_m_per_s * sv)
        ax.plot(f, shown[-1], "--", color=COLORS[1], label="leading order (eq. 8)")
    if start is not None:
        shown.append(np.where(start.ok, start.V_m_per_s, np.nan) * sv)
        ax.plot(start.frequency_Hz * sf, shown[-1], "-.", color="0.45",
                label=f"exact: {start.device.name} (start)")  # fmt: skip
    fu, vu = unit_label(u.frequency), unit_label(u.speed)
    for point, label, color, marker in (
        (start_best, "start's best", "0.45", "s"),
        (best if best is not None else curve.best, best_label, COLORS[2], "o"),
    ):
        if point is not None:
            text = f"{label}: {point[0] * sf:.4g} {fu}, {point[1] * sv:.4g} {vu}"
            ax.plot([point[0] * sf], [point[1] * sv], marker, color=color, ms=5, zorder=5,
                    label=text)  # fmt: skip
    log_axis(ax, float(f.min()), float(f.max()))
    hug_y(ax, np.concatenate(shown))
    plain_y(ax)
    ax.set_xlabel(f"field frequency f [{fu}]")
    ax.set_ylabel(f"mean speed V [{vu}]")
    ax.set_title(title or f"{name}: speed V(f) at eps = {curve.device.field.eps:.3g}")
    _outside_legend(fig, ax)
    return fig


def write_curve_plot(curve, out: str | Path, **kwargs) -> list[Path]:  # noqa: ANN001, ANN003
    """:func:`curve_figure` (keywords passed on) saved as PNG and PDF at ``out``."""
    return save(curve_figure(curve, **kwargs), out)


def fit_figure(
    result,  # noqa: ANN001 - a magswim.design.fit.FitResult
    f_fine: np.ndarray,
    v_fine: np.ndarray,
    band: np.ndarray,
    *,
    units: DisplayUnits | None = None,
) -> Figure:
    """Data with error bars, the fitted curve and its 95 % confidence band; residuals below,
    in the speed unit (or in units of the error bars, when the data give them)."""
    data = result.data
    u = units or display_units(result.device)
    sv = u.value(1.0, u.speed)
    vu = unit_label(u.speed)
    fig, axes = new_figure(nrows=2, width=4.6, height=4.6)
    ax, axr = axes[0, 0], axes[1, 0]
    err = None if data.error is None else data.error * sv
    ax.errorbar(data.frequency, data.speed * sv, yerr=err, fmt="o", ms=4, color="k",
                capsize=2, label="data")  # fmt: skip
    ax.plot(f_fine, v_fine * sv, color=COLORS[0], label="fit (exact model)")
    ax.fill_between(f_fine, (v_fine - band) * sv, (v_fine + band) * sv, color=COLORS[0],
                    alpha=0.25, lw=0, label="95 % confidence band")  # fmt: skip
    lo, hi = float(f_fine.min()), float(f_fine.max())
    log_axis(ax, lo, hi)
    ax.set_ylabel(f"mean speed V [{vu}]")
    if data.error is None:  # chi2 would be a sum of squares in (m/s)^2: give the rms residual
        rms = float(np.sqrt(np.mean((data.speed - result.fitted_speed) ** 2))) * sv
        chi = f"rms residual {rms:.3g} {vu}"
    else:
        chi = f"chi2/dof = {result.chi2:.3g}/{result.dof}"
    ax.set_title(f"fit of {', '.join(result.parameters)} ({chi})", fontsize=8)
    top = data.speed + (0 if data.error is None else data.error)
    hug_y(ax, np.concatenate([data.speed, top, v_fine + band, v_fine - band]) * sv)
    plain_y(ax)
    res = data.speed - result.fitted_speed
    if data.error is not None:
        res = res / data.error
        axr.set_ylabel("(data - fit)/error")
    else:
        res = res * sv
        axr.set_ylabel(f"data - fit [{vu}]")
    axr.axhline(0.0, color="0.5", lw=0.8)
    axr.plot(data.frequency, res, "o", ms=4, color="k")
    log_axis(axr, lo, hi)
    hug_y(axr, np.concatenate([res, [0.0]]), floor=None)
    plain_y(axr)
    axr.set_xlabel("field frequency f [Hz]")
    _outside_legend(fig, ax)
    return fig


def write_fit_plot(result, f_fine, v_fine, band, out: str | Path, **kwargs) -> list[Path]:  # noqa: ANN001, ANN003
    """:func:`fit_figure` (keywords passed on) saved as PNG and PDF."""
    return save(fit_figure(result, f_fine, v_fine, band, **kwargs), out)


__all__ = [
    "curve_figure",
    "fit_figure",
    "hug_y",
    "log_axis",
    "plain_y",
    "write_curve_plot",
    "write_fit_plot",
]
