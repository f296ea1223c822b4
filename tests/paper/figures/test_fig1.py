"""Tests of the Fig. 1 reproduction: the example's parameters, the trajectory, the figure's
content and layout (window extents after a draw, see ``figure_checks``)."""

import numpy as np
import pytest

from figure_checks import (
    boxes_overlap,
    drawn,
    inside,
    legend_inside,
    limits_hug,
    overlapping_boxes,
)
from magswim.errors import ParameterError
from magswim.paper.figures import fig1
from magswim.paper.figures.fig1 import (
    Rows,
    fig1_dimensionless_model,
    fig1_groups,
    fig1_model,
    fig1_trajectory,
    make_fig1,
    plot_trajectory,
    snapshot_indices,
)
from magswim.parameters.swimmer import dimensionless_groups
from magswim.solvers.integrate import simulate


@pytest.fixture(scope="module")
def traj():
    """The figure's trajectory in the model's units (30 t_m = 40 s of the paper's example)."""
    return simulate(fig1_dimensionless_model(), (0.0, 30.0), n_eval=801)


def test_fig1_parameters_and_groups():
    m = fig1_model()
    g = dimensionless_groups(m.swimmer, 1.0, 1.0)
    # c_t = 1 (our choice): alpha = 16 k/(b_x h2) = 4.8 and omega t_m = 4/3
    assert g.alpha == pytest.approx(4.8) and g.omega == pytest.approx(4 / 3)
    # t_m = 4 c_t l^3/(3 b_x h2) = 4/3 with every parameter 1
    assert fig1_groups().t_m == pytest.approx(4 / 3, rel=1e-12)


def test_dimensionless_model_is_the_same_motion_in_t_m():
    # the same motion with t -> t/t_m: x(t = 12 s) of the paper's units equals x(9 t_m);
    # both integrations run at rtol 1e-9, so 1e-7 absolute on O(0.1) positions is ample
    a = fig1_trajectory(t_end=12.0, n_eval=3)
    b = simulate(fig1_dimensionless_model(), (0.0, 12.0 / fig1_groups().t_m), n_eval=3)
    np.testing.assert_allclose(a.q[-1], b.q[-1], atol=1e-7)


def test_fig1_trajectory_converges_to_cycle_and_moves_forward():
    traj = fig1_trajectory(t_end=40.0, n_eval=4001)
    period = 2 * np.pi
    late = traj.t > 40.0 - period
    # periodic undulation: theta, phi one period apart agree once the transient has decayed
    # The slow eq.-(4) eigenvalue for alpha = 4.8, beta = 0 is (-9.8 + sqrt(76.84))/2 = -0.517
    # per t_m = -0.388 per s: after ~33 s the transient is e^-12.8 ~ 3e-6 of its initial size
    # (angles ~0.3 rad), so the one-period difference is below 1e-5.
    prev = traj(traj.t[late] - period)
    np.testing.assert_allclose(traj.q[late, 2:], prev[:, 2:], atol=1e-5)
    # ... and it is a real transient early on (the check is not vacuous)
    early = (traj.t > period) & (traj.t < 2 * period)
    assert np.max(np.abs(traj.q[early, 2:] - traj(traj.t[early] - period)[:, 2:])) > 1e-3
    # net forward progress in +x, oscillation in y (Fig. 1(c))
    assert traj.x[-1] > 0.15
    assert np.ptp(traj.y[late]) > 0.01


def test_make_fig1_writes_png_and_pdf(tmp_path):
    paths = make_fig1(tmp_path / "fig1", t_end=10.0, n_eval=201)
    assert [p.suffix for p in paths] == [".png", ".pdf"]
    assert all(p.stat().st_size > 5_000 for p in paths)


def test_fig1_content_in_radians_and_model_units(traj):
    fig = drawn(plot_trajectory(traj, snapshots=5))
    ax_b, ax_c, ax_z = fig.axes[:3]
    # (b) in radians, the plotted data are the trajectory's angles themselves
    assert "[rad]" in ax_b.get_xlabel() and "[rad]" in ax_b.get_ylabel()
    np.testing.assert_array_equal(ax_b.get_lines()[0].get_ydata(), traj.phi[:, 0])
    # issue 28: lengths in l and times in t_m (the default), not "[s]"
    cbar = _colour_bar(fig)
    assert "t_m" in cbar.get_ylabel() and "[s]" not in cbar.get_ylabel()
    for ax in (ax_c, ax_z):
        assert "$l$" in ax.get_xlabel()
    # distinct names for the links and the path of link 1's centre (one legend, below)
    (leg,) = fig.legends
    names = [t.get_text() for t in leg.get_texts()]
    assert names == ["link 1 (rear)", "link 2", "path of link 1's centre"]
    # zoom: the path fills its axes (> half of each axis' span)
    (x0, x1), (y0, y1) = ax_z.get_xlim(), ax_z.get_ylim()
    assert np.ptp(traj.x) > 0.5 * (x1 - x0) and np.ptp(traj.y) > 0.5 * (y1 - y0)
    assert legend_inside(ax_b)
    assert overlapping_boxes(fig) == []


def _colour_bar(fig):
    """The colour bar's axes (an inset of panel (c), so among the axes' children)."""
    axes = fig.axes + [c for ax in fig.axes for c in ax.child_axes]
    (cbar,) = [a for a in axes if "snapshot time" in a.get_ylabel()]
    return cbar


def _rows_drawn(ax_c):
    """The (x, y) of every line drawn in panel (c), the links of each snapshot and the paths."""
    return np.concatenate([np.c_[ln.get_xdata(), ln.get_ydata()] for ln in ax_c.get_lines()])


def test_fig1_xy_panel_limits_hug_the_data(traj):
    # issue 28: the x-y panel spanned y -1..1 for data within +-0.2; limits now within 10 % of
    # the drawn data's range on each side, in x and in y
    fig = drawn(plot_trajectory(traj, snapshots=5))
    ax_c = fig.axes[1]
    xy = _rows_drawn(ax_c)
    assert limits_hug(ax_c.get_xlim(), xy[:, 0]) and limits_hug(ax_c.get_ylim(), xy[:, 1])
    # equal aspect: y is to scale within a row
    assert ax_c.get_aspect() == 1.0


def test_fig1_snapshots_do_not_pile_up(traj):
    # issue 28: the snapshots were drawn on top of each other; each instant now has its own
    # row, and the rows' vertical extents are disjoint
    fig = drawn(plot_trajectory(traj, snapshots=5))
    ax_c = fig.axes[1]
    idx = snapshot_indices(traj, 5)
    ends = traj.link_endpoints()[idx]
    lines = ax_c.get_lines()
    per_snapshot = ends.shape[1] + 1  # each link, then the path up to that instant
    spans = []
    for k in range(len(idx)):
        links = lines[k * per_snapshot : k * per_snapshot + ends.shape[1]]
        ys = np.concatenate([ln.get_ydata() for ln in links])
        # the row is the snapshot itself, shifted in y only
        np.testing.assert_allclose(np.sort(ys - ys.mean()), np.sort(
            ends[k, :, :, 1].ravel() - ends[k, :, :, 1].mean()), atol=1e-12)  # fmt: skip
        spans.append((ys.min(), ys.max()))
    for (lo_a, _), (_, hi_b) in zip(spans[:-1], spans[1:], strict=True):
        assert hi_b < lo_a  # later rows lie below, without touching


def test_fig1_colour_bar_beside_the_xy_panel_and_aligned_with_its_rows(traj):
    # issue 28: the colour bar sat beside the zoom panel. It is now right of (c), as tall as
    # it, left of the zoom panel, and each tick (a snapshot time) is at the height of its row.
    fig = drawn(plot_trajectory(traj, snapshots=5))
    ax_b, ax_c, ax_z = fig.axes[:3]
    r = fig.canvas.get_renderer()
    cbar = _colour_bar(fig)
    bc, bz, bb = (a.get_window_extent(r) for a in (ax_c, ax_z, cbar))
    assert bc.x1 <= bb.x0 < bb.x1 <= bz.x0
    assert bb.y0 == pytest.approx(bc.y0, abs=1.0) and bb.y1 == pytest.approx(bc.y1, abs=1.0)
    assert not boxes_overlap(cbar.get_tightbbox(r), ax_z.get_tightbbox(r))
    times = traj.t[snapshot_indices(traj, 5)]
    np.testing.assert_allclose(sorted(cbar.get_yticks()), times)
    tick_px = cbar.transData.transform(np.c_[np.zeros_like(times), times])[:, 1]
    row_px = ax_c.transData.transform(np.c_[np.zeros_like(times), ax_c.get_yticks()])[:, 1]
    np.testing.assert_allclose(tick_px, row_px, atol=0.5)  # half a pixel
    assert inside(bb, fig.bbox)


def test_rows_map_time_to_height_linearly():
    rows = Rows.of(np.array([0.0, 1.0, 3.0]), np.array([0.3, 0.6, 0.3]))
    # spacing 4/3 of the tallest (0.6) = 0.8 per row at even times; offsets proportional to time
    np.testing.assert_allclose(rows.offsets, [0.0, -0.8 / 1.5, -1.6])
    assert rows.time_at(-0.8) == pytest.approx(1.5)


def test_plot_trajectory_in_physical_units(traj):
    fig = drawn(plot_trajectory(traj, time_unit="s", length_unit="µm", length_scale=1e-6))
    ax_z = fig.axes[2]
    assert "µm" in ax_z.get_xlabel()
    np.testing.assert_allclose(ax_z.get_lines()[0].get_xdata(), traj.x / 1e-6)
    cbar = _colour_bar(fig)
    assert "[s]" in cbar.get_ylabel()


def test_plot_trajectory_needs_two_snapshots(traj):
    with pytest.raises(ParameterError, match="snapshots"):
        plot_trajectory(traj, snapshots=1)


def test_unit_label():
    assert fig1.unit_label("t_m") == "$t_m$" and fig1.unit_label("µm") == "µm"
