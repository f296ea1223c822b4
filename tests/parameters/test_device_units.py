"""Units of a device's plots and written files (magswim.parameters.device_units)."""

import datetime

import pytest

from magswim.errors import ParameterError
from magswim.parameters import device_units as du
from magswim.parameters.device import load_device, parse_device

EXAMPLE = du.source_text("example")


def test_file_units_are_the_units_the_file_gives():
    # expected: the unit strings typed in src/magswim/parameters/devices/example.toml
    u = du.file_units(EXAMPLE)
    assert u["link1.length"] == "um" and u["link2.length"] == "um"
    assert u["field.b_x"] == "mT" and u["field.b_y"] == "mT"
    assert u["fluid.viscosity"] == "mPa s" and u["joint1.stiffness"] == "N m"
    assert "link1.drag_ratio" not in u  # a bare number has no unit


def test_display_units_follow_the_file_then_the_magnitude():
    d = load_device("example")
    assert du.display_units(d, du.file_units(EXAMPLE)) == du.DisplayUnits("um", "mT", "Hz", "s")
    # the same device typed in mm: the plots follow the file, not the magnitude
    mm = EXAMPLE.replace('length = "10 um"', 'length = "0.01 mm"')
    assert du.display_units(parse_device(mm), du.file_units(mm)).length == "mm"
    # no file: the prefix that puts the value in [1, 1000)
    assert du.display_units(d).length == "um" and du.display_units(d).field == "mT"
    assert du.fitting_unit(2.5e-4, "length") == "um" and du.fitting_unit(0.02, "length") == "mm"
    assert du.fitting_unit(3.0, "length") == "m" and du.fitting_unit(5e-10, "length") == "nm"
    assert du.DisplayUnits("um").speed == "um/s"


def test_unit_labels_use_the_micro_sign():
    assert du.unit_label("um/s") == "µm/s" and du.unit_label("uT") == "µT"
    assert du.unit_label("mPa*s") == "mPa s" and du.unit_label("A*m**2") == "A m^2"
    assert du.unit_label("mum") == "mum"  # only a prefix u, not a u inside a name


def test_si_factors_and_formatting():
    # 1 um = 1e-6 m, 1 mT = 1e-3 T, 1 mPa s = 1e-3 Pa s (definitions of the SI prefixes)
    assert du.si_factor("um") == pytest.approx(1e-6, rel=1e-15)
    assert du.si_factor("mT") == pytest.approx(1e-3, rel=1e-15)
    assert du.si_factor("l") == 1.0 and du.si_factor("t_m") == 1.0
    assert du.format_in(1e-05, "um") == "10 um"
    assert du.format_in(0.0015, "mPa s") == "1.5 mPa s"
    assert du.format_in(1.875e-17, "N m") == "1.875e-17 N m"
    with pytest.raises(ParameterError, match="unit"):
        du.si_factor("furlongs per blorp")


def test_device_toml_writes_the_input_units_and_reads_back():
    d = load_device("example")
    text = du.device_toml(d, du.file_units(EXAMPLE))
    assert 'length = "10 um"' in text and 'b_x = "5 mT"' in text and 'b_y = "4 mT"' in text
    assert 'viscosity = "1 mPa s"' in text and "1e-05 m" not in text
    back = parse_device(text)
    assert back.links == d.links and back.joints == d.joints and back.field == d.field
    assert back.viscosity == d.viscosity
    si = du.device_toml(d)  # no units known: SI
    assert 'length = "1e-05 m"' in si and parse_device(si).links == d.links


def test_derived_device_has_its_own_name_description_and_provenance():
    start = parse_device(EXAMPLE.replace('"all" =', '"joint1.stiffness" = "estimated: x"\n"all" ='))
    fitted = start.with_values({"joint1.stiffness": 2e-17})
    day = datetime.date(2026, 1, 2)
    out = du.derived_device(fitted, start=start, how="fitted to speeds.csv",
                            changed=["joint1.stiffness"], date=day)  # fmt: skip
    assert out.name == "example (fitted)"
    assert "fitted to speeds.csv on 2026-01-02" in out.description
    assert out.sources["joint1.stiffness"] == "fitted to speeds.csv on 2026-01-02"
    assert out.sources["all"] == start.sources["all"]  # the untouched values keep theirs
    assert out.joints[0].stiffness == 2e-17
    des = du.derived_device(fitted, start=start, how="designed by magswim design --vary f",
                            changed=["frequency"], date=day)  # fmt: skip
    assert des.name == "example (designed)"
    assert des.sources["field.frequency"].startswith("designed by magswim design")


@pytest.mark.parametrize("name", ["example", "dreyfus2005", "pak2011"])
def test_every_preset_round_trips_through_its_own_units(name):
    from magswim.parameters.device import preset_names

    assert name in preset_names()
    d = load_device(name)
    back = parse_device(du.device_toml(d, du.file_units(du.source_text(name))))
    # parse_device rounds every value to 15 significant digits (quantities.to_si)
    for a, b in zip(d.links, back.links, strict=True):
        for key in ("length", "c_t", "c_n", "magnetic_moment"):
            assert getattr(b, key) == pytest.approx(getattr(a, key), rel=1e-14)
    assert back.joints == d.joints and back.field == d.field
