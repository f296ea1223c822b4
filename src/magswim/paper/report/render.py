"""The report's text: ``report.md`` (mathematics as Unicode) and ``report.html`` (MathML).

:func:`build_markdown` assembles the sections from the steps' results (Markdown with ``$latex$``
spans); :func:`markdown_to_html` makes one standalone page of it. In the page

* every figure is shown at one scale: an image's width is its width in inches (from the PNG's
  resolution, or the width the step records) over :data:`COLUMN_INCHES`, as a percentage of the
  text column, so the 9 pt text of every figure (:data:`magswim.plotting.style.STYLE`) shows at
  the same size, whatever the figure's size in pixels;
* a wide table gets a fixed layout at the column's width, each column a share of it from the
  length of its cells (:func:`column_shares`), and long code wraps, so no table runs past the
  column and no column is squeezed to a word per line.
"""

from __future__ import annotations

import html
import re
from pathlib import Path

import markdown

from magswim.paper import mathtext
from magswim.paper.report import claims
from magswim.paper.report.engine import Context, StepResult, relative
from magswim.paper.report.provenance import Provenance, provenance
from magswim.paper.report.registry import FIGURES, PAPER_REFERENCE

#: Figure width [in] shown across the whole text column: the widest figure of the report
#: (Fig. 1, 10.5 in); narrower figures take their share of the column.
COLUMN_INCHES = 10.5
#: A table whose cells need at most this many characters per line (the sum over its columns of
#: the longest cell) keeps its natural width; a wider one is laid out at the column's width.
NATURAL_TABLE_CHARS = 100
#: Characters a column may claim for one unbreakable word (longer words wrap).
MAX_WORD_CHARS = 18
#: Characters of table text across the column (60 em of body text at the tables' 0.9 em, about
#: 0.55 em per character) and the characters each cell's padding takes.
COLUMN_CHARS = 120
PADDING_CHARS = 2

CSS = (
    "body{font-family:system-ui,sans-serif;max-width:60em;margin:2em auto;padding:0 1em;"
    "line-height:1.45}img{max-width:100%;height:auto;border:1px solid #ddd}"
    "table{border-collapse:collapse;margin:1em 0;font-size:0.9em}"
    "table.wide{width:100%;table-layout:fixed}"
    "td,th{border:1px solid #ccc;padding:0.25em 0.5em;vertical-align:top;"
    "overflow-wrap:anywhere}th{background:#f4f4f4}code{background:#f4f4f4;padding:0 0.2em}"
    "pre{background:#f7f7f7;padding:0.5em;overflow-x:auto}"
)


# ---------------------------------------------------------------------- Markdown
def _shift_headings(text: str, by: int) -> str:
    out = []
    fence = False
    for line in text.splitlines():
        if line.startswith("```"):
            fence = not fence
        if not fence and re.match(r"^#{1,5} ", line):
            line = "#" * by + line
        out.append(line)
    return "\n".join(out)


def _why(r: StepResult | None) -> str:
    return "**not run**" if r is None else f"**{str(r.status).upper()}: {r.message}**"


def _header(ctx: Context, total_seconds: float, prov: Provenance) -> list[str]:
    return [
        f"# magswim reproduction of {PAPER_REFERENCE}",
        "",
        f"- command: `{prov.command}` ({'quick' if ctx.quick else 'full'} resolution, "
        f"{total_seconds:.1f} s)",
        f"- magswim {prov.version}, commit {prov.commit}",
        f"- generated {prov.date}",
        "",
        "Every value below is computed by magswim; only the experimental data of Table I are "
        "transcribed (with their sources).",
        "",
    ]


def _status_section(ctx: Context) -> list[str]:
    lines = ["## Status", "", "| step | status | time [s] | notes |", "| --- | --- | --- | --- |"]
    for r in ctx.results.values():
        status = str(r.status) if r.ok else f"**{str(r.status).upper()}**"
        note = r.message.replace("|", "/").replace("\n", " ")
        lines.append(f"| {r.title} | {status} | {r.seconds:.1f} | {note} |")
    bad = [r for r in ctx.results.values() if not r.ok]
    lines.append("")
    if bad:
        lines.append(
            f"**Incomplete: {len(bad)} step(s) failed:** "
            + "; ".join(f"{r.key} ({r.status}: {r.message})" for r in bad)
        )
    else:
        lines.append("All steps completed.")
    return lines + [""]


def _figures_section(ctx: Context) -> list[str]:
    lines = ["## Figures", ""]
    for spec in FIGURES:
        r = ctx.results.get(spec.key)
        lines += [f"### {spec.heading}", ""]
        if r is None or not r.ok:
            lines += [_why(r), ""]
            continue
        for p in (p for p in r.files if p.suffix == ".png"):
            lines += [f"![{spec.heading}]({relative(p, ctx.out)})", ""]
        pdfs = ", ".join(
            f"[{p.name}]({relative(p, ctx.out)})" for p in r.files if p.suffix == ".pdf"
        )
        lines += [f"{spec.caption_text()} Vector versions: {pdfs}.", ""]
    return lines


def _section(ctx: Context, title: str, key: str, intro: str = "") -> list[str]:
    r = ctx.results.get(key)
    lines = [f"## {title}", ""]
    if intro:
        lines += [intro, ""]
    if r is not None and "markdown" in r.data:
        text = r.data["markdown"]
        lines += [_shift_headings(text, 2) if key == "errata" else text, ""]
    if r is None or not r.ok:
        lines += [_why(r), ""]
    return lines


def table1_intro() -> str:
    """The paragraph above Table I (``L/l`` and the printed bound from the code)."""
    from magswim.paper.bound_check import PRINTED_X_STAR_PER_L, body_length_in_links

    return (
        "Experimental data of Dreyfus et al. [4, 13] and Pak et al. [5] (packaged in "
        "`magswim/paper/data/experiments.csv` with sources); the model row is computed by "
        f"magswim ($L = {body_length_in_links()}l$). The model's $X^*$ is the supremum over all "
        "stable designs (approached as $\\omega_x \\to 0$; the paper's "
        f"{PRINTED_X_STAR_PER_L} is its case I value, in brackets); its $f_v$ is in units of "
        "$1/t_m$ (column $f_v t_m$), the experiments' in Hz. The last two columns give each "
        "experiment's fraction of the model's bound."
    )


def eps_caveat(eps_range: tuple[float, float]) -> str:
    """The caveat on the experiments' field ratios ``eps`` (their range as given)."""
    lo, hi = eps_range
    return (
        f"**Caveat: the experiments ran at $\\varepsilon = b_y/b_x \\approx {lo:.2f}$-"
        f"${hi:.2f}$, far from the small-$\\varepsilon$ limit of the theory.** The exact model "
        "(periodic orbits, max over $\\omega$) of the optimal designs at the experiments' "
        "$\\varepsilon$, beside the leading-order value:"
    )


def _table1_section(ctx: Context) -> list[str]:
    lines = _section(ctx, "Table I: experiments against the model", "table1", table1_intro())
    r = ctx.results.get("table1")
    if r is None:
        return lines
    for ref, info in r.data.get("references", {}).items():
        lines.append(f"- {ref} {info['citation']}")
    if "exact" in r.data:
        eps_range = r.data.get("eps_range") or claims.experiments_eps_range()
        lines += ["", eps_caveat(eps_range), "", r.data["exact"]]
    return lines + [""]


def _animation_section(ctx: Context) -> list[str]:
    lines = ["## Animation", ""]
    r = ctx.results.get("animation")
    if r is not None and r.ok:
        units = (
            f"; lengths in ${r.data['length_unit']}$, times in ${r.data['time_unit']}$"
            if "time_unit" in r.data
            else ""
        )
        lines += [
            f"![Animation of the Fig. 1 swimmer]({relative(r.files[0], ctx.out)})",
            "",
            "The paper's Fig. 1 swimmer from rest: the two links, the field vector "
            f"$B(t)$ and the trail of link 1's centre (supplementary movie{units}).",
        ]
    else:
        lines.append(_why(r))
    return lines + [""]


def build_markdown(ctx: Context, total_seconds: float, prov: Provenance | None = None) -> str:
    """The source of the report: Markdown with inline mathematics as ``$latex$`` spans
    (:func:`magswim.paper.mathtext.markdown_unicode` turns it into ``report.md``)."""
    prov = provenance("magswim reproduce") if prov is None else prov
    lines = _header(ctx, total_seconds, prov) + _status_section(ctx) + _figures_section(ctx)
    lines += _table1_section(ctx)
    lines += _section(ctx, "Displacement bound $X^*$ over all designs", "x_bound")
    lines += _section(
        ctx,
        "Numbers stated in the paper",
        "paper_numbers",
        "Each number the paper prints, beside the value magswim computes with its own "
        "functions (column *how*). *agrees* means the absolute difference is within half a "
        "unit of the last printed digit (or the stated tolerance for exact expressions); the "
        "difference is shown relative, or absolute where the printed value is 0.",
    )
    lines += _section(ctx, "Fig. 4 spring realising case III", "spring_design")
    lines += _section(ctx, "Errata", "errata")
    lines += _animation_section(ctx)
    return "\n".join(lines)


# ---------------------------------------------------------------------- HTML
def image_inches(path: Path, fallback: float | None = None) -> float | None:
    """Width [in] of the image at ``path``: pixels over the resolution stored in the file (PNG
    ``pHYs``), else ``fallback`` (e.g. a GIF, which stores none)."""
    from PIL import Image

    try:
        with Image.open(path) as im:
            dpi = im.info.get("dpi")
            width_px = im.size[0]
    except OSError:
        return fallback
    if dpi and dpi[0] > 0:
        return width_px / float(dpi[0])
    return fallback


def image_widths(ctx: Context) -> dict[str, float]:
    """Width [in] of every image the steps wrote, by its path relative to ``ctx.out``; a step
    may give the width of its images as ``data["width_in"]`` (used where the file has none)."""
    out = {}
    for r in ctx.results.values():
        for p in r.files:
            if p.suffix.lower() in (".png", ".gif", ".jpg", ".jpeg"):
                w = image_inches(p, r.data.get("width_in"))
                if w is not None:
                    out[relative(p, ctx.out)] = w
    return out


def _size_images(body: str, widths: dict[str, float]) -> str:
    """Give each ``<img>`` with a known width its share of the column (:data:`COLUMN_INCHES`)."""

    def sub(m: re.Match) -> str:
        src = html.unescape(m.group(2))
        if src not in widths:
            return m.group(0)
        share = min(100.0, 100.0 * widths[src] / COLUMN_INCHES)
        return f'{m.group(1)} style="width:{share:.1f}%"'

    return re.sub(r'(<img\b[^>]*?\bsrc="([^"]*)")', sub, body)


def _cell_texts(row_html: str) -> list[str]:
    cells = re.findall(r"<t[hd][^>]*>(.*?)</t[hd]>", row_html, flags=re.S)
    return [html.unescape(re.sub(r"<[^>]+>", "", c)).strip() for c in cells]


def column_shares(rows: list[list[str]]) -> list[float] | None:
    """Shares (summing to 1) of the columns of a table given its cell texts (header first), or
    ``None`` when the table fits at its natural width (:data:`NATURAL_TABLE_CHARS`).

    Each column first gets room for its longest word (up to :data:`MAX_WORD_CHARS`, plus the
    cell padding), so short values stay on one line; what is left of the column's
    :data:`COLUMN_CHARS` goes to the columns in proportion to the mean length of their cells
    beyond that, so long prose gets the room.
    """
    n = max((len(r) for r in rows), default=0)
    if n == 0:
        return None
    cols = [[r[j] if j < len(r) else "" for r in rows] for j in range(n)]
    if sum(max(len(c) for c in col) for col in cols) <= NATURAL_TABLE_CHARS:
        return None
    floors, extra = [], []
    for col in cols:
        word = max((len(w) for c in col for w in c.split()), default=1)
        floor = min(word, MAX_WORD_CHARS) + PADDING_CHARS
        floors.append(floor)
        extra.append(max(sum(len(c) for c in col) / len(col) + PADDING_CHARS - floor, 0.0))
    room = max(COLUMN_CHARS - sum(floors), 0.0)
    scale = min(1.0, room / sum(extra)) if sum(extra) > 0 else 0.0
    widths = [f + scale * e for f, e in zip(floors, extra, strict=True)]
    total = sum(widths)
    return [w / total for w in widths]


def _size_tables(body: str) -> str:
    """A wide table gets the class ``wide`` and a ``<colgroup>`` of :func:`column_shares`."""

    def sub(m: re.Match) -> str:
        inner = m.group(1)
        rows = [_cell_texts(r) for r in re.findall(r"<tr>(.*?)</tr>", inner, flags=re.S)]
        shares = column_shares(rows)
        if shares is None:
            return m.group(0)
        cols = "".join(f'<col style="width:{100 * s:.1f}%">' for s in shares)
        return f'<table class="wide"><colgroup>{cols}</colgroup>{inner}</table>'

    return re.sub(r"<table>(.*?)</table>", sub, body, flags=re.S)


def markdown_to_html(
    text: str, title: str = "magswim report", widths: dict[str, float] | None = None
) -> str:
    """A standalone HTML page from the report's Markdown source (python-markdown, with tables
    and fenced code); ``$latex$`` spans become MathML (rendered offline by the browser). Pipes
    escaped for GitHub tables (``\\|``) are shown as ``|``. ``widths`` maps image paths (as
    written in the Markdown) to their width in inches (:func:`image_widths`); wide tables get
    column widths (:func:`column_shares`)."""
    protected, spans = mathtext.protect(text)
    body = markdown.markdown(protected, extensions=["tables", "fenced_code"], output_format="html")
    body = _size_tables(body.replace("\\|", "|"))
    body = _size_images(body, widths or {})
    body = mathtext.restore_mathml(body, spans)
    return (
        f'<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f"<title>{html.escape(title)}</title>\n<style>{CSS}</style>\n</head>\n<body>\n"
        f"{body}\n</body>\n</html>\n"
    )


__all__ = [
    "COLUMN_INCHES",
    "CSS",
    "build_markdown",
    "column_shares",
    "eps_caveat",
    "image_inches",
    "image_widths",
    "markdown_to_html",
    "table1_intro",
]
