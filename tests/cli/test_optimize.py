"""``magswim optimize`` (:mod:`magswim.cli.commands.optimize`): cases, output, errors."""

from __future__ import annotations

import json
import math
import re

import pytest

from magswim.cli.main import main


def run(argv, capsys):
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_optimize_cases_equal_the_design_cases():
    # the command spells the cases out to avoid importing scipy.optimize at start-up
    from magswim.cli.commands import optimize
    from magswim.design.optimum import CASES

    assert optimize.CASES == CASES


@pytest.mark.parametrize(
    ("case", "alpha", "beta", "omega_v", "v_norm"),
    [
        # the paper's closed forms (p. 3): case I alpha = 5, omega_v = sqrt 5, V = 0.05 eps^2 l/t_m;
        # case II beta = 1/3, omega_v = 4/sqrt 3, V = 0.08 (V printed to 1 digit: 5e-3 absolute)
        ("I", 5.0, 0.0, math.sqrt(5.0), 0.05),
        ("ii", 0.0, 1.0 / 3.0, 4.0 / math.sqrt(3.0), 0.08),  # the case is read in any case
    ],
)
def test_json_is_the_papers_optimum(case, alpha, beta, omega_v, v_norm, capsys):
    code, out, err = run(["optimize", "--case", case, "--json"], capsys)
    res = json.loads(out)
    assert code == 0 and err == "" and res["case"] == case.upper() and res["stable"] is True
    # the optimiser's tolerance (design/optimum) gives the closed form to ~1e-8 relative; the
    # JSON's 10 digits are below that, so 1e-6 is the optimiser, with margin
    assert res["alpha"] == pytest.approx(alpha, rel=1e-6, abs=1e-6)
    assert res["beta"] == pytest.approx(beta, rel=1e-6, abs=1e-6)
    assert res["omega_v"] == pytest.approx(omega_v, rel=1e-6)
    assert res["V_norm"] == pytest.approx(v_norm, abs=5e-3)
    # V = omega X/(2 pi) at the optimum (the same point in the JSON's 10 digits)
    assert res["V_norm"] == pytest.approx(res["omega_v"] * res["X_norm"] / (2 * math.pi), rel=1e-8)


def test_text_is_two_lines_with_units(capsys):
    code, out, _ = run(["optimize", "--case", "III"], capsys)
    lines = out.splitlines()
    assert code == 0 and len(lines) == 2
    # the paper's case III (p. 3): alpha ~ -2.7, beta ~ 0.45, omega_v ~ 1.82 (printed digits)
    m = re.fullmatch(r"case III: alpha = (\S+), beta = (\S+), omega_v = (\S+) \[1/t_m\]", lines[0])
    assert m is not None
    alpha, beta, omega_v = (float(g) for g in m.groups())
    # half a unit of the paper's last printed digit
    assert alpha == pytest.approx(-2.7, abs=0.05) and beta == pytest.approx(0.45, abs=0.005)
    assert omega_v == pytest.approx(1.82, abs=0.005)
    assert "[eps^2 l/t_m]" in lines[1] and "(stable;" in lines[1]


def test_unknown_case_is_exit_2_one_line(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["optimize", "--case", "IV"])
    err = capsys.readouterr().err
    assert exc.value.code == 2 and err.count("\n") == 1 and err.startswith("magswim: error:")
    assert "--case" in err
