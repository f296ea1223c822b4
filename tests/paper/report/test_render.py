"""The report's Markdown and HTML (magswim.paper.report.render)."""

import re

import pytest

from magswim.paper.report import engine, render
from magswim.plotting.style import new_figure, save


def test_markdown_to_html_subset():
    page = render.markdown_to_html(
        "# T\n\npara with `a<b` and **bold**\n\n| h1 | h2 |\n| --- | --- |\n| 1 | x*y |\n\n"
        "- item\n\n```\ncode <x>\n```\n"
    )
    assert "<h1>T</h1>" in page and "<code>a&lt;b</code>" in page
    assert "<strong>bold</strong>" in page and "<th>h1</th>" in page and "<td>x*y</td>" in page
    assert "<li>item</li>" in page and "code &lt;x&gt;" in page
    # a narrow table keeps its natural width
    assert "<table>" in page and "colgroup" not in page


def test_markdown_table_with_escaped_pipes():
    page = render.markdown_to_html("| a | b |\n| --- | --- |\n| `\\|h1\\| <= 1` | x |\n")
    assert page.count("<td>") == 2 and "|h1| &lt;= 1" in page


def test_math_becomes_mathml():
    page = render.markdown_to_html("speed $V/(\\varepsilon^2 l)$ in a `code_span`")
    assert "<math" in page and "<mi>V</mi>" in page and "<code>code_span</code>" in page


def test_column_shares_give_prose_room_and_keep_words_whole():
    long = "word " * 150
    rows = [["#", "where", "derived", "status"], ["5", "Table I", long, "agrees"]]
    shares = render.column_shares(rows)
    assert sum(shares) == pytest.approx(1.0)
    # the prose column is the widest; every column has room for its longest word (+ padding)
    # out of the column's COLUMN_CHARS
    assert max(range(4), key=shares.__getitem__) == 2
    for j, col in enumerate(zip(*rows, strict=True)):
        word = max(len(w) for c in col for w in c.split())
        assert shares[j] * render.COLUMN_CHARS >= min(word, render.MAX_WORD_CHARS) + 1
    # a table that fits at its natural width is left alone
    assert render.column_shares([["a", "b"], ["1", "2"]]) is None
    assert render.column_shares([]) is None


def test_wide_table_gets_fixed_layout_and_column_widths():
    cells = " | ".join("x" * 30 for _ in range(4))
    page = render.markdown_to_html(f"| a | b | c | d |\n| --- | --- | --- | --- |\n| {cells} |\n")
    (table,) = re.findall(r"<table[^>]*>.*?</table>", page, flags=re.S)
    assert table.startswith('<table class="wide"><colgroup>')
    widths = [float(w) for w in re.findall(r'<col style="width:([\d.]+)%">', table)]
    assert len(widths) == 4 and sum(widths) == pytest.approx(100, abs=0.5)
    assert widths == pytest.approx([25.0] * 4, abs=0.1)  # equal content, equal shares


def test_images_get_their_share_of_the_column(tmp_path):
    # two figures 3.4 in and 6.8 in wide: shown at 3.4/COLUMN_INCHES and twice that
    paths = []
    for w in (3.4, 6.8):
        fig, _ = new_figure(width=w, height=2.0)
        paths += save(fig, tmp_path / f"f{w}.png", pdf=False)
    assert render.image_inches(paths[0]) == pytest.approx(3.4, rel=1e-3)
    res = engine.StepResult("figs", "figs", files=paths)
    ctx = engine.Context(tmp_path, True, None, {"figs": res})
    widths = render.image_widths(ctx)
    md = "\n\n".join(f"![f]({p.name})" for p in paths) + "\n\n![gif](movie.gif)"
    page = render.markdown_to_html(md, widths=widths)
    pct = [float(v) for v in re.findall(r'style="width:([\d.]+)%"', page)]
    assert pct == pytest.approx(
        [100 * 3.4 / render.COLUMN_INCHES, 100 * 6.8 / render.COLUMN_INCHES], abs=0.05
    )
    assert '<img alt="gif" src="movie.gif" />' in page or 'src="movie.gif">' in page


def test_image_inches_falls_back_without_resolution(tmp_path):
    from PIL import Image

    p = tmp_path / "a.gif"
    Image.new("P", (80, 50)).save(p)
    assert render.image_inches(p, 8.0) == 8.0
    assert render.image_inches(tmp_path / "missing.png", 1.5) == 1.5


def test_eps_caveat_and_table1_intro_state_the_computed_values():
    text = render.eps_caveat((1.0526, 1.1573))
    assert "1.05" in text and "1.16" in text
    # L = 2l: two links of length l (magswim.Swimmer.two_link); 0.31: the printed bound
    intro = render.table1_intro()
    assert "$L = 2l$" in intro and "0.31" in intro


def test_build_markdown_marks_steps_not_run(tmp_path):
    ctx = engine.Context(tmp_path, True, None)
    md = render.build_markdown(ctx, 1.0, render.Provenance("v", "c", "d", "cmd"))
    assert md.count("**not run**") >= len(render.FIGURES)
    assert "- magswim v, commit c" in md and "`cmd`" in md
