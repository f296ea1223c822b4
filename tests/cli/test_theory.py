"""``magswim theory`` and ``magswim optimize``."""

from __future__ import annotations

import json

import numpy as np
import pytest

from magswim import theory
from magswim.cli.main import main


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_theory_json_keys_and_values(capsys):
    out = _json(capsys, ["theory", "--alpha", "5", "--omega", "2", "--json"])
    for key in (
        "stable",
        "eigenvalues",
        "omega_x",
        "omega_v",
        "X_max_norm",
        "V_max_norm",
        "X_norm",
        "V_norm",
    ):
        assert key in out
    assert out["stable"] is True
    # the CLI must print the library's values, to 12 significant digits (closed forms,
    # docs/output.md): agreement to the rounding, <= 5e-12 relative
    assert out["omega_v"] == pytest.approx(np.sqrt(5), rel=6e-12)
    assert out["omega_x"] == pytest.approx(theory.omega_x(alpha=5.0, beta=0.0), rel=6e-12)
    assert out["V_norm"] == pytest.approx(theory.V_norm(omega=2.0, alpha=5.0, beta=0.0), rel=6e-12)
    assert out["X_max_norm"] == pytest.approx(theory.X_max_norm(alpha=5.0, beta=0.0), rel=6e-12)
    assert "units" not in out  # the units are in the names (docs/output.md)
    lam = sorted(e["real"] for e in out["eigenvalues"])
    # A = [[3, 5.5], [-8, -13]] at alpha = 5: eigenvalues -5 +- sqrt(20)
    assert lam == pytest.approx([-5 - np.sqrt(20), -5 + np.sqrt(20)], rel=1e-12)


def test_theory_without_omega_has_no_X_norm(capsys):
    out = _json(capsys, ["theory", "--alpha", "0", "--beta", "0.3333333", "--json"])
    assert "X_norm" not in out and "V_norm" not in out
    assert out["V_max_norm"] == pytest.approx(0.08, rel=1e-6)


def test_theory_unstable_gives_nulls(capsys):
    out = _json(capsys, ["theory", "--alpha", "-10", "--omega", "1", "--json"])
    assert out["stable"] is False
    assert out["omega_v"] is None and out["V_max_norm"] is None and out["X_norm"] is None


def test_theory_text_output(capsys):
    assert main(["theory", "--alpha", "5"]) == 0
    assert "omega_v = 2.23607" in capsys.readouterr().out


@pytest.mark.parametrize("case", ["I", "II", "III", "iii"])
def test_optimize_json(capsys, case):
    out = _json(capsys, ["optimize", "--case", case, "--json"])
    for key in ("alpha", "beta", "omega_v", "V_norm"):
        assert isinstance(out[key], float)
    assert out["V_norm"] == pytest.approx(theory.V_max_norm(alpha=out["alpha"], beta=out["beta"]))


def test_optimize_text(capsys):
    assert main(["optimize", "--case", "II"]) == 0
    assert "beta = 0.333333" in capsys.readouterr().out


def test_bad_flags_exit_2(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["optimize", "--case", "IV"])
    assert exc.value.code == 2
    with pytest.raises(SystemExit) as exc:
        main(["theory", "--alpha", "nan"])
    assert exc.value.code == 2
    with pytest.raises(SystemExit) as exc:
        main(["theory", "--alpha", "1", "--omega", "-1"])
    assert exc.value.code == 2


@pytest.mark.parametrize("cmd", ["theory", "optimize"])
def test_every_flag_help_gives_unit(cmd):
    import argparse

    from magswim.cli.main import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    actions = [a for a in sub.choices[cmd]._actions if a.dest != "help"]
    assert actions
    for a in actions:
        assert any(u in a.help for u in ("dimensionless", "1/t_m", "no unit", "[Hz]")), a.dest


def test_theory_of_a_device_file_with_a_frequency(capsys):
    # the randomised run: `theory --device pak2011` (a file with frequency = 35 Hz) was an
    # internal error in the text output (the flag's frequency, None, printed). V at the file's
    # frequency is the leading order eq. (8) there: the f_v of the file is 35 Hz, so V = V_max
    from magswim.cli.main import main

    assert main(["theory", "--device", "pak2011", "--json"]) == 0
    ph = json.loads(capsys.readouterr().out)["physical"]
    assert ph["frequency_Hz"] == 35.0
    assert ph["V_m_per_s"] == pytest.approx(ph["V_max_m_per_s"], rel=1e-3)
    assert main(["theory", "--device", "pak2011"]) == 0
    out = capsys.readouterr().out
    assert "at f = 35 Hz: V = " in out
