"""Mathematics in the report (magswim.paper.mathtext): Unicode for Markdown, MathML for HTML."""

import sympy as sp

from magswim.paper import mathtext


def test_unicode_of_the_subset_the_report_uses():
    assert mathtext.markdown_unicode("$\\varepsilon^2 l/t_m$ and $\\tilde{k}$") == "ε² l/tₘ and k̃"
    assert mathtext.to_unicode("\\frac{\\pi}{10}") == "π/10"
    assert mathtext.to_unicode("\\frac{a + b}{2}") == "(a + b)/2"
    assert mathtext.to_unicode("\\sqrt{2}") == "√2" and mathtext.to_unicode("x \\le y") == "x ≤ y"


def test_protect_and_restore_carry_spans_through():
    text, spans = mathtext.protect("a $x^2$ b $\\beta$")
    assert spans == ["x^2", "\\beta"] and "$" not in text
    page = mathtext.restore_mathml(f"<p>{text}</p>", spans)
    assert page.count("<math") == 2 and "<mi>&#x003B2;</mi>" in page  # beta, U+03B2


def test_sympy_math():
    k, b = sp.symbols("k_tilde b", positive=True)
    assert mathtext.sympy_math(k * b / 2, "k", {k: r"\tilde{k}"}) == "$k = \\frac{b \\tilde{k}}{2}$"
    assert mathtext.sympy_math(sp.Rational(3, 5)) == "$\\frac{3}{5}$"


def test_sympy_function_parentheses_without_inner_spaces():
    phi = sp.Symbol("phi")
    assert mathtext.to_unicode(sp.latex(sp.cos(phi))) == "cos(φ)"
    assert mathtext.sympy_math(2 - phi, order="rev-lex") == "$2 - \\phi$"
