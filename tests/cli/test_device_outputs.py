"""What ``magswim design --out`` and ``magswim fit --out`` write: one best frequency, plots in the
allowed range beside the starting device, files with their own name, provenance and units."""

import datetime
import json

import numpy as np
import pytest

from magswim.cli.main import main
from magswim.design.curve import device_curve
from magswim.parameters.device import load_device


def test_design_outputs_agree_and_stay_in_the_allowed_range(tmp_path, capsys, monkeypatch):
    from magswim.plotting import device_plots

    seen = {}
    real = device_plots.write_curve_plot

    def spy(curve, out, **kwargs):
        seen.update(curve=curve, **kwargs)
        return real(curve, out, **kwargs)

    monkeypatch.setattr(device_plots, "write_curve_plot", spy)
    code = main(["design", "--device", "example", "--vary", "joint1.stiffness,frequency",
                 "--max-frequency", "50Hz", "--json", "--out", str(tmp_path / "d")])  # fmt: skip
    js = json.loads(capsys.readouterr().out)
    assert code == 0
    f_best = js["parameters"]["frequency"]["value_Hz"]
    # one best frequency: the plot marks the design's frequency and speed, not a grid point's
    # (the JSON holds 10 significant digits, docs/output.md: rounding <= 5e-10 relative)
    assert seen["best"][0] == pytest.approx(f_best, rel=6e-10) and seen["best_label"] == "design"
    assert seen["best"][1] == pytest.approx(js["V_m_per_s"], rel=1e-9)
    # the plot spans the searched range, capped at --max-frequency
    f = seen["curve"].frequency_Hz
    assert f.max() == pytest.approx(50.0) and f.min() == pytest.approx(js["frequency_range_Hz"][0])
    # the starting device's curve beside the designed one, and its own best point
    assert seen["start"].device.name == "example"
    given = (js["frequency_given_Hz"], js["V_given_m_per_s"])
    assert seen["start_best"] == pytest.approx(given, rel=6e-10)
    assert seen["units"].speed == "um/s"
    designed = load_device(tmp_path / "d" / "designed.toml")
    text = (tmp_path / "d" / "designed.toml").read_text()
    assert designed.name == "example (designed)" and seen["curve"].device.name == designed.name
    assert designed.field.frequency == pytest.approx(f_best, rel=6e-10)
    today = datetime.date.today().isoformat()
    src = designed.sources["joint1.stiffness"]
    assert src.startswith("designed by magswim design --device example --vary") and today in src
    assert 'length = "10 um"' in text and 'b_x = "5 mT"' in text  # the preset's units
    assert "The worked example" not in designed.description


def test_fitted_file_has_its_own_name_provenance_and_units(tmp_path, capsys):
    d = load_device("example")
    f = np.array([2.0, 4.0, 8.0, 16.0, 32.0, 64.0])
    v = device_curve(d, f).V_m_per_s * 1e6
    data = tmp_path / "speeds.csv"
    data.write_text(
        "frequency_Hz,speed_um_per_s\n" + "".join(f"{a},{b}\n" for a, b in zip(f, v, strict=True))
    )
    # a device file whose stiffness was estimated, in um and mT
    from magswim.parameters.device_units import source_text

    text = source_text("example").replace(
        '"all" =', '"joint1.stiffness" = "estimated: a guess"\n"all" ='
    ).replace('name = "example"', 'name = "guess"')  # fmt: skip
    start = tmp_path / "guess.toml"
    start.write_text(text)
    code = main(["fit", str(data), "--device", str(start), "--free", "joint1.stiffness",
                 "--no-profile", "--out", str(tmp_path / "fit")])  # fmt: skip
    capsys.readouterr()
    assert code == 0
    out = (tmp_path / "fit" / "fitted.toml").read_text()
    fitted = load_device(tmp_path / "fit" / "fitted.toml")
    assert fitted.name == "guess (fitted)"
    today = datetime.date.today().isoformat()
    assert fitted.sources["joint1.stiffness"] == f"fitted to speeds.csv on {today}"
    assert "estimated" not in out
    assert f"fitted to speeds.csv on {today}" in fitted.description
    assert 'length = "10 um"' in out and "1e-05 m" not in out and 'b_y = "4 mT"' in out
    # noise-free data from the example's own stiffness: the fit recovers it
    assert fitted.joints[0].stiffness == pytest.approx(1.875e-17, rel=1e-5)
