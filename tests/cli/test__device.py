"""The device flags' parsers (:mod:`magswim.cli.commands._device`): frequency lists and ranges,
parameter lists, ``--bounds`` and ``--tolerance`` (each error names its flag and value)."""

from __future__ import annotations

import numpy as np
import pytest

from magswim.cli.commands import _device as dv
from magswim.errors import ParameterError
from magswim.parameters.device import load_device


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("1Hz:100Hz:3:log", [1.0, 10.0, 100.0]),  # 10^0, 10^1, 10^2
        ("2:4:3", [2.0, 3.0, 4.0]),  # lin by default
        ("5, 10,20", [5.0, 10.0, 20.0]),  # a list, spaces allowed
        ("2 kHz", [2000.0]),  # one value with its unit
        ("7:9:1", [7.0]),  # a range of one value is its start
    ],
)
def test_frequency_range_values(text, expected):
    # the expected values are exact decimal numbers: rounding of geomspace only (1e-12)
    np.testing.assert_allclose(dv.frequency_range(text), expected, rtol=1e-12)


@pytest.mark.parametrize(
    ("text", "word"),
    [
        ("", "a list"),
        ("1:2", "a list"),
        ("1:10:3:cubic", "lin or log"),
        ("1:10:2.5", "integer num"),
        ("1:10:0", "1 to"),
        ("10:1:3", "increasing range"),
        ("0:10:3", "> 0"),
        ("3,2", "increasing values"),
        ("-1", "> 0"),
        ("5 m", "Hz"),
    ],
)
def test_frequency_range_refusals_name_the_flag(text, word):
    with pytest.raises(ParameterError, match="--frequency") as exc:
        dv.frequency_range(text)
    assert word in str(exc.value)


def test_parameter_list_checks_names_against_the_device():
    dev = load_device("example")
    got = dv.parameter_list(" joint1.stiffness, frequency ", "--vary", dev, ("frequency",))
    assert got == ["joint1.stiffness", "frequency"]
    with pytest.raises(ParameterError, match="did you mean 'joint1.stiffness'"):
        dv.parameter_list("joint1.stifness", "--vary", dev)
    with pytest.raises(ParameterError, match="each parameter path once"):
        dv.parameter_list("joint1.stiffness,joint1.stiffness", "--free", dev)
    with pytest.raises(ParameterError, match="--free"):
        dv.parameter_list(" , ", "--free", dev)


def test_bounds_in_si_with_units():
    got = dv.bounds_from(["links.length=5um:20um", "frequency=1:2kHz"])
    # 5 um = 5e-6 m, 20 um = 2e-5 m, 2 kHz = 2000 Hz (unit conversion by pint: rounding only)
    assert got["links.length"] == pytest.approx((5e-6, 2e-5), rel=1e-12)
    assert got["frequency"] == pytest.approx((1.0, 2000.0), rel=1e-12)
    assert dv.bounds_from(None) == {}


@pytest.mark.parametrize(
    ("items", "word"),
    [
        (["frequency=9"], "LO:HI"),
        (["frequency=9:3"], "LO < HI"),
        (["frequency"], "NAME=VALUE"),
        (["frequency=1:2", "frequency=3:4"], "each NAME once"),
    ],
)
def test_bad_bounds(items, word):
    with pytest.raises(ParameterError, match="--bounds") as exc:
        dv.bounds_from(items)
    assert word in str(exc.value)


def test_tolerances_are_percentages_in_0_100():
    assert dv.tolerances_from(["joint1.stiffness=20", "field.b_y=5%"]) == {
        "joint1.stiffness": 20.0,
        "field.b_y": 5.0,
    }
    for bad in ("joint1.stiffness=100", "joint1.stiffness=0", "joint1.stiffness=abc"):
        with pytest.raises(ParameterError, match="--tolerance"):
            dv.tolerances_from([bad])
