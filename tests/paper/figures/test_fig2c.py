"""Content of the figure module fig2c, read from the matplotlib objects.

Expected coordinates come from independent sources: the optima from magswim's optimiser
(``leading_order_optimum``, itself checked against eqs. 9-10 in tests/design) and the closed form
``omega_v`` of eq. (10); the layout checks compare window extents after a draw.
"""

from __future__ import annotations

from figure_checks import (
    drawn,
    legend_inside,
    markers_at,
    overlapping_boxes,
)
from magswim import leading_order_optimum
from magswim.paper.figures import fig2c


def test_fig2c_content():
    fig = drawn(fig2c.plot(n=50))
    ax, top = fig.axes
    best1, best2 = leading_order_optimum("I"), leading_order_optimum("II")
    assert markers_at(ax, best1.alpha, best1.V_norm)
    assert markers_at(top, best2.beta, best2.V_norm)
    assert "alpha" in ax.get_xlabel() and "beta" in top.get_xlabel()
    assert legend_inside(ax)
    # only one set of vertical grid lines: the top axis draws none
    assert not any(g.get_visible() for g in top.get_xgridlines())
    assert any(g.get_visible() for g in ax.get_xgridlines())
    assert overlapping_boxes(fig) == []


def test_make_writes_png_and_pdf(tmp_path):
    paths = fig2c.make(tmp_path, quick=True)
    assert [p.suffix for p in paths] == [".png", ".pdf"]
    assert paths[1].read_bytes()[:5] == b"%PDF-"
    assert all(p.stat().st_size > 1000 for p in paths)
