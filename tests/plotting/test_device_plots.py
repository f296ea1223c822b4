"""Figures of a device (magswim.plotting.device_plots): units, limits, ticks, legends."""

from types import SimpleNamespace

import numpy as np
import pytest

from magswim.design.curve import device_curve
from magswim.parameters import device_units as du
from magswim.parameters.device import load_device
from magswim.plotting.device_plots import curve_figure, fit_figure


@pytest.fixture(scope="module")
def curve():
    return device_curve(load_device("example"), np.geomspace(1.0, 100.0, 60))


def data_lines(ax):
    return [ln for ln in ax.get_lines() if np.size(ln.get_xdata()) > 1]


def check_axes(ax, unit_y, unit_x="Hz"):
    """What the issue found wrong: units on both axes, no offset or factor text, y limits
    within 10 % of the data, labelled ticks beyond the decades."""
    fig = ax.figure
    fig.canvas.draw()
    assert f"[{unit_y}]" in ax.get_ylabel()
    assert unit_x is None or f"[{unit_x}]" in ax.get_xlabel()
    assert ax.yaxis.get_offset_text().get_text() == ""
    assert ax.xaxis.get_offset_text().get_text() == ""
    ys = np.concatenate([np.asarray(ln.get_ydata(), float) for ln in ax.get_lines()])
    ys = ys[np.isfinite(ys)]
    lo, hi = ax.get_ylim()
    span = ys.max() - min(ys.min(), 0.0)
    assert hi >= ys.max() and hi - ys.max() <= 0.1 * span  # no empty half above the data
    labelled = [t for t in ax.get_xticklabels() if t.get_text()]
    x0, x1 = ax.get_xlim()
    inside = [t for t in labelled if x0 <= t.get_position()[0] <= x1]
    assert len(inside) >= 3  # 1-2-5 ticks, not only the decades


def check_legend_off_the_data(fig):
    """Every legend's frame (renderer bounding box) holds no drawn data point of any curve."""
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    legends = list(fig.legends) + [leg for ax in fig.axes if (leg := ax.get_legend())]
    assert legends
    for leg in legends:
        box = leg.get_window_extent(r)
        for ax in fig.axes:
            for ln in data_lines(ax):
                xy = ln.get_transform().transform(np.c_[ln.get_xdata(), ln.get_ydata()])
                xy = xy[np.all(np.isfinite(xy), axis=1)]
                inside = (xy[:, 0] > box.x0) & (xy[:, 0] < box.x1)
                inside &= (xy[:, 1] > box.y0) & (xy[:, 1] < box.y1)
                assert not inside.any(), f"legend over {ln.get_label()!r}"


def test_curve_plot_in_um_per_s_with_tight_limits(curve):
    fig = curve_figure(curve)
    ax = fig.axes[0]
    check_axes(ax, "µm/s")
    check_legend_off_the_data(fig)
    # the curve in um/s: the exact line's maximum is the curve's best speed times 1e6
    exact = data_lines(ax)[0]
    assert np.nanmax(exact.get_ydata()) == pytest.approx(curve.best[1] * 1e6, rel=1e-12)
    assert ax.get_xlim() == pytest.approx((1.0, 100.0))  # the frequencies asked for, no more


def test_curve_plot_of_a_design_marks_one_frequency_and_the_start(curve):
    start = device_curve(load_device("example"), np.geomspace(1.0, 50.0, 40))
    designed = device_curve(
        load_device("example").with_values({"joint1.stiffness": 6e-18}), np.geomspace(1, 50, 40)
    )
    best = (10.5, float(designed.V_m_per_s[20]))
    fig = curve_figure(designed, best=best, best_label="design", start=start,
                       start_best=start.best)  # fmt: skip
    ax = fig.axes[0]
    check_axes(ax, "µm/s")
    check_legend_off_the_data(fig)
    assert ax.get_xlim()[1] == pytest.approx(50.0)  # the allowed range, not 300 Hz
    labels = [t.get_text() for leg in fig.legends for t in leg.get_texts()]
    assert any(t.startswith("design: 10.5 Hz") for t in labels)
    assert any("(start)" in t for t in labels)
    marks = [ln for ln in ax.get_lines() if np.size(ln.get_xdata()) == 1]
    assert [float(m.get_xdata()[0]) for m in marks] == pytest.approx([start.best[0], 10.5])


def test_curve_plot_in_the_file_units():
    text = du.source_text("example").replace('length = "10 um"', 'length = "0.01 mm"')
    from magswim.parameters.device import parse_device

    d = parse_device(text)
    c = device_curve(d, np.geomspace(2.0, 60.0, 20))
    fig = curve_figure(c, units=du.display_units(d, du.file_units(text)))
    check_axes(fig.axes[0], "mm/s")
    ref = device_curve(load_device("example"), np.geomspace(2.0, 60.0, 20))
    # the same device: mm/s values are the um/s values / 1000
    np.testing.assert_allclose(data_lines(fig.axes[0])[0].get_ydata(), ref.V_m_per_s * 1e3,
                               rtol=1e-12)  # fmt: skip


def _fit_result(error):
    d = load_device("example")
    f = np.array([2.0, 4.0, 8.0, 16.0, 32.0, 64.0])
    v = device_curve(d, f).V_m_per_s
    meas = v * (1 + 0.02 * np.sin(np.arange(f.size)))
    data = SimpleNamespace(frequency=f, speed=meas, error=None if not error else 0.02 * v)
    res = SimpleNamespace(data=data, fitted_speed=v, chi2=1.0, dof=5,
                          parameters={"joint1.stiffness": None}, device=d)  # fmt: skip
    fine = np.geomspace(f.min() / 1.5, f.max() * 1.5, 50)
    vf = device_curve(d, fine).V_m_per_s
    return res, fine, vf, 0.01 * vf, meas - v


def test_fit_plot_residuals_in_um_per_s_without_offset():
    res, fine, vf, band, resid = _fit_result(error=False)
    fig = fit_figure(res, fine, vf, band)
    ax, axr = fig.axes
    check_axes(ax, "µm/s", unit_x=None)  # the frequency axis is labelled below
    assert "[Hz]" in axr.get_xlabel()
    fig.canvas.draw()
    assert "[µm/s]" in axr.get_ylabel()
    assert axr.yaxis.get_offset_text().get_text() == ""
    pts = [ln for ln in axr.get_lines() if ln.get_marker() == "o"][0]
    np.testing.assert_allclose(pts.get_ydata(), resid * 1e6, rtol=1e-12)  # m/s -> um/s
    lo, hi = axr.get_ylim()
    assert hi - lo <= 1.2 * (max(resid.max(), 0) - min(resid.min(), 0)) * 1e6
    check_legend_off_the_data(fig)
    rms = np.sqrt(np.mean(resid**2)) * 1e6
    assert ax.get_title().endswith(f"(rms residual {rms:.3g} µm/s)")


def test_fit_plot_with_errors_shows_normalised_residuals():
    res, fine, vf, band, resid = _fit_result(error=True)
    fig = fit_figure(res, fine, vf, band)
    axr = fig.axes[1]
    assert axr.get_ylabel() == "(data - fit)/error"
    assert "chi2/dof = 1/5" in fig.axes[0].get_title()
    pts = [ln for ln in axr.get_lines() if ln.get_marker() == "o"][0]
    np.testing.assert_allclose(pts.get_ydata(), resid / res.data.error, rtol=1e-12)
