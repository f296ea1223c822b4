"""The "periodic" gait method and its use by ``magswim gait``."""

from __future__ import annotations

import json

import numpy as np
import pytest

from magswim.cli.main import main
from magswim.errors import NumericalError, SolverStatus
from magswim.gait import GAIT_METHODS, march_gait, measure_gait, periodic_gait
from magswim.model.chain import ChainModel
from magswim.parameters.field import OscillatingField
from magswim.parameters.swimmer import Swimmer


def test_registered_and_default_in_cli():
    assert GAIT_METHODS["periodic"] is periodic_gait
    from magswim.cli.commands import gait

    assert gait.DEFAULT_METHOD == "periodic"


def test_physical_fig1_swimmer_matches_march():
    """The paper's Fig. 1 example in SI-like units (c_t = 1): periodic vs time-marching."""
    model = ChainModel(Swimmer.two_link(k=0.3, h1=0.0, h2=1.0), OscillatingField(1.0, 0.4, 1.0))
    per = measure_gait(model, method="periodic")
    ref = march_gait(model, rtol_X=1e-11, method="DOP853", rtol=1e-12, atol=1e-14)
    assert per.method == "periodic" and per.status is SolverStatus.SUCCESS
    # marching settles to 1e-11 and integrates at rtol 1e-12: 1e-9 is the target
    assert per.X == pytest.approx(ref.X, rel=1e-9)
    assert per.V == pytest.approx(per.X / (2 * np.pi / 1.0), rel=1e-14)
    assert per.extra["n_harmonics"] >= 8
    assert len(per.extra["floquet_multipliers"]) == 2
    assert max(abs(m) for m in per.extra["floquet_multipliers"]) < 1


def test_failure_raises_for_single_point_and_reports_for_batch():
    with pytest.raises(NumericalError, match="eq. \\(5\\)"):
        periodic_gait(ChainModel.dimensionless(alpha=-2.0, beta=0.0, eps=0.4, omega=1.0))
    res = periodic_gait(
        ChainModel.dimensionless(alpha=np.array([-2.0, 5.0]), beta=0.0, eps=0.4, omega=1.0)
    )
    assert res.status is SolverStatus.UNSTABLE_PARAMETERS
    assert np.isnan(res.X[0]) and np.isfinite(res.X[1])
    assert list(res.extra["point_status"]) == [
        SolverStatus.UNSTABLE_PARAMETERS,
        SolverStatus.SUCCESS,
    ]


def test_cli_gait_json_has_harmonics_and_multipliers(capsys):
    assert main(["gait", "--alpha", "5", "--omega", "2.236", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["method"] == "periodic"
    assert out["n_harmonics"] >= 8
    assert len(out["floquet_multipliers"]) == 2


def test_cli_gait_unstable_is_one_line_exit_2(capsys):
    assert main(["gait", "--alpha", "-3", "--omega", "1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "eq. (5)" in err[0]


def test_normalised_gait_does_not_depend_on_the_units():
    # the example device (SI, given with unit strings) and the same swimmer in the paper's
    # dimensionless units: X_norm and V_norm agree to the solver's 1e-9, whatever X's unit
    import math

    from magswim.model.device import device_model
    from magswim.parameters.device import load_device

    si = periodic_gait(device_model(load_device("example"), 14.6))
    dim = periodic_gait(
        ChainModel.dimensionless(alpha=6.0, beta=0.2, eps=0.8, omega=2 * math.pi * 14.6 * 0.04)
    )
    assert si.X_norm == pytest.approx(dim.X_norm, rel=1e-9)
    assert si.V_norm == pytest.approx(dim.V_norm, rel=1e-9)
    # X is in metres for the device (l = 10 um), in l for the dimensionless model
    assert si.X == pytest.approx(dim.X * 1e-5, rel=1e-9)
