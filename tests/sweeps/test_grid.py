"""The lazy grid: chunks tile the flat index range, points equal the outer product, nothing of
the grid's size is built, and axes must increase."""

from __future__ import annotations

import numpy as np
import pytest

from magswim.errors import ParameterError
from magswim.sweeps.grid import Grid, chunk_shape

AXES = dict(
    alpha=[1.0, 2.0, 3.0], beta=[0.0, 0.5], eps=0.4, drag_ratio=2.0, omega=np.arange(1, 8.0)
)


@pytest.mark.parametrize("chunk_size", [1, 3, 7, 8, 13, 14, 41, 42, 1000])
def test_chunks_tile_the_grid_in_order(chunk_size):
    g = Grid.build("dimensionless", AXES, chunk_size)
    flat = np.arange(g.size).reshape(g.shape)
    seen = []
    for k in range(g.n_chunks):
        c = g.chunk(k)
        assert 0 < c.size <= chunk_size
        # the region holds exactly the flat indices [start, stop): a contiguous block
        np.testing.assert_array_equal(flat[c.region].ravel(), np.arange(c.start, c.stop))
        seen.append((c.start, c.stop))
    assert seen[0][0] == 0 and seen[-1][1] == g.size
    assert all(a[1] == b[0] for a, b in zip(seen, seen[1:], strict=False))


def test_points_equal_the_outer_product():
    g = Grid.build("dimensionless", AXES, 5)
    mesh = np.meshgrid(*(np.atleast_1d(AXES[a]) for a in g.axes), indexing="ij")
    c = g.chunk(3)
    pts = g.points(c.start, c.stop)
    for a, m in zip(g.axes, mesh, strict=True):
        np.testing.assert_array_equal(pts[a], m.ravel()[c.start : c.stop])


def test_a_huge_grid_is_never_built():
    # 1e12 points: building any array of the grid's size would need 8 TB
    big = dict(alpha=np.linspace(1, 2, 10_000), beta=0.0, eps=0.4, drag_ratio=2.0,
               omega=np.geomspace(0.01, 100, 100_000))  # fmt: skip
    g = Grid.build("dimensionless", big, 1000)
    assert g.size == 10**9 and g.n_chunks == 10**4 * 100
    last = g.chunk(g.n_chunks - 1)
    assert last.stop == g.size
    pts = g.points(last.start, last.stop)
    assert pts["alpha"][-1] == 2.0 and pts["omega"][-1] == pytest.approx(100.0)


def test_chunk_shape_keeps_trailing_axes_whole():
    assert chunk_shape((3, 2, 1, 1, 7), 14) == (1, 2, 1, 1, 7)
    assert chunk_shape((3, 2, 1, 1, 7), 13) == (1, 1, 1, 1, 7)
    assert chunk_shape((3, 2, 1, 1, 7), 5) == (1, 1, 1, 1, 5)
    assert chunk_shape((3, 2, 1, 1, 7), 100) == (3, 2, 1, 1, 7)


@pytest.mark.parametrize("bad", [[5.0, 1.0], [1.0, 1.0], [1.0, 3.0, 2.0]])
def test_axes_must_increase(bad):
    with pytest.raises(ParameterError, match="increasing"):
        Grid.build("dimensionless", dict(AXES, alpha=bad))


def test_a_chunk_size_above_the_grid_is_the_grid():
    g = Grid.build("dimensionless", AXES, 10**40)  # e.g. --chunk-size 1010...10
    assert g.chunk_size == g.size == 42 and g.n_chunks == 1
