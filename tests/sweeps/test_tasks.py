"""The worker tasks: a chunk solved is the periodic solver on its points, a point the solver
rejects alone gets ``point_error`` (the batch bisected to it), and a waveform's shape."""

from __future__ import annotations

import numpy as np
import pytest

from magswim.errors import ParameterError, SolverStatus
from magswim.model.chain import ChainModel
from magswim.parameters.field import FourierField
from magswim.solvers.periodic import periodic_orbit
from magswim.sweeps.grid import Grid
from magswim.sweeps.tasks import COEFFICIENTS, solve_chunk, solve_points, waveform_shape


def test_solve_chunk_is_the_solver_on_the_chunk_s_points():
    grid = Grid.build("dimensionless", dict(alpha=[1.0, 5.0, 20.0], beta=0.0, eps=0.4,
                                            drag_ratio=2.0, omega=[0.5, 2.0]), 2)  # fmt: skip
    values = solve_chunk(grid, 1, {})  # alpha = 5: omega 0.5 and 2
    orb = periodic_orbit(ChainModel.dimensionless(alpha=5.0, beta=0.0, eps=0.4,
                                                  omega=np.array([0.5, 2.0])))  # fmt: skip
    np.testing.assert_array_equal(values["X"].ravel(), orb.X)  # the same batched solve
    assert values["X"].shape == grid.chunk(1).shape and values["done"].all()


def test_solve_points_bisects_to_the_bad_point():
    n = 9
    omega = np.linspace(0.2, 3.0, n)
    omega[6] = 1e-320
    res = solve_points(np.full(n, 5.0), np.zeros(n), np.full(n, 0.4), omega, np.full(n, 2.0))
    assert list(np.flatnonzero(res["status"] != 0)) == [6]
    assert res["status"][6] == SolverStatus.POINT_ERROR.code
    assert np.all(np.isfinite(np.delete(res["X"], 6)))


def test_waveform_shape_divides_by_the_amplitude_of_b_y():
    assert COEFFICIENTS == ("bx_cos", "bx_sin", "by_cos", "by_sin")
    field = FourierField(1.0, 2.0, bx_cos=[0.1], by_sin=[0.3, 0.4])
    shape = waveform_shape(field)
    # sqrt(0.3^2 + 0.4^2) = 0.5 (b_x's oscillation does not count)
    np.testing.assert_allclose(shape["by_sin"], [0.6, 0.8], rtol=1e-15)
    np.testing.assert_allclose(shape["bx_cos"], [0.2, 0.0], rtol=1e-15)
    assert shape["bx_mean"] == 1.0 and shape["by_mean"] == 0.0
    with pytest.raises(ParameterError, match="oscillates"):
        waveform_shape(FourierField(1.0, 2.0, bx_cos=[0.1]))


def test_no_sweeps_module_imports_one_above_it():
    """The import cycle executors <-> storage <-> store is gone (issue 22): the order documented
    in the package's docstring, lowest first, is the import order."""
    import ast
    import re
    from pathlib import Path

    import magswim.sweeps as pkg

    text = " ".join(pkg.__doc__.split())
    listed = re.search(r"Modules, lowest first: (.*?); none imports", text).group(1)
    order = re.findall(r"``(\w+)``", listed)
    root = Path(pkg.__file__).parent
    assert sorted(order) == sorted(p.stem for p in root.glob("*.py") if p.stem != "__init__")
    for i, name in enumerate(order):
        tree = ast.parse((root / f"{name}.py").read_text())
        used = {n.module.split(".")[2] for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)
                and (n.module or "").startswith("magswim.sweeps.")}  # fmt: skip
        used |= {a.name for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)
                 and n.module == "magswim.sweeps" for a in n.names}  # fmt: skip
        assert used <= set(order[:i]), (name, used - set(order[:i]))
