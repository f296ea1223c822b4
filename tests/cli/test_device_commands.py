"""The device commands ``curve``, ``fit``, ``design`` together (one per module: test_<name>.py)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from magswim.cli.main import main
from magswim.design.curve import device_curve
from magswim.parameters.device import load_device

PREFIX = "magswim: error:"


def run(argv, capsys):
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


def _data(tmp_path, err=True):
    d = load_device("example")
    f = np.array([2.0, 4.0, 8.0, 16.0, 32.0, 64.0])
    v = device_curve(d, f).V_m_per_s * 1e6
    rng = np.random.default_rng(7)
    meas = v * (1 + 0.02 * rng.standard_normal(v.size))
    lines = ["frequency_Hz,speed_um_per_s" + (",speed_err_um_per_s" if err else "")]
    lines += [
        f"{a},{b}" + (f",{0.02 * c}" if err else "") for a, b, c in zip(f, meas, v, strict=True)
    ]
    p = tmp_path / "speeds.csv"
    p.write_text("\n".join(lines) + "\n")
    return p


def test_fit_json_and_outputs(tmp_path, capsys):
    data = _data(tmp_path)
    code, out, _ = run(
        ["fit", str(data), "--device", "example", "--free", "joint1.stiffness", "--json",
         "--out", str(tmp_path / "fit")], capsys)  # fmt: skip
    assert code == 0
    js = json.loads(out)
    p = js["parameters"]["joint1.stiffness"]
    # generated from the example device's own stiffness 1.875e-17 N m with 2 % noise
    assert p["unit"] == "N m" and p["ci95_N_m"][0] < 1.875e-17 < p["ci95_N_m"][1]
    assert js["dof"] == 5 and js["n_points"] == 6 and js["identifiable"] is True
    fitted = load_device(tmp_path / "fit" / "fitted.toml")
    # the JSON holds 10 significant digits (docs/output.md): rounding <= 5e-10 relative
    assert fitted.joints[0].stiffness == pytest.approx(p["value_N_m"], rel=6e-10)
    assert (tmp_path / "fit" / "fit.png").exists()


def test_fit_warns_when_not_identifiable(tmp_path, capsys):
    data = _data(tmp_path, err=False)
    code, out, _ = run(
        ["fit", str(data), "--device", "example", "--free",
         "joint1.stiffness,fluid.viscosity", "--no-profile"], capsys)  # fmt: skip
    assert code == 0 and "not separately identifiable" in out and "fluid.viscosity" in out


BAD = [
    (["curve", "--device", "nope"], "device"),
    (["curve", "--device", "example", "--frequency", "5Hz:1Hz:3"], "increasing"),
    (["curve", "--device", "example", "--frequency", "5 m"], "Hz"),
    (["curve", "--device", "example", "--frequency", "1:10:1000000000"], "1 to"),
    (["curve", "--device", "example", "--frequency", "-3"], "frequency"),
    (["fit", "{data}", "--device", "example", "--free", "joint9.stiffness"], "--free"),
    (
        ["fit", "{data}", "--device", "example", "--free", "joint1.stifness"],
        "did you mean 'joint1.stiffness'",
    ),  # fmt: skip
    (
        ["design", "--device", "example", "--vary", "joint1.stifness,frequency"],
        "did you mean 'joint1.stiffness'",
    ),  # fmt: skip
    (["design", "--device", "example", "--vary", "frequncy"], "did you mean 'frequency'"),
    (["curve", "--device", "missing.toml"], "no such file: missing.toml"),
    (["curve", "--device", "exampel"], "did you mean 'example'"),
    (["fit", "{data}", "--device", "example", "--free", ""], "--free"),
    (["fit", "{tmp}/none.csv", "--device", "example", "--free", "joint1.stiffness"], "data"),
    (["fit", "{bad}", "--device", "example", "--free", "joint1.stiffness"], "line 2"),
    (["design", "--device", "example", "--vary", "frequency", "--bounds", "frequency=9"], "LO:HI"),
    (
        [
            "design",
            "--device",
            "example",
            "--vary",
            "frequency",
            "--bounds",
            "frequency=100Hz:200Hz",
        ],
        "start value",
    ),  # fmt: skip
    (["design", "--device", "example", "--vary", "frequency", "--tolerance", "x=200"], "tolerance"),
    (["design", "--device", "example", "--vary", "frequency", "--max-frequency", "0"], "frequency"),
    (["design", "--device", "pak2011", "--vary", "joint1.stiffness", "--max-frequency=1e-9"],
     "the device's frequency"),  # issue 21: SciPy's "An upper bound is less than ..." before
]  # fmt: skip


@pytest.mark.parametrize(
    "argv, word", BAD, ids=[" ".join(b[0][:3]) + f" {i}" for i, b in enumerate(BAD)]
)
def test_bad_input_is_one_line_exit_2(tmp_path, capsys, argv, word):
    data = _data(tmp_path)
    bad = tmp_path / "bad.csv"
    bad.write_text("frequency_Hz,speed_um_per_s\n1,abc\n")
    argv = [a.format(tmp=tmp_path, data=data, bad=bad) for a in argv]
    code, _, err = run(argv, capsys)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(PREFIX) and word in lines[0]


def test_vary_and_free_help_list_the_valid_names(capsys):
    for cmd in ("design", "fit"):
        with pytest.raises(SystemExit):
            main([cmd, "--help"])
        text = " ".join(capsys.readouterr().out.split())
        for name in ("linkN.length|c_t|drag_ratio|magnetic_moment", "jointN.stiffness",
                     "field.b_x|b_y", "fluid.viscosity", "links.length"):  # fmt: skip
            assert name in text, (cmd, name)
    with pytest.raises(SystemExit):
        main(["design", "--help"])
    assert "frequency and parameter paths" in " ".join(capsys.readouterr().out.split())


def test_fit_text_in_the_device_units(tmp_path, capsys):
    # the example device's field is 5 mT and its links 10 um: a fitted b_y reads in mT
    code, out, _ = run(["fit", str(_data(tmp_path)), "--device", "example", "--free",
                        "field.b_y", "--no-profile"], capsys)  # fmt: skip
    assert code == 0
    line = next(x for x in out.splitlines() if "field.b_y =" in x)
    value = float(line.split("=")[1].split()[0])
    # the data are the example's own speeds (b_y = 4 mT) with 2 % noise: 4 mT to a few %
    assert line.split("=")[1].split()[1] == "mT" and abs(value - 4.0) < 0.2
