"""``magswim.model.field_arrays``: the per-point field arrays reproduce the fields themselves."""

from __future__ import annotations

import numpy as np

from magswim.model.field_arrays import field_components, fourier_wave, mean_field, wave_arrays
from magswim.parameters.field import FourierField, OscillatingField


def test_paper_field_and_waveform_against_the_field_objects():
    s = np.linspace(0, 2 * np.pi, 7)[None, :].repeat(2, 0)
    p = {"b_x": np.array([1.0, 2.0]), "eps": np.array([0.4, 0.1])}
    bx, by = field_components(p, None, s)
    for i in range(2):
        ref = OscillatingField(p["b_x"][i], p["eps"][i], 1.0).B(s[i])  # omega = 1: t = s
        np.testing.assert_allclose(np.stack([bx[i], by[i]], -1), ref, rtol=1e-15, atol=1e-15)
    f = FourierField(1.0, 1.0, bx_mean=0.9, bx_cos=[0.2], by_sin=[0.5, 0.15], by_cos=[0, 0.1])
    eps, wave = fourier_wave(f, ())
    assert eps[0] == f.eps
    q = {"b_x": np.ones(1), "eps": eps}
    bx, by = field_components(q, wave_arrays(wave, 1), s[:1])
    # unit-amplitude coefficients times eps: the field again, to rounding
    np.testing.assert_allclose(np.stack([bx[0], by[0]], -1), f.B(s[0]), rtol=1e-14, atol=1e-15)
    mx, my = mean_field(q, wave_arrays(wave, 1))
    assert (mx[0], my[0]) == (0.9, 0.0)


def test_wave_arrays_pad_and_broadcast():
    w = wave_arrays({"bx0": 1.0, "by0": 0.0, "wxc": [0.1], "wxs": [], "wyc": [0, 0.2],
                     "wys": [1.0, 0, 0.3]}, 4)  # fmt: skip
    assert w["wxc"].shape == (4, 3) and w["bx0"].shape == (4,)
    assert w["wxc"][0].tolist() == [0.1, 0.0, 0.0] and w["wxs"][2].tolist() == [0.0] * 3
