"""Figures of ``magswim waveform --out`` (magswim.plotting.waveform_plots), in device units."""

from types import SimpleNamespace

import numpy as np
import pytest

from magswim.design.waveform import waveform_field, waveform_swimmer
from magswim.parameters.device import load_device
from magswim.plotting.waveform_plots import gait_figure, waveform_figure


@pytest.fixture(scope="module")
def setup():
    d = load_device("example")
    sw = waveform_swimmer(None, None, d)
    omega = 2.2 / sw.t_m
    fields = {  # a square-ish wave under the peak limit and the sinusoid of the file's b_y
        "optimal": waveform_field(sw.b_x, omega, [0.0, 0.0, 0.0], [0.9, 0.0, 0.15]),
        "sinusoid": waveform_field(sw.b_x, omega, [0.0], [0.8]),
    }
    opt = SimpleNamespace(harmonics=3, vary_bx=False, constraint="peak", eps_max=0.8, gain=1.2)
    return d, sw, fields, opt


def test_waveform_figure_is_in_mT(setup):
    d, _, fields, opt = setup
    fig = waveform_figure(opt, fields, d)
    ax = fig.axes[0]
    fig.canvas.draw()
    assert ax.get_ylabel() == "field [mT]"
    assert ax.yaxis.get_offset_text().get_text() == ""
    # the sinusoid's peak is the file's b_y = "4 mT" (devices/example.toml), the limit line too
    sinus = [ln for ln in ax.get_lines() if ln.get_label() == "best sinusoid b_y"][0]
    assert np.max(sinus.get_ydata()) == pytest.approx(4.0, rel=1e-4)  # 401 phases: peak sampled
    limit = [ln for ln in ax.get_lines() if ln.get_label() == "peak limit"][0]
    assert limit.get_ydata()[0] == pytest.approx(4.0, rel=1e-12)
    # limits within 10 % of the data's range, the legend below the axes (over no curve)
    ys = np.concatenate([np.asarray(ln.get_ydata(), float) for ln in ax.get_lines()])
    lo, hi = ax.get_ylim()
    assert lo <= ys.min() and hi >= ys.max() and (hi - lo) <= 1.1 * (ys.max() - ys.min())
    legend = fig.legends[0].get_window_extent(fig.canvas.get_renderer())
    assert legend.y1 <= ax.get_window_extent().y0


def test_gait_figure_x_in_um(setup):
    d, sw, fields, opt = setup
    fig = gait_figure(opt, fields, sw, d)
    top, bottom = fig.axes
    fig.canvas.draw()
    assert bottom.get_ylabel() == "x [µm]" and top.get_ylabel() == "angle [rad]"
    assert bottom.yaxis.get_offset_text().get_text() == ""
    # x in um: the displacement over one period is X = V/f of the device's periodic gait
    from magswim.gait.periodic import periodic_gait

    g = periodic_gait(sw.model_for(fields["sinusoid"]))
    x = [ln for ln in bottom.get_lines() if ln.get_label() == "x (sinusoid)"][0].get_ydata()
    assert x[-1] - x[0] == pytest.approx(float(g.X) * 1e6, rel=1e-4)  # 1e-4: simulate's tolerance
    legend = fig.legends[0].get_window_extent(fig.canvas.get_renderer())
    assert legend.y1 <= bottom.get_window_extent().y0  # below the axes: over no curve
