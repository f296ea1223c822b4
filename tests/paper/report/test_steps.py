"""The steps of ``magswim reproduce`` (magswim.paper.report.steps), one at a time."""

from pathlib import Path

import pytest
import sympy as sp

from magswim.paper.bound_check import Supremum
from magswim.paper.report import claims, engine, steps


def _run(fn, tmp_path, **kw):
    ctx = engine.Context(tmp_path, True, None, **kw)
    res = engine.StepResult("k", "k")
    fn(ctx, res)
    return res


def _sup(value, beta, alpha=-4.0):
    return Supremum(value, alpha, beta, 1e-12, 1e-6, value - 1e-5, alpha, beta, 0.6283, 1.0)


def test_bound_prose_states_what_claims_computes(monkeypatch):
    # the closed forms in the prose are those of claims.bound_claims: a different derivation
    # (here a fake one) shows in the text, so none of them is typed in
    b = sp.Symbol("beta", real=True)
    fake = claims.BoundClaims(
        b, 7 * (1 - b), 3, sp.Integer(7), sp.Integer(9), sp.Rational(1, 7),
        (sp.Rational(-1, 2), sp.Rational(2, 9)), True,
    )  # fmt: skip
    monkeypatch.setattr(claims, "bound_claims", lambda: fake)
    text = steps.bound_prose(_sup(0.9, 0.2), _sup(0.9, 3.0), 0.31)
    assert "$\\frac{7}{3}$" in text and "$\\frac{9}{4}$" not in text
    assert "$\\frac{9}{3}$" not in text and "$3$ at $\\beta = \\frac{1}{7}$" in text
    assert "\\beta \\le - \\frac{1}{2}" in text and "\\beta \\ge \\frac{2}{9}" in text
    assert "B(\\beta) = " in text and "0.3000" in text  # 0.9/3 per L


def test_bound_prose_with_the_derivation():
    sup = _sup(3.14159265 / 4, 1 / 3)
    text = steps.bound_prose(sup, sup, 0.31)
    # pi/10 = (pi/5)/2, pi/8 = (pi/4)/2, 3/5: independent, by hand from B(beta) in
    # bound_check's docstring (pi(1 - b^2)/(5b^2 - 6b + 5) = pi/5 at b = 0 and b = 3/5)
    for s in ("\\frac{\\pi}{10}", "\\frac{\\pi}{8}", "\\beta \\ge \\frac{3}{5}", "\\beta \\le 0"):
        assert s in text, s


def test_figure_step_fails_when_files_are_missing(tmp_path):
    from magswim.paper.report.registry import FigureSpec

    spec = FigureSpec("f", ("9",), "F", lambda out, quick: [Path(out) / "none.png"], "c")
    with pytest.raises(RuntimeError, match="did not write"):
        _run(steps.figure_step(spec), tmp_path)


def test_animation_is_in_the_models_units(tmp_path):
    res = _run(steps.animation, tmp_path)
    assert res.files == [tmp_path / "movie.gif"] and res.files[0].stat().st_size > 1000
    assert res.data["time_unit"] == "t_m" and res.data["length_unit"] == "l"
    from magswim.plotting.animation_settings import FIGSIZE

    assert res.data["width_in"] == FIGSIZE[0]


def test_errata_step_copies_the_file(tmp_path):
    src = tmp_path / "e.md"
    src.write_text("# E\n\nprinted 1, derived 2\n")
    ctx = engine.Context(tmp_path / "o", True, src)
    ctx.out.mkdir()
    res = engine.StepResult("errata", "errata")
    steps.errata(ctx, res)
    assert (ctx.out / "paper-errata.md").read_text() == src.read_text()
    assert res.data["markdown"] == src.read_text()
    assert "# Paper errata" in steps.default_errata()


def test_spring_prose_free_length_from_the_derivation(tmp_path):
    res = _run(steps.spring, tmp_path)
    text = res.data["markdown"]
    # l0/b = 2 + alpha/(8 kappa): magswim.design.spring.l0_over_b_for_alpha, by hand
    assert "$l_0/b = 2 + \\frac{\\alpha}{8 \\kappa}$" in text
    assert "agrees" in text and (tmp_path / "spring_design.md").exists()


def test_steps_are_unique_and_complete():
    keys = [s.key for s in steps.STEPS]
    assert len(keys) == len(set(keys))
    for needed in ("table1", "x_bound", "paper_numbers", "spring_design", "errata", "animation"):
        assert needed in keys
