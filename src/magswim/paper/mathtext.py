"""Mathematics in the report: LaTeX in ``$...$`` spans, shown as Unicode in Markdown and as
MathML in HTML (offline: MathML is rendered by the browser itself, no script, no network).

The report builder writes inline mathematics as ``$latex$``. :func:`markdown_unicode` turns each
span into readable Unicode (``$\\varepsilon^2 l/t_m$`` -> ``ε² l/tₘ``) for ``report.md``;
:func:`protect` / :func:`restore_mathml` carry the spans through python-markdown untouched and
replace them by MathML from :mod:`latex2mathml` for ``report.html``. SymPy expressions enter through
:func:`sympy_math` (``sympy.latex``).
"""

from __future__ import annotations

import re

#: An inline math span ``$...$`` (no newline inside).
MATH_RE = re.compile(r"\$([^$\n]+)\$")

_GREEK = {
    "alpha": "α",
    "beta": "β",
    "gamma": "γ",
    "delta": "δ",
    "varepsilon": "ε",
    "epsilon": "ε",
    "theta": "θ",
    "kappa": "κ",
    "lambda": "λ",
    "mu": "μ",
    "pi": "π",
    "phi": "φ",
    "varphi": "φ",
    "psi": "ψ",
    "Psi": "Ψ",
    "omega": "ω",
    "tau": "τ",
    "Delta": "Δ",
}
_SYMBOLS = {
    "cdot": "·",
    "times": "×",
    "to": "→",
    "rightarrow": "→",
    "le": "≤",
    "leq": "≤",
    "ge": "≥",
    "geq": "≥",
    "approx": "≈",
    "infty": "∞",
    "pm": "±",
    "sim": "~",
    "lim": "lim",
    "sup": "sup",
    "max": "max",
    "sin": "sin",
    "cos": "cos",
    "quad": "  ",
    ",": " ",
}
_SUP = str.maketrans("0123456789+-()n", "⁰¹²³⁴⁵⁶⁷⁸⁹⁺⁻⁽⁾ⁿ")
_SUB = str.maketrans("0123456789+-()aehklmnoprstvx", "₀₁₂₃₄₅₆₇₈₉₊₋₍₎ₐₑₕₖₗₘₙₒₚᵣₛₜᵥₓ")


def _group(s: str, i: int) -> tuple[str, int]:
    """The argument at ``s[i]``: a ``{...}`` group or one character; returns (text, end)."""
    if i < len(s) and s[i] == "{":
        depth = 0
        for j in range(i, len(s)):
            depth += {"{": 1, "}": -1}.get(s[j], 0)
            if depth == 0:
                return s[i + 1 : j], j + 1
        return s[i + 1 :], len(s)
    return (s[i], i + 1) if i < len(s) else ("", i)


def _script(text: str, table: dict, marker: str) -> str:
    uni = to_unicode(text)
    if uni in ("*", "'", "′"):
        return uni
    mapped = uni.translate(table)
    if all(c != o or c in " " for c, o in zip(mapped, uni, strict=True)) or len(uni) == 0:
        return mapped
    return f"{marker}({uni})" if len(uni) > 1 else f"{marker}{uni}"


def to_unicode(latex: str) -> str:
    """Readable Unicode for the subset of LaTeX the report uses (Greek letters, ``^``, ``_``,
    ``\\frac``, ``\\sqrt``, ``\\tilde``, ``\\left``/``\\right``, relations)."""
    out: list[str] = []
    i = 0
    s = latex
    while i < len(s):
        c = s[i]
        if c == "\\":
            m = re.match(r"\\([A-Za-z]+|.)", s[i:])
            name = m.group(1)
            i += len(m.group(0))
            if name == "frac":
                a, i = _group(s, i)
                b, i = _group(s, i)
                ua, ub = to_unicode(a), to_unicode(b)
                wrap = lambda t: t if re.fullmatch(r"[\w.²³⁰-⁹]+", t) else f"({t})"  # noqa: E731
                out.append(f"{wrap(ua)}/{wrap(ub)}")
            elif name == "sqrt":
                a, i = _group(s, i)
                ua = to_unicode(a)
                out.append(f"√{ua}" if len(ua) == 1 else f"√({ua})")
            elif name in ("tilde", "hat", "bar"):
                a, i = _group(s, i)
                mark = {"tilde": "\u0303", "hat": "\u0302", "bar": "\u0304"}[name]
                out.append(to_unicode(a) + mark)
            elif name in ("left", "right", "mathrm", "operatorname", "text", "mathit"):
                if name in ("mathrm", "operatorname", "text", "mathit"):
                    a, i = _group(s, i)
                    out.append(a)
            elif name in _GREEK:
                out.append(_GREEK[name])
            elif name in _SYMBOLS:
                out.append(_SYMBOLS[name])
            else:
                out.append(name)
        elif c in "^_":
            a, i = _group(s, i + 1)
            out.append(_script(a, _SUP if c == "^" else _SUB, c))
        elif c in "{}":
            i += 1
        else:
            out.append(c)
            i += 1
    text = re.sub(r" {2,}", " ", "".join(out))
    return re.sub(r"\( ", "(", re.sub(r" \)", ")", text))  # SymPy's "\\left(\\phi \\right)"


def markdown_unicode(text: str) -> str:
    """``text`` with every ``$latex$`` span replaced by its Unicode form."""
    return MATH_RE.sub(lambda m: to_unicode(m.group(1)), text)


def protect(text: str) -> tuple[str, list[str]]:
    """Replace each math span by a token python-markdown leaves alone; returns the spans."""
    spans: list[str] = []

    def sub(m: re.Match) -> str:
        spans.append(m.group(1))
        return f"MATHSPAN{len(spans) - 1}END"

    return MATH_RE.sub(sub, text), spans


def restore_mathml(html_text: str, spans: list[str]) -> str:
    """Put the spans back into the HTML as MathML (:func:`latex2mathml.converter.convert`)."""
    from latex2mathml.converter import convert

    return re.sub(r"MATHSPAN(\d+)END", lambda m: convert(spans[int(m.group(1))]), html_text)


def sympy_math(
    expr, lhs: str = "", symbol_names: dict | None = None, order: str | None = None
) -> str:
    """A SymPy expression as a ``$...$`` span (``sympy.latex``), optionally ``lhs = expr``;
    ``symbol_names`` maps symbols to their LaTeX (``{k_tilde: r"\\tilde{k}"}``); ``order`` is
    ``sympy.latex``'s term order (``"rev-lex"``: constants and lower powers first)."""
    import sympy as sp

    body = sp.latex(expr, symbol_names=symbol_names or {}, order=order)
    return f"${lhs} = {body}$" if lhs else f"${body}$"


__all__ = [
    "MATH_RE",
    "markdown_unicode",
    "protect",
    "restore_mathml",
    "sympy_math",
    "to_unicode",
]
