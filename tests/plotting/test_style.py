"""The common figure style (magswim.plotting.style)."""

import matplotlib.pyplot as plt
from PIL import Image

from magswim.plotting import style


def test_new_figure_has_the_size_and_style():
    fig, axes = style.new_figure(2, 3, width=5.0, height=4.0)
    assert axes.shape == (3, 2)
    assert tuple(fig.get_size_inches()) == (5.0, 4.0)
    assert fig.get_layout_engine() is not None  # constrained layout from STYLE
    plt.close(fig)


def test_save_writes_png_at_the_style_resolution_and_a_pdf(tmp_path):
    fig, _ = style.new_figure(width=3.4, height=2.6)
    paths = style.save(fig, tmp_path / "sub" / "f.svg")
    assert paths == [tmp_path / "sub" / "f.png", tmp_path / "sub" / "f.pdf"]
    assert paths[1].read_bytes()[:5] == b"%PDF-"
    with Image.open(paths[0]) as im:
        # the report sizes images from this: pixels / stored resolution = the figure's inches
        dpi = style.STYLE["savefig.dpi"]
        assert im.size == (round(3.4 * dpi), round(2.6 * dpi))
        assert round(im.info["dpi"][0]) == dpi
    assert style.save(*style.new_figure()[:1], tmp_path / "g.png", pdf=False) == [
        tmp_path / "g.png"
    ]


def test_style_context_sets_and_restores_rcparams():
    before = plt.rcParams["font.size"]
    with style.style():
        assert plt.rcParams["font.size"] == style.STYLE["font.size"]
        assert plt.rcParams["axes.prop_cycle"].by_key()["color"] == style.COLORS
    assert plt.rcParams["font.size"] == before
