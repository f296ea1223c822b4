"""Tests of magswim.parameters.field."""

import math

import numpy as np
import pytest

from magswim import CustomField, OscillatingField, ParameterError


def test_oscillating_field_values_and_period():
    f = OscillatingField(b_x=2.0, eps=0.5, omega=3.0)
    t = np.array([0.0, math.pi / 6, 1.0])
    B = f.B(t)
    assert B.shape == (3, 2)
    np.testing.assert_allclose(B[:, 0], 2.0)
    np.testing.assert_allclose(B[:, 1], 2.0 * 0.5 * np.sin(3.0 * t), rtol=1e-15)
    assert f.period == pytest.approx(2 * math.pi / 3)


def test_rotated_field_is_rotated():
    g = 0.7
    f0, f1 = OscillatingField(1.0, 0.4, 1.3), OscillatingField(1.0, 0.4, 1.3, rotation=g)
    t = np.linspace(0, 5, 11)
    R = np.array([[math.cos(g), -math.sin(g)], [math.sin(g), math.cos(g)]])
    np.testing.assert_allclose(f1.B(t), f0.B(t) @ R.T, atol=1e-15)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        (dict(b_x=0.0), "b_x"),
        (dict(eps=-0.1), "eps"),
        (dict(omega=0.0), "omega"),
        (dict(omega=float("nan")), "omega"),
    ],
)
def test_oscillating_field_rejects(kwargs, name):
    with pytest.raises(ParameterError, match=name):
        OscillatingField(**kwargs)


def test_custom_field_checks_shape():
    f = CustomField(lambda t: np.zeros(np.shape(t) + (2,)), period=1.0)
    assert f.B(np.zeros(5)).shape == (5, 2)
    bad = CustomField(lambda t: np.zeros(3))
    with pytest.raises(ParameterError, match="function"):
        bad.B(np.zeros(5))


# ---------------------------------------------------------------- Fourier fields
def test_fourier_field_reproduces_the_paper_field_and_its_phase():
    from magswim.parameters.field import FourierField

    t = np.linspace(0.0, 7.0, 41)
    paper = OscillatingField(2.0, 0.4, 3.0, phase=0.7)
    fourier = FourierField.from_oscillating(paper)
    # the same trigonometric identity evaluated two ways: equal to rounding
    np.testing.assert_allclose(fourier.B(t), paper.B(t), rtol=0, atol=1e-14)
    assert fourier.harmonics == 1 and fourier.eps == pytest.approx(0.4, rel=1e-15)


def test_fourier_field_rotating_has_constant_magnitude_and_batches_broadcast():
    from magswim.parameters.field import FourierField

    t = np.linspace(0.0, 5.0, 17)
    rot = FourierField.rotating("5 mT", 2.0)
    np.testing.assert_allclose(np.linalg.norm(rot.B(t), axis=-1), 5e-3, rtol=1e-14)
    batch = FourierField(1.0, [1.0, 2.0], by_sin=[[0.4], [0.2]], bx_cos=[0.0, 0.1])
    assert batch.batch_shape == (2,) and batch.harmonics == 2
    # each member of the batch is the single waveform with its own coefficients
    one = FourierField(1.0, 2.0, by_sin=[0.2], bx_cos=[0.0, 0.1])
    np.testing.assert_allclose(batch.B(0.3)[1], one.B(0.3), rtol=1e-15)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"b_x": 0.0},
        {"omega": -1.0},
        {"by_sin": [float("nan")]},
        {"by_sin": "abc"},
        {"by_sin": [[0.1], [0.2]], "bx_cos": [[0.1], [0.2], [0.3]]},
    ],
)
def test_fourier_field_rejects_bad_input(kwargs):
    from magswim.parameters.field import FourierField

    with pytest.raises(ValueError):
        FourierField(**kwargs)
