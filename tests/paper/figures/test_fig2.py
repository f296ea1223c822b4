"""Content of the figure module fig2, read from the matplotlib objects.

Expected coordinates come from independent sources: the optima from magswim's optimiser
(``leading_order_optimum``, itself checked against eqs. 9-10 in tests/design) and the closed form
``omega_v`` of eq. (10); the layout checks compare window extents after a draw.
"""

from __future__ import annotations

import numpy as np
import pytest

from figure_checks import (
    boxes_overlap,
    data_lines,
    drawn,
    drawn_extent,
    inside,
    legend_inside,
    overlapping_boxes,
    points_under,
    texts,
)
from magswim.paper.figures import fig2


@pytest.fixture(scope="module")
def fig2_curves():
    return fig2.curves(n=15)


def test_fig2_exact_below_leading_order(fig2_curves):
    # the paper: the leading order slightly over-estimates the exact values (eps = 0.4)
    c = fig2_curves
    assert np.all(c["V_norm"] <= c["V_lead"] * (1 + 1e-9))


def test_fig2_content():
    fig = drawn(fig2.plot(n=30))
    ax_a, ax_b = fig.axes
    assert "X" in ax_a.get_ylabel() and "V" in ax_b.get_ylabel()
    for ax in (ax_a, ax_b):
        assert "omega" in ax.get_xlabel() and "[-]" in ax.get_xlabel()
        # 3 alphas x (exact, leading) curves plus the optimal-frequency line
        assert len(data_lines(ax)) == 2 * len(fig2.ALPHAS) + 1
        assert legend_inside(ax)
        assert ax.get_xlim()[0] <= fig2.OMEGA_RANGE[0] and ax.get_xlim()[1] >= fig2.OMEGA_RANGE[1]
    # panel (b) says what it shows
    assert "speed" in ax_b.get_title() and len(ax_b.get_title()) > len("(b)")
    # the omega_v line sits at the closed form of eq. (10) for alpha = 5: sqrt(5) (beta = 0)
    vline = [ln for ln in data_lines(ax_b) if np.ptp(ln.get_xdata()) == 0][0]
    assert vline.get_xdata()[0] == pytest.approx(np.sqrt(5.0), rel=1e-12)
    assert overlapping_boxes(fig) == []


def test_fig2_frequency_labels_clear_of_the_curves():
    fig = drawn(fig2.plot(n=60))
    r = fig.canvas.get_renderer()
    for ax in fig.axes:
        (label,) = [t for t in texts(fig) if t.axes is ax and "omega" in t.get_text()]
        box = label.get_window_extent(r)
        for ln in data_lines(ax):
            assert points_under(box, ln) == 0, (label.get_text(), ln.get_label())


def test_make_writes_png_and_pdf(tmp_path):
    paths = fig2.make(tmp_path, quick=True)
    assert [p.suffix for p in paths] == [".png", ".pdf"]
    assert paths[1].read_bytes()[:5] == b"%PDF-"
    assert all(p.stat().st_size > 1000 for p in paths)


def test_fig2_frequency_labels_inside_the_axes_and_off_the_legend():
    # issue 28: "omega_x(alpha=5) = 0.525" ran into the legend of (a). The label's drawn box
    # (its white background included) must lie inside its axes and share no pixel with the
    # legend's frame.
    fig = drawn(fig2.plot(n=30))
    r = fig.canvas.get_renderer()
    for ax in fig.axes:
        (label,) = [t for t in texts(fig) if t.axes is ax and "omega" in t.get_text()]
        box = drawn_extent(label)
        assert inside(box, ax.get_window_extent(r)), label.get_text()
        assert not boxes_overlap(box, ax.get_legend().get_window_extent(r)), label.get_text()
