"""Figures of an optimal field waveform (``magswim waveform --out``): the waveform over one period,
the gait it drives beside the best sinusoid's, an animation and a CSV of the waveform.

A device's figures are in its units (:class:`~magswim.parameters.device_units.DisplayUnits`:
fields in ``mT``, lengths in ``µm``, times in ``s``); a dimensionless swimmer's in ``b_x``,
``l`` and ``t_m``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from magswim.design.waveform import waveform_field, waveform_swimmer
from magswim.parameters.device_units import DIMENSIONLESS, DisplayUnits, display_units, unit_label
from magswim.plotting import animation as anim
from magswim.plotting.device_plots import plain_y
from magswim.plotting.style import COLORS, new_figure, save
from magswim.solvers import periodic_orbit, simulate


def _units(device, units: DisplayUnits | None) -> DisplayUnits:  # noqa: ANN001
    if device is None:
        return DIMENSIONLESS
    return units or display_units(device)


def waveform_figure(opt, fields: dict, device=None, units: DisplayUnits | None = None):  # noqa: ANN001, ANN201
    """``b_y(t)`` (and ``b_x(t)`` when varied) of the optimum and of the best sinusoid over one
    period, in the device's field unit (units of ``b_x`` without a device), the peak limit
    dotted."""
    u = _units(device, units)
    scale = 1.0 if device is None else device.field.b_x * u.value(1.0, u.field)
    phase = np.linspace(0, 1, 401)
    fig, ax = new_figure(width=5.0, height=3.0)
    a = ax[0, 0]
    comps = {k: f.components(2 * np.pi * phase) for k, f in fields.items()}
    a.plot(phase, comps["optimal"][1] * scale, label=f"optimal b_y (H = {opt.harmonics})")
    a.plot(phase, comps["sinusoid"][1] * scale, "--", label="best sinusoid b_y")
    if opt.vary_bx:
        a.plot(phase, comps["optimal"][0] * scale, label="optimal b_x")
    if opt.constraint == "peak" and not opt.vary_bx:
        for sgn in (1, -1):
            a.axhline(sgn * opt.eps_max * scale, color="0.5", lw=0.8, ls=":",
                      label="peak limit" if sgn > 0 else None)  # fmt: skip
    a.set_xlabel("t/T (one period of each)")
    a.set_ylabel(f"field [{unit_label(u.field)}]")
    a.set_title(f"gain {opt.gain:.3f} over the sinusoid ({opt.constraint} limit)")
    plain_y(a)
    handles, labels = a.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=2, fontsize=7)
    return fig


def gait_figure(opt, fields: dict, sw, device=None, units: DisplayUnits | None = None):  # noqa: ANN001, ANN201
    """One period of the gait of each field: the angles (rad) above, ``x`` below in the
    device's length unit (``l`` without a device)."""
    u = _units(device, units)
    per_length = u.value(1.0, u.length)  # model length (m, or l) -> display unit
    phase = np.linspace(0, 1, 401)
    fig, axes = new_figure(ncols=1, nrows=2, width=5.0, height=4.6)
    for k, f in fields.items():
        model = sw.model_for(f)
        orbit = periodic_orbit(model)
        period = float(orbit.period)
        a0 = orbit.shape_at(0.0)
        traj = simulate(model, period, np.concatenate([[0.0, 0.0], a0]),
                        t_eval=phase * period, n_eval=None)  # fmt: skip
        q = traj.q
        ls = "-" if k == "optimal" else "--"
        axes[0, 0].plot(phase, q[:, 2], ls, color=COLORS[0], label=f"theta ({k})")
        for j in range(3, q.shape[1]):
            axes[0, 0].plot(phase, q[:, j], ls, color=COLORS[j - 2], label=f"phi_{j - 2} ({k})")
        axes[1, 0].plot(phase, q[:, 0] * per_length, ls, color=COLORS[0], label=f"x ({k})")
    axes[0, 0].set_ylabel("angle [rad]")
    axes[1, 0].set_xlabel("t/T")
    axes[1, 0].set_ylabel(f"x [{unit_label(u.length)}]")
    axes[0, 0].set_title("one period: optimal (solid), sinusoid (dashed)")
    for ax in axes[:, 0]:
        plain_y(ax)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    h2, l2 = axes[1, 0].get_legend_handles_labels()
    fig.legend(handles + h2, labels + l2, loc="outside lower center", ncol=3, fontsize=7)
    return fig


def write_waveform_outputs(opt, out_dir: str | Path, device=None, units=None) -> list[Path]:  # noqa: ANN001
    """``waveform.png/.pdf``, ``gait.png/.pdf``, ``animation.gif`` (two periods of the optimal
    waveform) and ``waveform.csv`` into ``out_dir``; returns the paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    u = _units(device, units)
    sw = waveform_swimmer(None if device else opt.alpha, None if device else opt.beta, device)
    amp = opt.eps_max if opt.max_field is None else math.sqrt(opt.max_field**2 - 1)
    fields = {
        "optimal": opt.field(sw.b_x),
        "sinusoid": waveform_field(sw.b_x, opt.omega_sinusoid / opt.t_m, [0.0], [amp]),
    }
    files = save(waveform_figure(opt, fields, device, u), out_dir / "waveform.png")
    files += save(gait_figure(opt, fields, sw, device, u), out_dir / "gait.png")
    movie = anim.write_movie(
        sw.model_for(fields["optimal"]), out_dir / "animation.gif", periods=2,
        frames_per_period=30, dpi=60, time_unit=u.time, length_unit=u.length,
    )  # fmt: skip
    files.append(movie.path)
    csv = out_dir / "waveform.csv"
    phase = np.linspace(0, 1, 401)
    s = 2 * np.pi * phase[:-1]
    bx, by = fields["optimal"].components(s)
    by_sin = fields["sinusoid"].components(s)[1]
    rows = ["t_over_T,b_x_over_b_x,b_y_over_b_x,sinusoid_b_y_over_b_x"]
    rows += [f"{p:.6f},{x:.12g},{y:.12g},{z:.12g}" for p, x, y, z in
             zip(phase[:-1], np.broadcast_to(bx, s.shape), by, by_sin, strict=True)]  # fmt: skip
    csv.write_text("\n".join(rows) + "\n", encoding="utf-8")
    files.append(csv)
    return files


__all__ = ["gait_figure", "waveform_figure", "write_waveform_outputs"]
