"""The one status vocabulary of :mod:`magswim.errors`: codes, labels, ``ok`` and CF flags."""

from __future__ import annotations

import numpy as np
import pytest

from magswim.errors import (
    ParameterError,
    SolverStatus,
    cf_flag_attributes,
    codes_of,
    label_of,
    ok,
    status_of,
)

# The codes written into sweep files before this module held every outcome (sweeps/storage.py
# wrote 0..8 from SolverStatus, then -1 "point_error" from sweeps/executors.py): never renumbered.
STABLE = {
    0: "success",
    1: "integration_failed",
    2: "not_settled",
    3: "not_converged",
    4: "diverged",
    5: "unstable_orbit",
    6: "unstable_parameters",
    7: "non_finite",
    8: "inaccurate",
    -1: "point_error",
}


def test_codes_and_labels_are_the_stable_ones():
    assert {s.code: s.label for s in SolverStatus} == STABLE
    assert [s.code for s in SolverStatus] == [0, 1, 2, 3, 4, 5, 6, 7, 8, -1]


def test_every_status_has_a_message_and_roundtrips():
    for s in SolverStatus:
        assert s.message and status_of(s.code) is s and status_of(s) is s
        assert label_of(s) == label_of(s.code) == s.label
        assert ok(s) is (s is SolverStatus.SUCCESS) and ok(s.code) is (s.code == 0)


def test_vectorised_over_arrays_of_codes_and_members():
    codes = np.array([[0, 5], [-1, 8]], dtype=np.int8)
    members = np.array([[status_of(int(c)) for c in row] for row in codes], dtype=object)
    expected = [["success", "unstable_orbit"], ["point_error", "inaccurate"]]
    assert label_of(codes).tolist() == expected
    assert label_of(members).tolist() == label_of(codes).tolist()
    assert ok(codes).tolist() == [[True, False], [False, False]]
    assert ok(members).tolist() == ok(codes).tolist()
    assert codes_of(members).dtype == np.int8 and np.array_equal(codes_of(members), codes)
    # a 0-d array stays an array (as PeriodicOrbit.status_codes of one point)
    zero_d = codes_of(np.array(SolverStatus.DIVERGED, dtype=object))
    assert isinstance(zero_d, np.ndarray) and zero_d.shape == () and int(zero_d) == 4


@pytest.mark.parametrize("bad", [9, -2, 1.5, "success", None])
def test_unknown_code_names_the_valid_ones(bad):
    with pytest.raises(ParameterError, match="status"):
        label_of(bad)


def test_cf_flags_derived_from_the_enumeration():
    attrs = cf_flag_attributes()
    values, meanings = attrs["flag_values"], attrs["flag_meanings"].split()
    assert dict(zip(values, meanings, strict=True)) == STABLE
    assert len(set(values)) == len(values)  # CF: flag values are distinct
    assert all(isinstance(v, int) for v in values)  # JSON-serialisable as they are
    messages = attrs["flag_messages"].split(" | ")
    assert messages[-1] == f"-1: {SolverStatus.POINT_ERROR.message}"
