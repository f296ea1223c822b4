"""The steps of ``magswim reproduce`` (:data:`STEPS`): each writes its files into the output
directory and leaves its section of the report in ``result.data["markdown"]``.

Every value in the prose is computed: numbers by magswim's functions, closed forms by SymPy
(:mod:`magswim.paper.report.claims`); only the experimental data of Table I are transcribed.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Callable
from importlib import resources
from pathlib import Path

from magswim.paper import mathtext
from magswim.paper.report import claims
from magswim.paper.report.engine import Context, Step, StepResult
from magswim.paper.report.registry import FIGURES, FigureSpec
from magswim.parameters.quantities import OUTPUT_SCHEMA_VERSION


def figure_step(spec: FigureSpec) -> Callable[[Context, StepResult], None]:
    """The step that makes the figure ``spec`` under ``out/figures`` and checks its files."""

    def run(ctx: Context, res: StepResult) -> None:
        paths = [Path(p) for p in spec.make(ctx.out / "figures", ctx.quick)]
        absent = [str(p) for p in paths if not p.exists()]
        if not paths or absent:
            raise RuntimeError(f"figure {spec.key} did not write {absent or 'files'}")
        res.files = paths

    return run


# ---------------------------------------------------------------------- Table I
def experiments_exact(quick: bool) -> str:
    """Markdown: the exact max over omega of X/(eps^2 L) of the case I and III optimal designs at
    each experiment's eps, beside the leading order (small-eps) value."""
    from magswim.design.optimum import leading_order_optimum
    from magswim.paper.bound_check import body_length_in_links, exact_max_over_omega
    from magswim.paper.table_one import load_experiments

    links = body_length_in_links()
    designs = [(c, leading_order_optimum(c)) for c in ("I", "III")]
    lines = [
        "| experiment | $\\varepsilon$ | design | $(\\alpha, \\beta)$ | exact max "
        "$X/(\\varepsilon^2 L)$ | at $\\omega t_m$ | leading order (small $\\varepsilon$) |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for e in load_experiments():
        for case, d in designs:
            p = exact_max_over_omega(d.alpha, d.beta, e.eps, tol=1e-3 if quick else 1e-4)
            lines.append(
                f"| {e.name} | {e.eps:.2f} | case {case} | ({d.alpha:.3f}, {d.beta:.3f}) | "
                f"{p.X_exact / links:.3f} ({p.status}) | {p.omega:.3f} | "
                f"{p.X_leading / links:.3f} |"
            )
    return "\n".join(lines)


def table1(ctx: Context, res: StepResult) -> None:
    """Table I as ``table1.md`` and ``table1.csv``, the references, and the exact model at the
    experiments' ``eps``."""
    from magswim.paper.table_one import comparison_table, load_sources

    table = comparison_table()
    md = ctx.out / "table1.md"
    md.write_text(table.to_markdown() + "\n", encoding="utf-8")
    path = ctx.out / "table1.csv"
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=list(table.HEADER))
        w.writeheader()
        w.writerows(table.as_records())
    res.files = [md, path]
    res.data = {
        "markdown": table.to_markdown(),
        "references": load_sources()["references"],
        "exact": experiments_exact(ctx.quick),
        "eps_range": claims.experiments_eps_range(),
    }


# ---------------------------------------------------------------------- the X* bound
def bound_prose(sup, wide, printed: float) -> str:
    """The paragraph on the supremum of ``X/(eps^2 L)``: ``sup`` and ``wide`` are the
    :class:`~magswim.paper.bound_check.Supremum` for ``|beta| <= 1`` and unrestricted ``beta``;
    every closed form comes from :func:`~magswim.paper.report.claims.bound_claims`."""
    c = claims.bound_claims()
    lo, hi = (claims.latex(b) for b in c.crossings)
    links = c.links
    return (
        f"The paper prints $X^* \\approx {printed}\\,\\varepsilon^2 L$ as the model's upper "
        "bound (Table I). That is the case I limit "
        f"$\\alpha \\to 0$, $\\beta = 0$: ${sup.case_I / links:.4f}$ per $L$ "
        f"(${claims.latex(c.case_I_per_L)}$). Over the whole stable region with $|\\beta| \\le 1$ "
        "(grid and optimiser over $(\\alpha, \\beta)$, closed form "
        f"$B(\\beta) = {c.bound_latex}$ on the boundary $D \\to 0$) the supremum of "
        f"$X(\\omega_x)/(\\varepsilon^2 L)$ is **{sup.per_L:.4f}** "
        f"(${claims.latex(c.sup_per_L)}$ at $\\beta = {claims.latex(c.sup_beta)}$, grid maximum "
        f"{sup.grid_max / links:.4f}), approached, not attained, as $D \\to 0^+$ at "
        f"$(\\alpha, \\beta) \\to ({sup.alpha:.3f}, {sup.beta:.4f})$, where $\\omega_x \\to 0$ "
        "(the same non-physical limit as the paper's case I). "
        f"With $\\beta$ unrestricted the supremum of $|X|$ is {wide.per_L:.4f} again, at "
        f"$(\\alpha, \\beta) \\to ({wide.alpha:.2f}, {wide.beta:.3f})$ (swimming backwards, "
        f"$X < 0$). The paper's value bounds only the designs with $\\beta \\le {lo}$ or "
        f"$\\beta \\ge {hi}$ ($B(\\beta) \\le {claims.latex(c.case_I)}$ there)."
    )


def bound(ctx: Context, res: StepResult) -> None:
    """The supremum of the displacement over all designs, and the exact model near it."""
    from magswim.paper.bound_check import (
        PRINTED_X_STAR_PER_L,
        body_length_in_links,
        exact_check,
        leading_order_supremum,
    )

    sup = leading_order_supremum()
    wide = leading_order_supremum(beta_max=20.0)
    pts = exact_check(eps=0.4, D_values=(1.0, 0.3))
    links = body_length_in_links()
    lines = [
        bound_prose(sup, wide, PRINTED_X_STAR_PER_L),
        "",
        f"Exact periodic solutions at $\\varepsilon = {pts[0].eps:g}$ (max over $\\omega$):",
        "",
        "| $(\\alpha, \\beta)$ | exact $X/(\\varepsilon^2 L)$ | at $\\omega t_m$ | leading order | "
        "status |",
        "| --- | --- | --- | --- | --- |",
    ]
    for p in pts:
        lines.append(
            f"| ({p.alpha:.3f}, {p.beta:.4f}) | {p.X_exact / links:.4f} | {p.omega:.4f} | "
            f"{p.X_leading / links:.4f} | {p.status} |"
        )
    best = max(pts, key=lambda p: p.X_exact)
    lines += [
        "",
        f"The exact model exceeds the paper's {PRINTED_X_STAR_PER_L} per $L$ as well: "
        f"{best.X_exact / links:.4f} at $(\\alpha, \\beta) = ({best.alpha:.3f}, {best.beta:.4f})$.",
    ]
    res.data = {"markdown": "\n".join(lines), "sup_per_L": sup.per_L}
    res.message = f"sup X*/(eps^2 L) = {sup.per_L:.4f} (printed {PRINTED_X_STAR_PER_L})"


# ---------------------------------------------------------------------- numbers of the paper
def numbers(ctx: Context, res: StepResult) -> None:
    """Every number the paper prints beside magswim's value: ``paper_numbers.md/.csv/.json``."""
    from magswim.paper.numbers import Verdict, evaluate_all, to_csv, to_markdown

    rows = evaluate_all()
    md = ctx.out / "paper_numbers.md"
    md.write_text(to_markdown(rows) + "\n", encoding="utf-8")
    path_csv = ctx.out / "paper_numbers.csv"
    path_csv.write_text(to_csv(rows), encoding="utf-8")
    path_json = ctx.out / "paper_numbers.json"
    doc = {"schema_version": OUTPUT_SCHEMA_VERSION, "command": "reproduce",
           "numbers": [r.as_dict() for r in rows]}  # fmt: skip
    path_json.write_text(json.dumps(doc, indent=2), encoding="utf-8")
    res.files = [md, path_csv, path_json]
    counts = {str(v): sum(r.status is v for r in rows) for v in Verdict}
    res.data = {"markdown": to_markdown(rows), "counts": counts}
    res.message = ", ".join(f"{v} {k}" for k, v in counts.items() if v)
    if counts[str(Verdict.FAILED)]:
        raise RuntimeError(f"paper numbers failed to compute ({res.message})")


# ---------------------------------------------------------------------- the Fig. 4 spring
def spring_prose(law, d0) -> list[str]:
    """The derived spring law and the case III spring ``d0``
    (:class:`~magswim.design.spring.CaseIIISpringDesign`), as Markdown lines."""
    phi, k_tilde, l0, b = law.symbols
    names = {k_tilde: r"\tilde{k}", l0: "l_0"}
    free, _ = claims.spring_free_length()
    energy = mathtext.sympy_math(law.energy, r"U(\phi)", names)
    return [
        f"Effective stiffness of the pre-loaded spring, derived with SymPy from {energy}:",
        "",
        f"- {mathtext.sympy_math(law.effective_stiffness, 'k', names)} (paper: "
        f"{mathtext.sympy_math(law.paper_stiffness, '', names, order='rev-lex')}; "
        f"{'agrees' if law.matches_paper else 'DIFFERS'})",
        f"- $\\tau(\\phi) = -k\\phi + c_3 \\phi^3 + O(\\phi^5)$ with $c_3 = $ "
        f"{mathtext.sympy_math(law.cubic_coefficient, '', names)}",
        "",
        f"Case III optimum (magswim.design.leading_order_optimum): $\\alpha$ = "
        f"{d0.optimum.alpha:.4f}, $\\beta$ = {d0.optimum.beta:.4f}, $\\omega_v$ = "
        f"{d0.optimum.omega:.4f}/$t_m$. With $b$ = {d0.spring.b:g} $l$ and $\\tilde{{k}}$ = "
        f"{d0.spring.k_tilde:g} $b_x h_2/l^2$ ($\\kappa = \\tilde{{k}} b^2/(b_x h_2)$ = "
        f"{d0.kappa:g}; at least {d0.kappa_min:.4f} is needed), the free length is "
        f"**$l_0/b$ = {d0.l0_over_b:.4f}** ($l_0$ = {d0.spring.l0:.4f} $l$; "
        f"$l_0/b = {claims.latex(free)}$), a spring stretched at $\\phi = 0$ "
        f"(pre-tension {d0.spring.pretension:.4f} $b_x h_2/l$).",
    ]


def spring_table(designs) -> list[str]:
    """The simulated speed with the nonlinear and the linear spring, one row per ``eps``."""
    lines = [
        "| $\\varepsilon$ | $V/(\\varepsilon^2 l/t_m)$, nonlinear spring | linear spring, same $k$ "
        "| relative difference | max $|\\phi|$ [rad] |",
        "| --- | --- | --- | --- | --- |",
    ]
    for d in designs:
        s = d.simulation
        lines.append(
            f"| {s.eps:g} | {s.V_norm_nonlinear:.6f} | {s.V_norm_linear:.6f} | "
            f"{s.relative_difference:.2e} | {s.max_abs_phi:.3f} |"
        )
    return lines


def spring(ctx: Context, res: StepResult) -> None:
    """The Fig. 4 spring realising case III: ``spring_design.md``."""
    from magswim.design.spring import case_iii_spring_design, derive_spring_law

    law = derive_spring_law()
    eps_list = (0.4,) if ctx.quick else (0.4, 0.2, 0.1)
    designs = [case_iii_spring_design(eps=e) for e in eps_list]
    d0 = designs[0]
    lines = spring_prose(law, d0) + [""] + spring_table(designs)
    if d0.optimum.eps == 0:
        lines += [
            "",
            f"Leading-order theory at this design: $V/(\\varepsilon^2 l/t_m)$ = "
            f"{d0.optimum.V_norm:.6f} (eq. 8); the simulated speeds approach it as "
            "$\\varepsilon \\to 0$. At this optimum $dV/d\\alpha = 0$, so the spring's $\\phi^3$ "
            "term changes $V$ only at relative $O(\\varepsilon^4)$.",
        ]
    text = "\n".join(lines)
    path = ctx.out / "spring_design.md"
    path.write_text(mathtext.markdown_unicode(text) + "\n", encoding="utf-8")
    res.files = [path]
    res.data = {
        "markdown": text,
        "l0_over_b": d0.l0_over_b,
        "V_norm_nonlinear": d0.simulation.V_norm_nonlinear,
        "V_norm_linear": d0.simulation.V_norm_linear,
    }
    res.message = (
        f"l0/b = {d0.l0_over_b:.4f}, V/(eps^2 l/t_m) = {d0.simulation.V_norm_nonlinear:.4f}"
    )


# ---------------------------------------------------------------------- animation, errata
def animation(ctx: Context, res: StepResult) -> None:
    """``movie.gif``: the Fig. 1 swimmer in the model's units (``l``, ``t_m``), as
    ``magswim animate`` draws a dimensionless run."""
    from magswim.paper.figures.fig1 import fig1_dimensionless_model
    from magswim.plotting.animation import FIGSIZE, write_movie

    # quick: one period, small; full: the animation's defaults (8 periods, 16 s, 800 x 500 px)
    small = dict(periods=1.0, frames_per_period=8, dpi=70) if ctx.quick else {}
    movie = write_movie(
        fig1_dimensionless_model(),
        ctx.out / "movie.gif",
        time_unit="t_m",
        length_unit="l",
        **small,
    )
    res.files = [movie.path]
    res.message = (
        f"{movie.frames} frames at {movie.fps} fps = {movie.duration:.1f} s movie, "
        f"{movie.size[0]} x {movie.size[1]} px"
    )
    # a GIF stores no resolution: its width [in] for the report's page
    res.data = {"time_unit": "t_m", "length_unit": "l", "width_in": FIGSIZE[0]}


def default_errata() -> str:
    """The errata shipped with magswim (``magswim/paper/data/errata.md``), as Markdown."""
    return resources.files("magswim.paper").joinpath("data", "errata.md").read_text("utf-8")


def errata(ctx: Context, res: StepResult) -> None:
    """The errata (``ctx.errata`` or the packaged file), copied as ``paper-errata.md``."""
    text = default_errata() if ctx.errata is None else ctx.errata.read_text(encoding="utf-8")
    dst = ctx.out / "paper-errata.md"
    dst.write_text(text, encoding="utf-8")
    res.files = [dst]
    res.data = {"markdown": text}


#: Every step of the reproduction, in order (the report is written last).
STEPS: tuple[Step, ...] = (
    *(Step(f.key, f"figure {', '.join(f.panels)} ({f.key})", figure_step(f)) for f in FIGURES),
    Step("table1", "Table I (experiments vs model)", table1),
    Step("x_bound", "X* bound over all designs", bound),
    Step("paper_numbers", "numbers of the paper vs magswim", numbers),
    Step("spring_design", "Fig. 4 spring for case III", spring),
    Step("errata", "errata of the paper", errata),
    Step("animation", "animation movie.gif", animation),
)


__all__ = [
    "STEPS",
    "animation",
    "bound",
    "bound_prose",
    "default_errata",
    "errata",
    "experiments_exact",
    "figure_step",
    "numbers",
    "spring",
    "spring_prose",
    "spring_table",
    "table1",
]
