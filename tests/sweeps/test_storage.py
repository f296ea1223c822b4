"""What a sweep stores: the per-chunk summary, the checksum, the status attributes (from the one
status type), the physical scales and the stored dtypes of a chunk."""

from __future__ import annotations

import numpy as np

from magswim.errors import SolverStatus
from magswim.sweeps.grid import Grid
from magswim.sweeps.storage import (
    bytes_per_point,
    checksum,
    chunk_summary,
    chunk_values,
    status_attrs,
    variable_specs,
)


def test_chunk_summary_counts_only_done_points_and_successful_x_norm():
    values = {
        "done": np.array([1, 1, 1, 0, 1], dtype=np.int8),
        "status": np.array([0, 5, 0, 0, 0], dtype=np.int8),
        "X_norm": np.array([1.0, 9.0, -2.0, 100.0, np.nan]),
    }
    # by hand: 4 points done; codes 0 (three) and 5 (one); X_norm of the done successes is
    # 1, -2 and NaN (ignored): range [-2, 1]; 9 (unstable orbit) and 100 (not done) left out
    assert chunk_summary(values) == {"done": 4, "codes": {0: 3, 5: 1}, "lo": -2.0, "hi": 1.0}
    none = dict(values, status=np.full(5, -1, dtype=np.int8))
    assert chunk_summary(none)["lo"] is None and chunk_summary(none)["codes"] == {-1: 4}


def test_checksum_sees_one_bit_and_is_never_zero():
    values = {"a": np.arange(6.0), "b": np.ones(3, dtype=np.int8)}
    base = checksum(values, ["a", "b"])
    flipped = values["a"].copy()
    flipped.view(np.uint64)[2] ^= 1  # the last bit of one float
    assert checksum(dict(values, a=flipped), ["a", "b"]) != base
    assert checksum(values, ["b", "a"]) != base  # the order of the variables counts
    assert base != 0


def test_status_attributes_come_from_the_status_type():
    attrs = status_attrs()
    members = list(SolverStatus)
    assert attrs["flag_values"] == [s.code for s in members]
    assert attrs["flag_meanings"].split() == [s.label for s in members]
    assert "point_error" in attrs["flag_meanings"] and -1 in attrs["flag_values"]


def test_physical_chunk_values_in_metres_and_metres_per_second():
    grid = Grid.build(
        "physical",
        dict(length=[1e-4, 2e-4], c_t=1e-3, stiffness=1e-12, h1=0.0, h2=1e-9, b_x=5e-3,
             eps=0.4, drag_ratio=2.0, omega=[10.0, 20.0]),
    )  # fmt: skip
    chunk = grid.chunk(0)
    dimless = grid.points(chunk.start, chunk.stop)
    n = chunk.size
    res = {"X": np.linspace(0.01, 0.04, n), "V": np.linspace(0.1, 0.4, n),
           "status": np.zeros(n, dtype=np.int8), "n_harmonics": np.full(n, 12, dtype=np.int16),
           "floquet_max": np.full(n, 0.5)}  # fmt: skip
    vals = chunk_values(grid, chunk, dimless, res)
    # X [l] times l, V [l/t_m] times l/t_m, with t_m = 4 c_t l^3/(3 b_x h2) (the paper's)
    length = dimless["length"]
    t_m = 4 * 1e-3 * length**3 / (3 * 5e-3 * 1e-9)
    np.testing.assert_allclose(vals["X_physical"].ravel(), res["X"] * length, rtol=1e-15)
    np.testing.assert_allclose(vals["V_physical"].ravel(), res["V"] * length / t_m, rtol=1e-13)
    specs = variable_specs("physical")
    assert list(vals) == list(specs) and list(specs)[-1] == "done"  # done written last
    assert all(vals[k].dtype == dt for k, (dt, _, _) in specs.items())
    assert bytes_per_point("physical") == sum(v.dtype.itemsize for v in vals.values())
