"""Sweeps driven by a field waveform (a FourierField's shape scaled by the eps axis)."""

from __future__ import annotations

import json
import subprocess
import sys
from importlib.resources import files

import numpy as np
import pytest

from magswim import ChainModel, FourierField, periodic_orbit, sweep
from magswim.errors import ParameterError
from magswim.sweeps.tasks import waveform_shape
from magswim.theory.waveform import leading_order_speed

BY_SIN = np.array([0.3, 0.0, 0.1])
BX_COS = np.array([0.0, 0.05])
WAVE = FourierField(2.0, 7.0, by_sin=BY_SIN, bx_cos=BX_COS)  # b_x and omega are not used
AMP = float(np.sqrt(np.sum(BY_SIN**2)))  # the equivalent amplitude of b_y


def test_each_point_is_the_waveform_scaled_to_its_eps_and_its_leading_order():
    ds = sweep(alpha=[1.0, 5.0], beta=0.0, eps=[0.2, 0.4], omega=[1.0, 2.0], n_workers=1,
               waveform=WAVE)  # fmt: skip
    assert np.all(ds["status"].values == 0)
    for a in (1.0, 5.0):
        for e in (0.2, 0.4):
            for om in (1.0, 2.0):
                point = ds.sel(alpha=a, eps=e, omega=om).squeeze()
                field = FourierField(1.0, om, by_sin=BY_SIN * e / AMP, bx_cos=BX_COS * e / AMP)
                alone = periodic_orbit(ChainModel.dimensionless(alpha=a, beta=0.0, field=field))
                # the same solver on one point against the sweep's batch: equal to rounding
                # and the Newton tolerance (1e-13 of the amplitude)
                assert float(point["X"]) == pytest.approx(float(alone.X), rel=1e-10)
                # leading order: theory.waveform's SymPy-derived quadratic form, per eps^2
                lo = leading_order_speed(
                    alpha=a, beta=0.0, omega=om, by_cos=[0.0], by_sin=BY_SIN / AMP
                )
                assert float(point["V_norm_leading"]) == pytest.approx(lo, rel=1e-12)
    # the exact speed tends to the leading order as eps -> 0 (the b_x oscillation enters at
    # eps^3, the rest at eps^4): the gap shrinks from eps = 0.4 to 0.2 (measured 5-9x) and is a
    # few per cent at 0.2 (measured 0.3-1.4 %)
    gap = np.abs(ds["V_norm"] / ds["V_norm_leading"] - 1).squeeze()
    assert np.all(gap.sel(eps=0.2) < gap.sel(eps=0.4))
    assert np.all(gap.sel(eps=0.2) < 0.03)


def test_a_waveform_sweep_is_not_resumed_as_another(tmp_path):
    out = tmp_path / "w.zarr"
    kw = dict(alpha=5.0, beta=0.0, eps=0.4, omega=[1.0, 2.0], n_workers=1, out=out)
    sweep(**kw, waveform=WAVE)
    other = FourierField(1.0, 1.0, by_sin=[0.4])
    with pytest.raises(ParameterError):
        sweep(**kw, resume=True, waveform=other)
    with pytest.raises(ParameterError):
        sweep(**kw, resume=True)  # the sinusoid is another sweep too


@pytest.mark.parametrize(
    "bad",
    [
        FourierField(1.0, 1.0, bx_cos=[0.1]),  # b_y does not oscillate
        FourierField(1.0, [1.0, 2.0], by_sin=[0.4]),  # a batch
        "sin",
    ],
)
def test_bad_waveforms_are_refused(bad):
    with pytest.raises(ParameterError, match="waveform"):
        waveform_shape(bad)
    with pytest.raises(ParameterError, match="waveform"):
        sweep(alpha=5.0, omega=1.0, n_workers=1, waveform=bad)


def _magswim(*args: str) -> subprocess.CompletedProcess:
    cmd = [sys.executable, "-m", "magswim.cli.main", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=300, check=False)


def test_device_with_a_waveform_sweeps_what_gait_gives(tmp_path):
    example = files("magswim.parameters.devices").joinpath("example.toml").read_text()
    assert 'b_y = "4 mT"' in example
    text = example.replace(
        'b_y = "4 mT"',
        'b_y_sin = [0.8, 0.0, "0.5 mT"]\nb_y_cos = [0.0, 0.1]\nb_x_cos = [0.0, 0.05]',
    )
    dev = tmp_path / "wave.toml"
    dev.write_text(text)
    out = tmp_path / "s.nc"
    r = _magswim("sweep", "--device", str(dev), "--frequency", "10Hz,20Hz", "--out", str(out),
                 "--workers", "1", "--json")  # fmt: skip
    assert r.returncode == 0, r.stderr
    import xarray as xr

    with xr.open_dataset(out) as ds:
        v = ds["V_physical"].values.ravel()
    for f, v_sweep in zip(("10 Hz", "20 Hz"), v, strict=True):
        g = _magswim("gait", "--device", str(dev), "--frequency", f, "--json")
        assert g.returncode == 0, g.stderr
        # two routes to the same orbit: the device's FourierField solved alone (gait) and the
        # sweep's dimensionless batch with the waveform's shape; agree to the solver's accuracy
        assert v_sweep == pytest.approx(json.loads(g.stdout)["V_m_per_s"], rel=1e-9)
