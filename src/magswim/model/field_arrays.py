"""Per-point field arrays of the batched shape-dynamics evaluators.

A batch of ``P`` points in the paper's field ``b_x (1, eps sin s)`` is given by per-point
arrays ``b_x, eps`` (P,); one in a waveform field adds ``wave``: the means ``bx0, by0`` (P,) and
the unit-amplitude Fourier coefficients ``wxc, wxs, wyc, wys`` (P, H), the field being ``b_x
(bx0 + eps sum_n (wxc_n cos ns + wxs_n sin ns), by0 + eps sum_n (...))``: ``eps`` scales the
whole oscillating part (so continuation in ``eps`` works for any waveform).
"""

from __future__ import annotations

import numpy as np

from magswim.parameters.field import FourierField


def field_components(
    p: dict[str, np.ndarray], wave: dict[str, np.ndarray] | None, s: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """``b_x(s), b_y(s)`` (P, M) of per-point parameters ``p`` and waveform ``wave`` (or the
    paper's field when ``wave`` is ``None``); see the module docstring."""
    bx = p["b_x"][:, None]
    if wave is None:
        return np.broadcast_to(bx, s.shape), bx * p["eps"][:, None] * np.sin(s)
    n = np.arange(1, wave["wxc"].shape[1] + 1)
    ns = s[..., None] * n
    c, sn = np.cos(ns), np.sin(ns)
    e = p["eps"][:, None]
    ox = np.sum(wave["wxc"][:, None] * c + wave["wxs"][:, None] * sn, axis=-1)
    oy = np.sum(wave["wyc"][:, None] * c + wave["wys"][:, None] * sn, axis=-1)
    return bx * (wave["bx0"][:, None] + e * ox), bx * (wave["by0"][:, None] + e * oy)


def mean_field(
    p: dict[str, np.ndarray], wave: dict[str, np.ndarray] | None
) -> tuple[np.ndarray, np.ndarray]:
    """Mean field ``(b_x, b_y)`` per point (P,) of per-point parameters and waveform."""
    bx = p["b_x"]
    if wave is None:
        return bx, np.zeros_like(bx)
    return bx * wave["bx0"], bx * wave["by0"]


def wave_arrays(wave: dict[str, np.ndarray], size: int) -> dict[str, np.ndarray]:
    """Waveform arrays broadcast to ``size`` points: means (P,), coefficients (P, H)."""
    out = {k: np.broadcast_to(np.asarray(wave[k], dtype=float), (size,)) for k in ("bx0", "by0")}
    coef = [np.atleast_1d(np.asarray(wave[k], dtype=float)) for k in ("wxc", "wxs", "wyc", "wys")]
    h = max(c.shape[-1] for c in coef)
    for k, c in zip(("wxc", "wxs", "wyc", "wys"), coef, strict=True):
        c = np.concatenate([c, np.zeros(c.shape[:-1] + (h - c.shape[-1],))], axis=-1)
        out[k] = np.broadcast_to(c.reshape(-1, h) if c.ndim > 1 else c, (size, h))
    return out


def fourier_wave(field: FourierField, shape: tuple[int, ...]) -> tuple[np.ndarray, dict]:
    """``eps`` (the field's equivalent amplitude, flat over ``shape``) and the unit-amplitude
    waveform arrays of a :class:`FourierField` for the per-point evaluators."""
    size = int(np.prod(shape)) if shape else 1
    eps = np.broadcast_to(np.asarray(field.eps, dtype=float), shape).ravel()
    scale = np.where(eps > 0, eps, 1.0)

    def flat(v: np.ndarray) -> np.ndarray:
        v = np.broadcast_to(v, shape + v.shape[len(field.batch_shape) :])
        return v.reshape((size,) + v.shape[len(shape) :])

    wave = {
        "bx0": flat(np.asarray(field.bx_mean, dtype=float)),
        "by0": flat(np.asarray(field.by_mean, dtype=float)),
    }
    for key, name in zip(("wxc", "wxs", "wyc", "wys"), FourierField.COEFFICIENTS, strict=True):
        wave[key] = flat(np.asarray(getattr(field, name))) / scale[:, None]
    return eps, wave


__all__ = ["field_components", "fourier_wave", "mean_field", "wave_arrays"]
