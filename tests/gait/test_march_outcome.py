"""``magswim.gait.march_outcome``: what a march settled into (stability and branch)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from magswim import ChainModel
from magswim.errors import NumericalError, SolverStatus
from magswim.gait.march_outcome import _angle_distance, _classified
from magswim.gait.result import GaitResult
from magswim.solvers.periodic import periodic_orbit


@dataclass
class Run:
    model: ChainModel
    mono: np.ndarray
    q_start: np.ndarray
    atol_X: float = 1e-12  # noqa: N815


def _result(X: float) -> GaitResult:  # noqa: N803
    return GaitResult(X=X, V=X, displacement=np.zeros(2), rotation=0.0, period=1.0,
                      method="march", message="settled")  # fmt: skip


def test_angles_are_compared_modulo_two_pi():
    d = _angle_distance(np.array([0.1, 2 * np.pi - 0.1]), np.array([0.1 + 4 * np.pi, -0.1]))
    assert d == pytest.approx(0.0, abs=1e-12)
    assert _angle_distance(np.array([np.pi]), np.array([0.0])) == pytest.approx(np.pi)


def test_unstable_period_map_raises_and_the_papers_orbit_is_the_straight_branch():
    model = ChainModel.dimensionless(alpha=5.0, beta=0.0, eps=0.4, omega=2.0)
    ref = periodic_orbit(model)
    start = np.array([0.0, 0.0, *ref.shape_at(0.0)])
    with pytest.raises(NumericalError) as err:
        _classified(_result(float(ref.X)), Run(model, np.diag([1.5, 0.2]), start))
    assert err.value.status is SolverStatus.UNSTABLE_ORBIT
    out = _classified(_result(float(ref.X)), Run(model, np.diag([0.5, 0.1]), start))
    # the march's start state is the periodic solver's orbit: the same branch
    assert out.extra["branch"] == "straight" and out.extra["periodic_status"] == "success"
    assert out.message.startswith("settled; stable (max |Floquet multiplier| = 0.5)")
