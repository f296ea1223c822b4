"""``magswim.gait.measure``: one entry point, dispatching by name to each gait method."""

from __future__ import annotations

import pytest

from magswim import ChainModel
from magswim.errors import ParameterError
from magswim.gait.measure import GAIT_METHODS, measure_gait
from magswim.gait.periodic import periodic_gait


def test_dispatches_to_the_named_method_and_passes_options():
    model = ChainModel.dimensionless(alpha=5.0, beta=0.0, eps=0.4, omega=1.2)
    assert set(GAIT_METHODS) == {"march", "periodic"}
    g = measure_gait(model, method="periodic", n_harmonics=12)
    ref = periodic_gait(model, n_harmonics=12)
    assert g.method == "periodic" and g.extra["n_harmonics"] == 12 and g.X == ref.X


def test_unknown_method_names_the_valid_ones():
    with pytest.raises(ParameterError, match="march, periodic"):
        measure_gait(ChainModel.dimensionless(alpha=1.0, beta=0.0, eps=0.1, omega=1.0), "rk4")
