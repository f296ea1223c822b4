"""Paper Fig. 1(b)-(c): trajectories in the theta-phi plane and the x-y plane.

(b) ``phi`` against ``theta`` in radians (the units of ``magswim simulate``'s CSV and flags);
(c) the swimmer at a few instants, one row per instant (the rows offset vertically, ``y`` to scale
within a row, so the snapshots do not pile up: the swimmer advances only a fraction of its length
in the whole run), coloured by time, with the path of link 1's centre up to that instant and the
colour bar of the times beside it; (c, zoom) the whole path on its own scale, the instants marked
in the same colours. The report draws it in the model's units, ``l`` and ``t_m``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib import colormaps
from matplotlib.colors import Normalize
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from magswim.errors import ParameterError
from magswim.model.chain import ChainModel
from magswim.parameters.field import OscillatingField
from magswim.parameters.swimmer import Swimmer, dimensionless_groups
from magswim.plotting.style import new_figure, save, style
from magswim.solvers.integrate import Trajectory, simulate

#: Colour map of the snapshot times.
SNAPSHOT_CMAP = "viridis"


def fig1_model() -> ChainModel:
    """The paper's Fig. 1 example: ``l=1, k=0.3, h1=0, h2=1, b_x=1, eps=0.4, omega=1``.

    The paper does not state ``c_t``; magswim takes ``c_t = 1``. Then ``t_m = 4/3``,
    ``t_k = 1/3.6``, ``alpha = 16 k/(b_x h2) = 4.8``, ``beta = 0`` and the normalised frequency
    is ``omega t_m = 4/3``.
    """
    swimmer = Swimmer.two_link(l=1.0, k=0.3, h1=0.0, h2=1.0, c_t=1.0)
    return ChainModel(swimmer, OscillatingField(b_x=1.0, eps=0.4, omega=1.0))


def fig1_groups():
    """The paper's dimensionless groups of :func:`fig1_model`
    (:func:`magswim.parameters.swimmer.dimensionless_groups`): ``t_m, t_k, alpha, beta, omega
    t_m``."""
    m = fig1_model()
    return dimensionless_groups(m.swimmer, m.field.b_x, m.field.omega, m.field.eps)


def fig1_dimensionless_model() -> ChainModel:
    """:func:`fig1_model` in the model's units (``l = 1``, ``t_m = 1``): the same motion with
    times divided by ``t_m`` (``alpha = 4.8``, ``beta = 0``, ``omega t_m = 4/3``)."""
    g = fig1_groups()
    return ChainModel.dimensionless(alpha=g.alpha, beta=g.beta, eps=g.eps, omega=g.omega)


def fig1_trajectory(t_end: float = 40.0, n_eval: int = 4001) -> Trajectory:
    """Trajectory of :func:`fig1_model` from ``q(0) = 0`` over ``[0, t_end]`` [s]."""
    return simulate(fig1_model(), (0.0, t_end), n_eval=n_eval)


def snapshot_indices(traj: Trajectory, snapshots: int) -> np.ndarray:
    """Indices of ``snapshots`` evenly spaced instants from the first to the last sample."""
    return np.linspace(0, traj.t.size - 1, snapshots).round().astype(int)


def unit_label(unit: str) -> str:
    """A unit for an axis label: the model's units as mathematics (``$l$``, ``$t_m$``), others
    as text (``s``, ``µm``)."""
    return f"${unit}$" if unit in ("l", "t_m") else unit


def padded(lo: float, hi: float, pad: float = 0.05) -> tuple[float, float]:
    """``(lo, hi)`` widened by ``pad`` of its span on each side (limits close to the data)."""
    span = hi - lo if hi > lo else max(abs(lo), 1.0)
    return lo - pad * span, hi + pad * span


@dataclass(frozen=True)
class Rows:
    """The rows of panel (c): snapshot ``k`` is drawn shifted by ``offsets[k]`` in ``y``, its
    offset proportional to its time, so that ``y`` and time map linearly
    (:meth:`time_at`) and the colour bar beside the panel lines up with the rows."""

    times: np.ndarray
    offsets: np.ndarray

    @classmethod
    def of(cls, times: np.ndarray, heights: np.ndarray) -> Rows:
        """Rows for snapshots at ``times`` of heights ``heights`` [length]: neighbours are
        spaced by the tallest height plus a third (rows never touch)."""
        spacing = 4.0 / 3.0 * max(float(np.max(heights)), 1e-12)
        span = float(times[-1] - times[0]) or 1.0
        return cls(times, -(times - times[0]) / span * (times.size - 1) * spacing)

    def time_at(self, y: float) -> float:
        """The time whose row sits at offset ``y`` (linear in ``y``)."""
        t0, t1 = self.times[0], self.times[-1]
        return float(t0 + (t1 - t0) * y / self.offsets[-1]) if self.offsets[-1] else float(t0)


def _panel_b(ax, traj: Trajectory) -> None:  # noqa: ANN001
    th, ph = traj.theta, traj.phi[:, 0]
    ax.plot(th, ph, color="C0", label="trajectory")
    ax.plot(th[0], ph[0], "o", color="C1", label=r"$q(0) = 0$")
    ax.set_xlabel(r"$\theta$ [rad]")
    ax.set_ylabel(r"$\phi$ [rad]")
    ax.set_title(r"(b) $\theta$-$\phi$ plane")
    ax.legend(loc="upper right")


def _panel_c(ax, traj: Trajectory, idx: np.ndarray, scale: float) -> Normalize:  # noqa: ANN001
    """The swimmer at each instant of ``idx`` on its own row (``y`` to scale within a row, equal
    aspect) with the path of link 1's centre up to that instant; limits at the data. Returns the
    colour scale of the times, from the top of the axes to their bottom."""
    ends = traj.link_endpoints()[idx] / scale
    x, y = traj.x / scale, traj.y / scale
    pts = ends.reshape(len(idx), -1, 2)
    rows = Rows.of(traj.t[idx], np.ptp(pts[..., 1], axis=1))
    shifted = pts[..., 1] + rows.offsets[:, None]
    ax.set_xlim(*padded(float(pts[..., 0].min()), float(pts[..., 0].max())))
    ax.set_ylim(*padded(float(shifted.min()), float(shifted.max())))
    ax.set_aspect("equal", adjustable="box")
    y0, y1 = ax.get_ylim()
    norm = Normalize(rows.time_at(y1), rows.time_at(y0))
    cmap = colormaps[SNAPSHOT_CMAP]
    for k, i in enumerate(idx):
        c, off = cmap(norm(traj.t[i])), rows.offsets[k]
        for link in range(ends.shape[1]):
            seg = ends[k, link]
            ax.plot(seg[:, 0], seg[:, 1] + off, "-" if link == 0 else "--", color=c,
                    lw=3.0 if link == 0 else 1.6, solid_capstyle="round")  # fmt: skip
        ax.plot(x[: i + 1], y[: i + 1] + off, "-", color="k", lw=0.8, zorder=3)
    ax.set_yticks(rows.offsets, [])
    ax.set_title(r"(c) $x$-$y$ plane, a row per instant")
    return norm


def _panel_zoom(ax, traj: Trajectory, idx, norm: Normalize, scale: float) -> None:  # noqa: ANN001
    x, y = traj.x / scale, traj.y / scale
    ax.plot(x, y, "-", color="k", lw=0.8)
    ax.scatter(x[idx], y[idx], c=traj.t[idx], cmap=SNAPSHOT_CMAP, norm=norm, edgecolors="k",
               zorder=3, s=30)  # fmt: skip
    ax.set_title("(c, zoom) path of link 1's centre")


def _colour_bar(fig: Figure, ax, norm: Normalize, times: np.ndarray, time_unit: str) -> None:  # noqa: ANN001
    """The colour bar of the snapshot times beside panel (c), as tall as it, earliest at the
    top as the rows are, a tick at each snapshot."""
    from matplotlib.cm import ScalarMappable

    cax = ax.inset_axes([1.04, 0.0, 0.06, 1.0])
    cb = fig.colorbar(ScalarMappable(norm=norm, cmap=SNAPSHOT_CMAP), cax=cax)
    cax.invert_yaxis()
    cb.set_ticks(times)
    cax.set_yticklabels([f"{t:.3g}" for t in times])
    cb.set_label(f"snapshot time $t$ [{unit_label(time_unit)}]")


def plot_trajectory(
    traj: Trajectory,
    *,
    snapshots: int = 5,
    time_unit: str = "t_m",
    length_unit: str = "l",
    length_scale: float = 1.0,
) -> Figure:
    """Three panels: (b) ``phi`` against ``theta`` [rad]; (c) the swimmer at ``snapshots``
    instants in the ``x``-``y`` plane, one row each (colour = time, colour bar beside it), with
    the path of link 1's centre; (c, zoom) the whole path on its own scale, the same instants
    marked.

    ``traj.t`` is in ``time_unit``; lengths are shown as ``x / length_scale`` in
    ``length_unit`` (e.g. ``1e-6`` and ``"µm"`` for a trajectory in metres).
    """
    if int(snapshots) < 2:
        raise ParameterError("snapshots", snapshots, "an integer >= 2")
    fig, axes = new_figure(3, 1, width=10.5, height=3.6)
    ax_b, ax_c, ax_z = axes[0]
    idx = snapshot_indices(traj, int(snapshots))
    with style():
        _panel_b(ax_b, traj)
        norm = _panel_c(ax_c, traj, idx, length_scale)
        _panel_zoom(ax_z, traj, idx, norm, length_scale)
        for ax in (ax_c, ax_z):
            ax.set_xlabel(rf"$x$ [{unit_label(length_unit)}]")
        ax_c.set_ylabel(rf"$y$ [{unit_label(length_unit)}] about each row")
        ax_z.set_ylabel(rf"$y$ [{unit_label(length_unit)}]")
        _colour_bar(fig, ax_c, norm, traj.t[idx], time_unit)
        fig.legend(
            handles=[
                Line2D([], [], color="0.3", lw=3.0, label="link 1 (rear)"),
                Line2D([], [], color="0.3", lw=1.6, ls="--", label="link 2"),
                Line2D([], [], color="k", lw=0.8, label="path of link 1's centre"),
            ],
            loc="outside lower center",
            ncols=3,
        )
    return fig


def make_fig1(out: str | Path, t_end: float = 40.0, n_eval: int = 4001) -> list[Path]:
    """Compute and save Fig. 1(b)-(c) as ``out`` (.png and .pdf); returns the paths.

    ``t_end`` is in the units of :func:`fig1_model` (the paper's ``omega = 1``); the figure
    shows the same motion in the model's units, ``t/t_m`` and ``x/l``
    (:func:`fig1_dimensionless_model`, integrated to ``t_end/t_m``).
    """
    t_m = fig1_groups().t_m
    traj = simulate(fig1_dimensionless_model(), (0.0, t_end / t_m), n_eval=n_eval)
    return save(plot_trajectory(traj, time_unit="t_m", length_unit="l"), out)


def make(out_dir: str | Path, *, quick: bool = False) -> list[Path]:
    """Write ``fig1.png`` and ``fig1.pdf`` under ``out_dir`` (``t_end = 40`` in the paper's
    units, 30 ``t_m``; ``quick`` accepted for the common figure interface, the figure is cheap
    either way)."""
    return make_fig1(Path(out_dir) / "fig1", t_end=40.0)
