"""Physical units and device files on the command line (issue: a real device in, um/s out)."""

from __future__ import annotations

import json

import pytest

from device_texts import THREE_LINK as THREE
from magswim import periodic_gait
from magswim.cli.main import main
from magswim.model.device import device_model
from magswim.parameters.device import load_device

PREFIX = "magswim: error:"


def run(argv, capsys):
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_gait_of_the_example_device(capsys):
    code, out, _ = run(["gait", "--device", "example", "--frequency", "14.6 Hz", "--json"], capsys)
    js = json.loads(out)
    ref = periodic_gait(device_model(load_device("example"), 14.6))
    assert code == 0 and js["status"] == "success"
    # the same solve through the CLI, printed to 10 significant digits (docs/output.md):
    # equal to the rounding, <= 5e-10 relative
    assert js["V_m_per_s"] == pytest.approx(ref.V, rel=6e-10)
    assert js["X_m"] == pytest.approx(ref.X, rel=6e-10)
    # by hand: L = 20 um, t_m = 0.04 s, t_k = 1/150 s, alpha 6, beta 0.2, eps 0.8 (exact
    # decimals: printed without floating-point noise)
    assert js["V_body_lengths_per_s"] == pytest.approx(ref.V / 20e-6, rel=6e-10)
    assert js["t_m_s"] == 0.04 and js["t_k_s"] == pytest.approx(1 / 150, rel=6e-10)
    assert (js["alpha"], js["beta"], js["eps"]) == (6.0, 0.2, 0.8)
    assert js["frequency_Hz"] == 14.6
    assert js["omega"] == pytest.approx(2 * 3.141592653589793 * 14.6 * 0.04, rel=6e-10)
    code, text, _ = run(["gait", "--device", "example", "--frequency", "14.6Hz"], capsys)
    # text in the device's units: um (the micro sign), um/s, Hz
    assert "\u00b5m per cycle" in text and "\u00b5m/s" in text and "body lengths/s" in text
    assert "Hz" in text


def test_unit_strings_equal_si_numbers(capsys):
    si = ["--length", "1e-5", "--c-t", "0.0015", "--stiffness", "1.875e-17", "--h1", "2e-15",
          "--h2", "1e-14", "--bx", "0.005", "--eps", "0.8", "--frequency", "14.6",
          "--json"]  # fmt: skip
    units = ["--length", "10 um", "--c-t", "1.5 mPa s", "--stiffness", "1.875e-17 N m",
             "--h1", "2e-15 A m^2", "--h2", "1e-14 A m^2", "--b-x", "5 mT", "--eps", "0.8",
             "--frequency", "14.6 Hz", "--json"]  # fmt: skip
    a = json.loads(run(["gait", *si], capsys)[1])
    b = json.loads(run(["gait", *units], capsys)[1])
    c = json.loads(run(["gait", "--device", "example", "--frequency", "14.6", "--json"], capsys)[1])
    for key in ("X_m", "V_m_per_s", "t_m_s", "alpha", "beta", "omega"):
        assert a[key] == b[key] == c[key]  # the same SI values, rounded the same way


def test_physical_defaults_are_the_example_micro_swimmer(capsys):
    code, out, _ = run(["gait", "--eps", "0.8", "--b-x", "5 mT", "--json"], capsys)
    js = json.loads(out)
    assert code == 0 and js["t_m_s"] == pytest.approx(0.04) and js["frequency_Hz"] == 10.0
    assert js["body_length_m"] == pytest.approx(20e-6)


def test_three_link_device_on_the_command_line(tmp_path, capsys):
    f = tmp_path / "three.toml"
    f.write_text(THREE)
    code, out, _ = run(["gait", "--device", str(f), "--frequency", "5", "--json"], capsys)
    js = json.loads(out)
    ref = periodic_gait(device_model(load_device(f), 5.0))
    assert code == 0 and js["V_m_per_s"] == pytest.approx(ref.V, rel=6e-10)  # 10 digits
    assert js["alpha"] is None and js["beta"] is None and len(js["t_k_s"]) == 2
    code, _, err = run(["simulate", "--device", str(f), "--frequency", "5", "--periods", "1",
                        "--no-plot", "--points", "5", "--out", str(tmp_path / "s")],
                       capsys)  # fmt: skip
    assert code == 0, err
    header = (tmp_path / "s.csv").read_text().splitlines()[0]
    assert header == "t_s,x_m,y_m,theta_rad,phi1_rad,phi2_rad"  # the JSON's names


def test_theory_and_sweep_of_a_device(tmp_path, capsys):
    code, out, _ = run(["theory", "--device", "example", "--json"], capsys)
    js = json.loads(out)
    # omega_v = sqrt(D) = sqrt(6 + 3.2 + 1.2) in 1/t_m, f_v = omega_v/(2 pi t_m) with t_m = 0.04 s
    assert js["physical"]["f_v_Hz"] == pytest.approx((10.4**0.5) / (2 * 3.141592653589793 * 0.04))
    nc = tmp_path / "d.nc"
    code, _, err = run(["sweep", "--device", "example", "--frequency", "5Hz:20Hz:3:log",
                        "--vary", "joint1.stiffness=1e-17,2e-17", "--out", str(nc),
                        "--workers", "1", "--no-progress"], capsys)  # fmt: skip
    assert code == 0, err
    import xarray as xr

    with xr.open_dataset(nc) as ds:
        assert ds["V_physical"].attrs["units"] == "m/s"
        assert ds["stiffness"].attrs["units"] == "N m/rad"
        assert ds.sizes["stiffness"] == 2 and ds.sizes["omega"] == 3


BAD_FILES = {
    "missing": ('magnetic_moment = "2e-15 A m^2"\n', "", "links[1].magnetic_moment"),
    "unknown": ("drag_ratio = 2\n", "colour = 2\n", "links[1].colour"),
    "dimension": ('length = "10 um"', 'length = "5 Hz"', "links[1].length"),
    "non-positive": ('length = "10 um"', "length = -1", "links[1].length"),
    "drag": ('c_t = "1.5 mPa s"', "c_t = 0", "links[1].c_t"),
    "malformed": ("[field]", "[field", "valid TOML"),
}


@pytest.mark.parametrize("name", sorted(BAD_FILES))
def test_bad_device_file_is_one_line(tmp_path, capsys, name):
    from importlib import resources

    text = resources.files("magswim.parameters.devices").joinpath("example.toml").read_text()
    old, new, key = BAD_FILES[name]
    f = tmp_path / "bad.toml"
    f.write_text(text.replace(old, new, 1))
    for cmd in (["gait"], ["curve"], ["theory"]):
        code, _, err = run([*cmd, "--device", str(f)], capsys)
        lines = err.strip().splitlines()
        assert code == 2 and len(lines) == 1 and lines[0].startswith(PREFIX)
        assert "bad.toml" in lines[0] and key in lines[0]


@pytest.mark.parametrize(
    "argv, word",
    [
        (["gait", "--device", "example", "--alpha", "5"], "--device"),
        (["gait", "--alpha", "5", "--frequency", "10"], "--frequency"),
        (["gait", "--device", "example", "--frequency", "10 m"], "Hz"),
        (["gait", "--device", "example", "--frequency", "1", "--omega", "2"], "one of"),
        (["gait", "--length", "5 Hz"], "--length"),
        (["gait", "--bx", "five"], "--bx"),
        (["theory", "--device", "example", "--beta", "0.1"], "--device"),
        (["sweep", "--device", "example", "--out", "x.nc"], "--frequency"),
        (
            [
                "sweep",
                "--device",
                "example",
                "--frequency",
                "1",
                "--vary",
                "joint9.k=1",
                "--out",
                "x.nc",
            ],
            "--vary",
        ),  # fmt: skip
        (
            [
                "sweep",
                "--device",
                "example",
                "--frequency",
                "1",
                "--vary",
                "joint1.stifness=1e-17",
                "--out",
                "x.nc",
            ],
            "did you mean 'joint1.stiffness'",
        ),  # fmt: skip
        (["gait", "--device", "missing.toml"], "no such file: missing.toml"),
    ],
)
def test_bad_unit_flags(tmp_path, capsys, monkeypatch, argv, word):
    monkeypatch.chdir(tmp_path)
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse type errors
        code = exc.code
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and err[0].startswith(PREFIX) and word in err[0]
