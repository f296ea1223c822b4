"""Tests of the core CLI commands: `magswim gait` and `magswim simulate`."""

import json
import subprocess
import sys

import numpy as np
import pytest

from magswim.cli.main import build_parser, main


def run_cli(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_gait_physical_flags_match_dimensionless(capsys):
    # physical Fig. 1 example (l = 1, c_t = 1, k = 0.3, h1 = 0, h2 = 1, b_x = 1, omega = 1):
    # alpha = 4.8, beta = 0, omega t_m = 4/3
    _, out_p, _ = run_cli(
        capsys,
        "gait",
        "--length",
        "1",
        "--h1",
        "0",
        "--bx",
        "1",
        "--stiffness",
        "0.3",
        "--h2",
        "1",
        "--c-t",
        "1",
        "--omega",
        "1",
        "--method",
        "march",
        "--json",
    )
    _, out_d, _ = run_cli(
        capsys,
        "gait",
        "--alpha",
        "4.8",
        "--beta",
        "0",
        "--omega",
        str(4 / 3),
        "--method",
        "march",
        "--json",
    )
    p, d = json.loads(out_p), json.loads(out_d)
    assert p["alpha"] == pytest.approx(4.8) and p["omega"] == pytest.approx(4 / 3)
    # X in units of l and V in units of l/t_m agree between the two unit systems; the
    # integrations differ only in time scaling, so agreement is to the settling tolerance 1e-8
    # (here l = 1 m and t_m = 4/3 s: X_m = X l, V_m_per_s = V l/t_m)
    assert p["X_m"] == pytest.approx(d["X_l"], rel=1e-7)
    assert p["V_m_per_s"] == pytest.approx(d["V_l_per_t_m"] * 3 / 4, rel=1e-7)
    assert p["X_norm"] == pytest.approx(d["X_norm"], rel=1e-7)
    # a physical run's keys carry their SI units; a dimensionless run's the paper's units
    assert {"X_m", "V_m_per_s", "V_body_lengths_per_s", "frequency_Hz", "t_m_s"} <= set(p)
    assert not {"X_m", "V_m_per_s", "t_m_s", "X_physical", "units"} & set(d)
    assert {"X_l", "V_l_per_t_m"} <= set(d)


def test_simulate_writes_csv_and_png(tmp_path, capsys):
    stem = tmp_path / "run"
    code, out, _ = run_cli(
        capsys, "simulate", "--t-end", "5", "--points", "51", "--out", str(stem), "--json"
    )
    assert code == 0
    summary = json.loads(out)
    data = np.loadtxt(stem.with_suffix(".csv"), delimiter=",", skiprows=1)
    assert data.shape == (51, 5)
    assert stem.with_suffix(".png").stat().st_size > 10_000
    assert stem.with_suffix(".pdf").exists()
    # the CSV has 12 digits, the JSON 10 (docs/output.md): agreement to 1e-9 relative
    final = summary["final_state"]
    assert list(final) == ["x_l", "y_l", "theta_rad", "phi_rad"]
    np.testing.assert_allclose(data[-1, 1:], list(final.values()), rtol=1e-9, atol=1e-12)
    assert summary["t_end_t_m"] == 5.0


@pytest.mark.parametrize(
    "argv",
    [
        ["gait", "--eps", "nan"],
        ["gait", "--omega", "-1"],
        ["gait", "--alpha", "1", "--stiffness", "1"],
        ["gait", "--radius", "2", "--length", "1", "--viscosity", "1e-3"],
        ["gait", "--h2", "0"],
        ["simulate", "--q0", "1,2"],
        ["simulate", "--t-end", "0"],
        ["gait", "--alpha", "abc"],
    ],
)
def test_bad_input_is_one_line_exit_2(argv, capsys):
    with pytest.raises(SystemExit) as exc:
        code = main(argv)
        raise SystemExit(code)
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and err.startswith("magswim: error:")
    assert "Traceback" not in err


def test_every_flag_of_every_command_is_documented():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    for name, p in sub.choices.items():
        for action in p._actions:
            if action.dest in ("help",):
                continue
            assert action.help, f"{name} {action.option_strings} has no help"


def test_console_script_runs():
    out = subprocess.run(
        [sys.executable, "-m", "magswim.cli.main", "--help"],
        capture_output=True,
        text=True,
        check=True,
    )
    assert "gait" in out.stdout and "simulate" in out.stdout
