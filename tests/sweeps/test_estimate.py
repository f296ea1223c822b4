"""Size of a sweep before it starts: the estimate and the ``max_points`` refusal."""

from __future__ import annotations

import pytest

from magswim.errors import ParameterError
from magswim.sweeps import sweep
from magswim.sweeps.estimate import SECONDS_PER_POINT, STORE_BYTES_PER_POINT, check_size, estimate


def test_estimate_scales_with_points_and_workers():
    e = estimate(10**6, 2)
    # the definition: points x measured seconds per point per core / cores
    assert e.seconds == pytest.approx(10**6 * SECONDS_PER_POINT / 2)
    assert e.disk_bytes == pytest.approx(10**6 * STORE_BYTES_PER_POINT)
    assert "1,000,000 points" in str(e) and "2 workers" in str(e)


def test_above_max_points_is_refused_with_the_estimate():
    with pytest.raises(ParameterError, match="estimate: 2,000 points") as exc:
        check_size(2000, 1, 1000)
    assert "--max-points" in str(exc.value)
    with pytest.raises(ParameterError, match="max_points"):
        sweep(alpha=[1.0, 2.0], omega=[1.0, 2.0, 3.0], max_points=5, n_workers=1)
    assert sweep(alpha=[1.0, 2.0], omega=[1.0, 2.0], max_points=4, n_workers=1).sizes["omega"] == 2
