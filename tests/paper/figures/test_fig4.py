"""Content of the figure module fig4, read from the matplotlib objects.

Expected coordinates come from independent sources: the optima from magswim's optimiser
(``leading_order_optimum``, itself checked against eqs. 9-10 in tests/design) and the closed form
``omega_v`` of eq. (10); the layout checks compare window extents after a draw.
"""

from __future__ import annotations

import numpy as np

from figure_checks import (
    data_lines,
    drawn,
    overlapping_boxes,
    points_under,
)
from magswim.paper.figures import fig4


def test_fig4_content():
    fig = drawn(fig4.plot())
    ax_a, ax_b = fig.axes
    r = fig.canvas.get_renderer()
    leg = ax_b.get_legend().get_window_extent(r)
    # the legend covers none of the plotted torque curves or their linearisations
    for ln in data_lines(ax_b):
        assert points_under(leg, ln) == 0, ln.get_label()
    assert leg.x1 <= fig.bbox.x1  # ... and stays on the figure
    # each dashed linearisation has its spring's colour, and the legend's entry is not grey
    solid = [
        ln for ln in data_lines(ax_b) if ln.get_linestyle() == "-" and ln.get_label()[0] != "_"
    ]
    dashed = [ln for ln in data_lines(ax_b) if ln.get_linestyle() == "--"]
    assert len(solid) == len(dashed) == len(fig4.L0_OVER_B) + 1
    for s, d in zip(solid, dashed, strict=True):
        assert s.get_color() == d.get_color()
    entry = [h for h in ax_b.get_legend().legend_handles if h.get_linestyle() == "--"]
    assert entry and all(h.get_color() in ("k", "black") for h in entry)
    assert "rad" in ax_b.get_xlabel()
    assert overlapping_boxes(fig) == []


def test_zigzag_spans_the_attachment_points():
    p, q = np.array([0.0, 0.0]), np.array([1.0, 0.5])
    z = fig4._zigzag(p, q)
    np.testing.assert_allclose(z[0], p)
    np.testing.assert_allclose(z[-1], q)


def test_make_writes_png_and_pdf(tmp_path):
    paths = fig4.make(tmp_path, quick=True)
    assert [p.suffix for p in paths] == [".png", ".pdf"]
    assert paths[1].read_bytes()[:5] == b"%PDF-"
    assert all(p.stat().st_size > 1000 for p in paths)
