"""Angular frequencies and gauss on the command line and in device files (issue 21, item 1).

pint treats the radian as dimensionless, so before this fix ``--frequency "62.83 rad/s"`` ran at
62.83 Hz; it must run at 10 Hz. The reference of each case is the same command with the value
converted by hand (f = omega / (2 pi), 1 G = 1e-4 T), so the two runs must agree to rounding.
"""

from __future__ import annotations

import json
import math
from importlib import resources

import pytest

from magswim.cli.commands._device import frequency_range, frequency_value
from magswim.cli.main import main
from magswim.parameters.device import load_device, parse_device

TWO_PI_10 = "62.83185307179586 rad/s"  # 2 pi 10 Hz to double precision


def run_json(argv, capsys):
    code = main([*argv, "--json"])
    out = capsys.readouterr()
    assert code == 0, out.err
    return json.loads(out.out)


def test_gait_frequency_in_rad_per_s_is_divided_by_two_pi(capsys):
    a = run_json(["gait", "--device", "example", "--frequency", TWO_PI_10], capsys)
    b = run_json(["gait", "--device", "example", "--frequency", "10"], capsys)
    assert a["frequency_Hz"] == pytest.approx(10.0, rel=1e-14)
    # the same solve: equal to rounding (before the fix V was 3.466 um/s against 8.115 um/s)
    assert a["V_m_per_s"] == pytest.approx(b["V_m_per_s"], rel=1e-12)
    c = run_json(["gait", "--bx", "5 mT", "--eps", "0.8", "--frequency", "3600 deg/s"], capsys)
    assert c["frequency_Hz"] == pytest.approx(10.0, rel=1e-14)


def test_theory_and_curve_frequencies_in_rad_per_s(capsys):
    a = run_json(["theory", "--device", "example", "--frequency", TWO_PI_10], capsys)
    b = run_json(["theory", "--device", "example", "--frequency", "10 Hz"], capsys)
    assert a == b
    c = run_json(
        ["curve", "--device", "example", "--frequency", f"31.41592653589793 rad/s,{TWO_PI_10}"],
        capsys,
    )
    assert c["frequency_Hz"] == pytest.approx([5.0, 10.0], rel=1e-14)
    # a range start:stop:num with units, and the --max-frequency parser of design/waveform
    f = frequency_range("6.283185307179586 rad/s:62.83185307179586 rad/s:10")
    assert f == pytest.approx([1.0 + i for i in range(10)], rel=1e-12)
    assert frequency_value("314.1592653589793 rad/s", "--max-frequency") == pytest.approx(50.0)


def _example(replace: dict[str, str]) -> str:
    text = resources.files("magswim.parameters.devices").joinpath("example.toml").read_text()
    for old, new in replace.items():
        assert old in text
        text = text.replace(old, new, 1)
    return text


def test_device_file_frequency_and_field_units(tmp_path, capsys):
    rad = parse_device(_example({"[field]": '[field]\nfrequency = "62.83 rad/s"'}))
    assert rad.field.frequency == pytest.approx(62.83 / (2 * math.pi), rel=1e-14)
    gauss = tmp_path / "gauss.toml"
    gauss.write_text(_example({'b_x = "5 mT"': 'b_x = "50 G"', 'b_y = "4 mT"': 'b_y = "40 gauss"'}))
    dev = load_device(str(gauss))
    assert (dev.field.b_x, dev.field.b_y) == pytest.approx((5e-3, 4e-3), rel=1e-14)
    a = run_json(["gait", "--device", str(gauss), "--frequency", "10"], capsys)
    b = run_json(["gait", "--device", "example", "--frequency", "10"], capsys)
    assert a["V_m_per_s"] == pytest.approx(b["V_m_per_s"], rel=1e-12)


@pytest.mark.parametrize("field", ["50 G", "50 Gs", "50 gauss", "0.005 T"])
def test_bx_flag_reads_gauss(field, capsys):
    a = run_json(["gait", "--bx", field, "--eps", "0.8"], capsys)
    b = run_json(["gait", "--bx", "5 mT", "--eps", "0.8"], capsys)
    assert a["t_m_s"] == pytest.approx(b["t_m_s"], rel=1e-12)
    assert a["V_m_per_s"] == pytest.approx(b["V_m_per_s"], rel=1e-12)


@pytest.mark.parametrize(
    "argv, word",
    [
        # dimensionless omega (in 1/t_m): a unit stays an error
        (["gait", "--alpha", "5", "--omega", "10 rad/s"], "--omega"),
        (["gait", "--device", "example", "--frequency", "10 rad^2/s"], "power 2"),
        (["gait", "--device", "example", "--frequency", "10 G"], "Hz"),
        (["gait", "--length", "10 G"], "--length"),
    ],
)
def test_refused_units_are_one_line(argv, word, capsys):
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse type errors
        code = exc.code
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and err[0].startswith("magswim: error:") and word in err[0]
