"""The figures of the report: every panel of the paper, the module that draws it, its caption.

:data:`FIGURES` is the registry (``registry_panels()`` must equal :data:`PAPER_PANELS`). The
figure modules are imported when their figure is made, so importing the registry is cheap.
Captions that state a parameter value are built from the figure module's own constants (a
callable caption, read by :meth:`FigureSpec.caption_text`), so the prose cannot drift from what
is plotted.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from importlib import import_module
from pathlib import Path

#: Every panel of the paper that must be reproduced.
PAPER_PANELS = ("1b", "1c", "2a", "2b", "2c", "3", "4")

#: The paper, by its bibliographic reference.
PAPER_REFERENCE = (
    'E. Gutman and Y. Or, "Simple model of a planar undulating magnetic microswimmer", '
    "Phys. Rev. E 90, 013012 (2014)"
)


def _maker(module: str) -> Callable[[Path, bool], list[Path]]:
    """``make(out, quick)`` of the figure module ``magswim.paper.figures.<module>``."""

    def make(out: Path, quick: bool) -> list[Path]:
        return import_module(f"magswim.paper.figures.{module}").make(out, quick=quick)

    make.__name__ = f"make_{module}"
    return make


@dataclass(frozen=True)
class FigureSpec:
    """One figure of the report.

    Attributes
    ----------
    key
        Identifier, also the step name and the figure module's name.
    panels
        The paper panels it draws.
    heading
        Its heading in the report (unique).
    make
        ``make(out_dir, quick) -> [paths]``: writes the figure.
    caption
        Its caption (Markdown with ``$latex$``), or a function of no arguments returning it.
    """

    key: str
    panels: tuple[str, ...]
    heading: str
    make: Callable[[Path, bool], list[Path]]
    caption: str | Callable[[], str]

    def caption_text(self) -> str:
        """The caption as text (a callable caption is called)."""
        return self.caption() if callable(self.caption) else self.caption


def _fig1_caption() -> str:
    from magswim.paper.figures.fig1 import fig1_groups, fig1_model

    m = fig1_model()
    s, f = m.swimmer, m.field
    g = fig1_groups()
    return (
        f"Simulated trajectory of the paper's example ($l={s.lengths[0]:g}$, "
        f"$k={s.stiffnesses[0]:g}$, $h_1={s.magnetizations[0]:g}$, "
        f"$h_2={s.magnetizations[1]:g}$, $b_x={f.b_x:g}$, $\\varepsilon={f.eps:g}$, "
        f"$\\omega={f.omega:g}$; $c_t={s.c_t:g}$), in the model's own units $l$ and $t_m$ "
        f"($\\alpha = {g.alpha:.3g}$, $\\omega t_m = {g.omega:.4g}$): the $\\theta$-$\\phi$ "
        "plane, the swimmer at a few instants (one row each) in the $x$-$y$ plane, and the "
        "path of link 1's centre."
    )


def _fig2_caption() -> str:
    from magswim.paper.figures.fig2 import EPS

    return (
        "Normalised displacement per cycle $X/(\\varepsilon^2 l)$ and speed "
        f"$V/(\\varepsilon^2 l/t_m)$ against $\\omega$ for $\\varepsilon = {EPS:g}$, exact "
        "(solid) and leading order (dashed)."
    )


def _fig3_exact_caption() -> str:
    from magswim.paper.figures.fig3_exact import EPS

    return (
        f"Fig. 3 from the exact periodic solutions at $\\varepsilon = {EPS:g}$ (beside the "
        "leading-order contour)."
    )


#: The figures of the paper, in the order of the report.
FIGURES: tuple[FigureSpec, ...] = (
    FigureSpec("fig1", ("1b", "1c"), "Fig. 1(b)-(c): trajectory", _maker("fig1"), _fig1_caption),
    FigureSpec(
        "fig2",
        ("2a", "2b"),
        "Fig. 2(a)-(b): displacement and speed against frequency",
        _maker("fig2"),
        _fig2_caption,
    ),
    FigureSpec(
        "fig2c",
        ("2c",),
        "Fig. 2(c): maximal speed, cases I and II",
        _maker("fig2c"),
        "Maximal speed $V(\\omega_v)/(\\varepsilon^2 l/t_m)$: case I against $\\alpha$, case II "
        "against $\\beta$.",
    ),
    FigureSpec(
        "fig3",
        ("3",),
        "Fig. 3: speed contour, leading order",
        _maker("fig3"),
        "Contour plot of $V(\\omega_v)/(\\varepsilon^2 l/t_m)$ in the $\\alpha$-$\\beta$ plane "
        "(case III), with the unstable region shaded.",
    ),
    FigureSpec(
        "fig3_exact",
        ("3",),
        "Fig. 3 (companion): speed contour, exact periodic solutions",
        _maker("fig3_exact"),
        _fig3_exact_caption,
    ),
    FigureSpec(
        "fig4",
        ("4",),
        "Fig. 4: pre-loaded spring",
        _maker("fig4"),
        "The pre-loaded linear spring across a free joint and its torque law, exact (solid) "
        "against the linearisation $-k\\phi$ (dashed).",
    ),
)


def registry_panels() -> set[str]:
    """Paper panels covered by :data:`FIGURES` (must equal :data:`PAPER_PANELS`)."""
    return {p for f in FIGURES for p in f.panels}


__all__ = ["FIGURES", "PAPER_PANELS", "PAPER_REFERENCE", "FigureSpec", "registry_panels"]
