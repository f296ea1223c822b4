"""``magswim.gait.result``: the paper's normalisation of a gait and when it applies."""

from __future__ import annotations

import numpy as np
import pytest

from magswim import ChainModel, Swimmer
from magswim.gait.result import GaitResult, PaperScales, paper_scales
from magswim.parameters.field import FourierField, OscillatingField


def test_paper_scales_of_a_physical_two_link_swimmer():
    sw = Swimmer.two_link(l=2e-5, k=3e-18, h1=1e-13, h2=4e-13, c_t=2e-3)
    s = paper_scales(ChainModel(sw, OscillatingField(5e-3, 0.5, 30.0)))
    # the paper's t_m = 4 c_t l^3/(3 b_x h2), typed out (a few ulps)
    assert s.length == 2e-5 and s.eps == 0.5
    assert s.t_m == pytest.approx(4 * 2e-3 * 2e-5**3 / (3 * 5e-3 * 4e-13), rel=1e-14)


@pytest.mark.parametrize(
    "model",
    [
        ChainModel(Swimmer.chain(3), OscillatingField()),  # not two links
        ChainModel(Swimmer.two_link(h2=-1.0), OscillatingField()),  # h2 < 0
        ChainModel(Swimmer.two_link(), OscillatingField(phase=0.3)),  # not the paper's field
        ChainModel(Swimmer.two_link(), FourierField(1.0, 1.0, by_sin=[0.4])),
    ],
)
def test_no_paper_scales_outside_the_papers_swimmer(model):
    assert paper_scales(model) is None


def test_normalised_gait_and_its_absence():
    s = PaperScales(length=2.0, t_m=4.0, eps=np.array([0.5, 0.0]))
    g = GaitResult(X=np.array([1.0, 1.0]), V=np.array([0.5, 0.5]), displacement=np.zeros((2, 2)),
                   rotation=0.0, period=2.0, method="periodic", scales=s)  # fmt: skip
    assert g.X_norm[0] == 1.0 / (0.25 * 2.0) and np.isnan(g.X_norm[1])  # eps = 0: undefined
    assert g.V_norm[0] == 0.5 * 4.0 / (0.25 * 2.0)
    bare = GaitResult(X=1.0, V=1.0, displacement=np.zeros(2), rotation=0.0, period=1.0,
                      method="march")  # fmt: skip
    assert bare.X_norm is None and bare.V_norm is None and bare.success


def test_batched_dimensionless_model_is_in_its_own_units():
    m = ChainModel.dimensionless(alpha=[1.0, 2.0], beta=0.0, eps=[0.1, 0.2], omega=1.0)
    s = paper_scales(m)
    assert (s.length, s.t_m) == (1.0, 1.0) and s.eps.tolist() == [0.1, 0.2]
