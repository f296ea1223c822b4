"""Content of the figure module fig3, read from the matplotlib objects.

Expected coordinates come from independent sources: the optima from magswim's optimiser
(``leading_order_optimum``, itself checked against eqs. 9-10 in tests/design) and the closed form
``omega_v`` of eq. (10); the layout checks compare window extents after a draw.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from figure_checks import (
    drawn,
    legend_inside,
    markers_at,
    overlapping_boxes,
)
from magswim import leading_order_optimum, theory
from magswim.paper.figures import fig3


def test_fig3_marks_the_three_optima_and_keeps_the_legend_inside():
    fig = drawn(fig3.plot(n=41))
    ax = fig.axes[0]
    for case in ("I", "II", "III"):
        best = leading_order_optimum(case)
        (m,) = markers_at(ax, best.alpha, best.beta)
        assert f"case {case}" in m.get_label()
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert len(labels) == 4 and labels[0].startswith("unstable")
    assert legend_inside(ax)
    assert overlapping_boxes(fig) == []  # the legend no longer covers the y tick labels
    assert "h_1/h_2" in ax.get_ylabel() and "t_m/t_k" in ax.get_xlabel()
    assert (ax.get_xlim(), ax.get_ylim()) == (fig3.ALPHA_RANGE, fig3.BETA_RANGE)


def test_fig3_unstable_boundary_is_the_eq5_curve():
    # the zero contour of min(-T, D): on the D = 0 branch beta = -alpha/(16 + alpha), exact for
    # the bilinear D up to the linear interpolation of the contour (grid step 0.09 in alpha).
    A, B = np.meshgrid(np.linspace(*fig3.ALPHA_RANGE, 201), np.linspace(*fig3.BETA_RANGE, 201))
    m = fig3.stability_margin(A, B)
    np.testing.assert_array_equal(m > 0, theory.is_stable(alpha=A, beta=B))
    fig, ax = plt.subplots()
    cs = ax.contour(A, B, m, levels=[0.0])
    xy = np.concatenate([p.vertices for p in cs.get_paths()])
    on_d = xy[:, 0] > -4  # the trace branch -T = 0 (alpha + 5 beta = -5) is only at alpha < -4
    np.testing.assert_allclose(xy[on_d, 1], -xy[on_d, 0] / (16 + xy[on_d, 0]), atol=2e-3)


def test_fig3_fill_reaches_the_boundary():
    # no white staircase: every stable cell is covered by the filled contours (value finite)
    A, B = np.meshgrid(np.linspace(*fig3.ALPHA_RANGE, 31), np.linspace(*fig3.BETA_RANGE, 31))
    V = theory.V_max_norm(alpha=A, beta=B, where_unstable=np.nan)
    unstable = fig3.stability_margin(A, B) <= 0
    ext = fig3._extend_down(V, unstable)
    assert np.all(np.isfinite(ext))
    np.testing.assert_array_equal(ext[~unstable], V[~unstable])


def test_make_writes_png_and_pdf(tmp_path):
    paths = fig3.make(tmp_path, quick=True)
    assert [p.suffix for p in paths] == [".png", ".pdf"]
    assert paths[1].read_bytes()[:5] == b"%PDF-"
    assert all(p.stat().st_size > 1000 for p in paths)
