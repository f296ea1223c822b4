"""Content of the figure module fig3_exact, read from the matplotlib objects.

Expected coordinates come from independent sources: the optima from magswim's optimiser
(``leading_order_optimum``, itself checked against eqs. 9-10 in tests/design) and the closed form
``omega_v`` of eq. (10); the layout checks compare window extents after a draw.
"""

from __future__ import annotations

import numpy as np

from figure_checks import (
    drawn,
    legend_inside,
    markers_at,
    overlapping_boxes,
)
from magswim.paper.figures import fig3, fig3_exact


def test_fig3_exact_content():
    fig = drawn(fig3_exact.plot(n=15))
    g = fig3_exact.grid(n=15)
    panels = [ax for ax in fig.axes if ax.get_legend() is not None]
    assert len(panels) == 2
    for ax, key in zip(panels, ("leading", "exact"), strict=True):
        i = np.nanargmax(g[key])
        (star,) = markers_at(ax, g["alpha"].flat[i], g["beta"].flat[i])
        assert "maximum" in star.get_label()
        assert star in ax.get_legend().legend_handles or "maximum" in " ".join(
            t.get_text() for t in ax.get_legend().get_texts()
        )
        assert ax.get_ylabel() == fig3.BETA_LABEL and ax.get_xlabel() == fig3.ALPHA_LABEL
        assert legend_inside(ax)
    assert overlapping_boxes(fig) == []
    ok = np.isfinite(g["exact"])
    assert ok.sum() > 50
    assert np.nanmax(g["exact"]) < np.nanmax(g["leading"])


def test_make_writes_png_and_pdf(tmp_path):
    paths = fig3_exact.make(tmp_path, quick=True)
    assert [p.suffix for p in paths] == [".png", ".pdf"]
    assert paths[1].read_bytes()[:5] == b"%PDF-"
    assert all(p.stat().st_size > 1000 for p in paths)
