"""Paper Fig. 2(a)-(b): exact ``X/(eps^2 l)`` and ``V/(eps^2 l/t_m)`` against ``omega`` (solid,
periodic solver) beside the leading order of eq. (8) (dashed), ``beta = 0``, ``eps = 0.4``, with
the optimal frequencies ``omega_x`` and ``omega_v`` of ``alpha = 5`` (dash-dotted)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from magswim import theory
from magswim.model.chain import ChainModel
from magswim.plotting.style import new_figure, save, style
from magswim.solvers.periodic import periodic_orbit

#: The values of alpha drawn (case I, beta = 0) and the plotted frequency range [1/t_m].
ALPHAS = (1.0, 5.0, 20.0)
OMEGA_RANGE = (0.01, 100.0)
EPS = 0.4


def curves(*, n: int = 200, eps: float = EPS, alphas=ALPHAS) -> dict[str, np.ndarray]:
    """Exact and leading-order ``X_norm``, ``V_norm`` on a log grid of ``omega`` per ``alpha``."""
    omega = np.geomspace(*OMEGA_RANGE, n)
    al, om = np.meshgrid(np.asarray(alphas, dtype=float), omega, indexing="ij")
    orb = periodic_orbit(ChainModel.dimensionless(alpha=al, beta=0.0, eps=eps, omega=om))
    if not orb.all_ok:
        from magswim.errors import NumericalError

        raise NumericalError(f"Fig. 2 sweep: {orb.summary()}")
    return dict(
        omega=omega,
        alpha=np.asarray(alphas, dtype=float),
        X_norm=orb.X / eps**2,
        V_norm=orb.V / eps**2,
        X_lead=theory.X_norm(omega=om, alpha=al, beta=0.0),
        V_lead=theory.V_norm(omega=om, alpha=al, beta=0.0),
    )


def _frequency_line(ax, w: float, text: str, side: str) -> None:  # noqa: ANN001
    """A dash-dotted line at ``omega = w`` and its label at the top of the axes, on the
    ``side`` ("left" or "right") of the line, on a white box."""
    ax.axvline(w, ls="-.", color="0.3", lw=0.9)
    gap = 1.12  # the label starts 12 % of a unit in log omega off the line
    ax.text(
        w * gap if side == "right" else w / gap, 0.97, text, fontsize=7,
        transform=ax.get_xaxis_transform(), ha="left" if side == "right" else "right", va="top",
        bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.85),
    )  # fmt: skip


def plot(*, n: int = 200) -> Figure:
    """Two panels (a) ``X/(eps^2 l)`` and (b) ``V/(eps^2 l/t_m)`` against ``omega``."""
    c = curves(n=n)
    fig, axes = new_figure(2, 1, width=7.0, height=2.8)
    wx, wv = float(theory.omega_x(alpha=5.0, beta=0.0)), float(theory.omega_v(alpha=5.0, beta=0.0))
    with style():
        # The legend of (a) sits top right, that of (b) top left: each frequency label goes on
        # the other side of its line ("left"/"right"), in the headroom above every curve.
        for ax, key, label, w_opt, name, side in (
            (axes[0, 0], "X", r"$X/(\varepsilon^2 l)$", wx, r"$\omega_x$", "left"),
            (axes[0, 1], "V", r"$V/(\varepsilon^2 l/t_m)$", wv, r"$\omega_v$", "right"),
        ):
            for i, a in enumerate(c["alpha"]):
                col = f"C{i}"
                ax.semilogx(
                    c["omega"], c[f"{key}_norm"][i], "-", color=col, label=rf"$\alpha$={a:g}"
                )
                ax.semilogx(c["omega"], c[f"{key}_lead"][i], "--", color=col, lw=1.0)
            _frequency_line(ax, w_opt, rf"{name}($\alpha$=5) = {w_opt:.3g}", side)
            ax.set_xlabel(r"$\omega\,t_m$ [-]")
            ax.set_ylabel(label + " [-]")
            top = max(np.nanmax(c[f"{key}_norm"]), np.nanmax(c[f"{key}_lead"]))
            ax.set_ylim(0.0, 1.35 * top)  # headroom for the legends above the peaks
        axes[0, 0].set_title(r"(a) displacement per cycle")
        axes[0, 1].set_title(rf"(b) mean speed; $\beta$ = 0, $\varepsilon$ = {EPS}")
        axes[0, 0].legend(loc="upper right")
        axes[0, 1].legend(
            handles=[
                Line2D([], [], color="k", ls="-", label="exact (periodic orbit)"),
                Line2D([], [], color="k", ls="--", lw=1.0, label="leading order (eq. 8)"),
            ],
            loc="upper left",
        )
    return fig


def make(out_dir: str | Path, *, quick: bool = False) -> list[Path]:
    """Write ``fig2.png`` and ``fig2.pdf`` under ``out_dir``; returns the paths."""
    return save(plot(n=40 if quick else 200), Path(out_dir) / "fig2.png")
