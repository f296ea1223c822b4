"""The swimmer flags (:mod:`magswim.cli.commands._common`): the argparse number types, the unit
type, and which problem the flags make (dimensionless, physical or a device) with its refusals."""

from __future__ import annotations

import argparse
import math

import pytest

from magswim.cli.commands import _common as cm
from magswim.errors import ParameterError


@pytest.mark.parametrize(
    ("parse", "good", "bad"),
    [
        (cm.finite_float, {"-2.5": -2.5, "0": 0.0, "1e3": 1000.0}, ["nan", "inf", "-inf", "abc"]),
        (cm.positive_float, {"0.1": 0.1}, ["0", "-1", "nan"]),
        (cm.nonnegative_float, {"0": 0.0, "3": 3.0}, ["-1e-300", "inf"]),
        (cm.positive_int, {"1": 1, "20": 20}, ["0", "-3", "1.5", "x"]),
    ],
)
def test_number_types(parse, good, bad):
    for text, value in good.items():
        assert parse(text) == value
    for text in bad:
        with pytest.raises(argparse.ArgumentTypeError, match=repr(text).replace("+", r"\+")):
            parse(text)


def test_quantity_type_reads_units_and_names_the_flag():
    length = cm.quantity_type("length", "--length")
    # 10 um = 1e-5 m (pint's conversion: rounding only)
    assert length("10 um") == pytest.approx(1e-5, rel=1e-12) and length("2e-5") == 2e-5
    with pytest.raises(argparse.ArgumentTypeError, match="--length"):
        length("3 s")


def _args(*argv):
    parser = argparse.ArgumentParser()
    cm.add_swimmer_arguments(parser)
    return parser.parse_args(list(argv))


def test_dimensionless_defaults():
    p = cm.problem_from_args(_args("--alpha", "3"))
    g = p.inputs()
    # beta defaults to 0, eps to 0.4, omega to 1 [1/t_m] once a group is given
    assert p.mode == "dimensionless" and (g["alpha"], g["beta"]) == (3.0, 0.0)
    assert g["eps"] == 0.4 and g["omega"] == pytest.approx(1.0, rel=1e-12)
    assert p.length == 1.0 and p.given == frozenset({"alpha"})


def test_physical_frequency_from_omega_in_rad_per_s():
    p = cm.problem_from_args(_args("--length", "10 um", "--omega", str(2 * math.pi * 5)))
    assert p.mode == "physical" and p.length == pytest.approx(1e-5, rel=1e-12)
    # omega [rad/s] = 2 pi f: the field's angular frequency is the one given
    assert p.field.omega == pytest.approx(2 * math.pi * 5, rel=1e-12)


@pytest.mark.parametrize(
    ("argv", "word"),
    [
        (["--device", "example", "--alpha", "1"], "--device"),
        (["--alpha", "1", "--length", "10 um"], "not both"),
        (["--alpha", "1", "--frequency", "3"], "--frequency"),
        (["--length", "10 um", "--frequency", "3", "--omega", "2"], "one of the two"),
        (["--alpha", "1e300"], "--alpha"),
    ],
)
def test_refused_flag_combinations(argv, word):
    with pytest.raises(ParameterError, match=word):
        cm.problem_from_args(_args(*argv))
