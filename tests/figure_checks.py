"""Checks of a matplotlib figure's content, from its artists (window extents after a draw)."""

from __future__ import annotations

import itertools

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.text import Text
from matplotlib.transforms import Bbox


def drawn(fig: Figure) -> Figure:
    fig.canvas.draw()
    return fig


def texts(fig: Figure) -> list[Text]:
    """Visible, non-empty text artists, legend texts excluded (legends are checked as boxes)."""
    legends = [leg for ax in fig.axes if (leg := ax.get_legend())] + list(fig.legends)
    inside = {id(t) for leg in legends for t in leg.get_texts()}
    r = fig.canvas.get_renderer()
    # tick labels of ticks outside the view limits are artists but are not drawn
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            lo, hi = sorted(axis.get_view_interval())
            eps = 1e-9 * max(abs(lo), abs(hi), 1.0)
            for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                if not lo - eps <= tick.get_loc() <= hi + eps:
                    inside.update({id(tick.label1), id(tick.label2)})
    return [
        t
        for t in fig.findobj(Text)
        if t.get_visible()
        and t.get_text().strip()
        and id(t) not in inside
        and t.get_window_extent(r).width > 0
    ]


def boxes(fig: Figure) -> list[tuple[str, Bbox]]:
    """Window extents of every text and every legend frame, named for the failure message."""
    fig = drawn(fig)
    r = fig.canvas.get_renderer()
    out = [(f"text {t.get_text()!r}", t.get_window_extent(r)) for t in texts(fig)]
    for ax in fig.axes:
        if (leg := ax.get_legend()) is not None:
            out.append((f"legend of {ax.get_title()!r}", leg.get_window_extent(r)))
    return out


def overlapping_boxes(fig: Figure, pad: float = 0.5) -> list[tuple[str, str]]:
    """Pairs of text boxes / legends whose extents overlap by more than ``pad`` px."""
    bad = []
    for (na, a), (nb, b) in itertools.combinations(boxes(fig), 2):
        w = min(a.x1, b.x1) - max(a.x0, b.x0)
        h = min(a.y1, b.y1) - max(a.y0, b.y0)
        if w > pad and h > pad:
            bad.append((na, nb))
    return bad


def legend_inside(ax: Axes, tol: float = 1.0) -> bool:
    """The legend's frame lies within the axes' box (``tol`` px)."""
    r = drawn(ax.figure).canvas.get_renderer()
    leg, box = ax.get_legend().get_window_extent(r), ax.get_window_extent(r)
    return (
        leg.x0 >= box.x0 - tol and leg.x1 <= box.x1 + tol
        and leg.y0 >= box.y0 - tol and leg.y1 <= box.y1 + tol
    )  # fmt: skip


def points_under(box: Bbox, line: Line2D) -> int:
    """Number of the line's data points drawn inside ``box`` (display coordinates)."""
    xy = line.get_transform().transform(np.c_[line.get_xdata(), line.get_ydata()])
    inside = (xy[:, 0] > box.x0) & (xy[:, 0] < box.x1) & (xy[:, 1] > box.y0) & (xy[:, 1] < box.y1)
    return int(np.sum(inside))


def data_lines(ax: Axes) -> list[Line2D]:
    """Lines with at least two data points (curves, not markers or legend proxies)."""
    return [ln for ln in ax.get_lines() if np.size(ln.get_xdata()) > 1]


def markers_at(ax: Axes, x: float, y: float, rtol: float = 1e-9) -> list[Line2D]:
    """Marker-only lines with one point at ``(x, y)``."""
    out = []
    for ln in ax.get_lines():
        xd, yd = np.atleast_1d(ln.get_xdata()), np.atleast_1d(ln.get_ydata())
        if ln.get_marker() not in (None, "None", "") and xd.size == 1:
            if np.isclose(xd[0], x, rtol=rtol, atol=1e-12) and np.isclose(
                yd[0], y, rtol=rtol, atol=1e-12
            ):
                out.append(ln)
    return out


def drawn_extent(text: Text) -> Bbox:
    """The window extent of ``text`` including its background box (``bbox=...``), if any."""
    r = drawn(text.figure).canvas.get_renderer()
    box = text.get_window_extent(r)
    patch = text.get_bbox_patch()
    return Bbox.union([box, patch.get_window_extent(r)]) if patch is not None else box


def boxes_overlap(a: Bbox, b: Bbox, pad: float = 0.5) -> bool:
    """Whether two window extents overlap by more than ``pad`` px in both directions."""
    return min(a.x1, b.x1) - max(a.x0, b.x0) > pad and min(a.y1, b.y1) - max(a.y0, b.y0) > pad


def inside(inner: Bbox, outer: Bbox, tol: float = 1.0) -> bool:
    """Whether ``inner`` lies within ``outer`` (``tol`` px)."""
    return (
        inner.x0 >= outer.x0 - tol and inner.x1 <= outer.x1 + tol
        and inner.y0 >= outer.y0 - tol and inner.y1 <= outer.y1 + tol
    )  # fmt: skip


def limits_hug(lo_hi: tuple[float, float], data: np.ndarray, frac: float = 0.1) -> bool:
    """Whether the axis limits ``lo_hi`` contain ``data`` and exceed its range by at most
    ``frac`` of that range on each side."""
    lo, hi = sorted(lo_hi)
    dmin, dmax = float(np.nanmin(data)), float(np.nanmax(data))
    span = dmax - dmin
    return lo <= dmin and hi >= dmax and dmin - lo <= frac * span and hi - dmax <= frac * span
