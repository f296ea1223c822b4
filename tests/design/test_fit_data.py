"""Reading a measured speed curve (magswim.design.fit_data): the CSV reader and its limits."""

from __future__ import annotations

import pytest

from magswim.design.fit import read_speed_csv
from magswim.errors import ParameterError


@pytest.mark.parametrize(
    "rows, match",
    [
        ("frequency_Hz,speed_um_per_s\n1,abc\n2,3\n", "line 2 speed_um_per_s"),
        ("frequency_Hz,speed_um_per_s\n-1,2\n2,3\n", "frequency_Hz"),
        ("frequency_Hz,speed_um_per_s\n0,2\n2,3\n", "frequency_Hz"),
        ("frequency_Hz,speed_um_per_s\n2,2\n2,3\n", "duplicated"),
        ("frequency_Hz,speed_um_per_s\n1,nan\n2,3\n", "finite"),
        ("freq,speed_um_per_s\n1,2\n", "frequency_Hz"),
        ("frequency_Hz,speed_um_per_s,speed_err_um_per_s\n1,2,0\n2,3,1\n", "speed_err"),
    ],
)
def test_bad_data(tmp_path, rows, match):
    f = tmp_path / "d.csv"
    f.write_text(rows)
    with pytest.raises(ParameterError, match=match):
        read_speed_csv(f)


@pytest.mark.parametrize(
    "text, match",
    [
        ("frequency_Hz,speed_um_per_s\n1,2,3\n2,3\n", "line 2=.*must be 2 cells.*3 found"),
        ("frequency_Hz,speed_um_per_s\n1,2\n2\n", "line 3"),
        ("frequncy_Hz,speed_um_per_s\n1,2\n", "columns found: frequncy_Hz, speed_um_per_s"),
        ("frequency_Hz,speed_um_per_s,speed_err_um_per_s\n1,2,1e-300\n2,3,1\n", "speed_err"),
        ("frequency_Hz,speed_um_per_s\n1,1e300\n2,3\n", "speed_um_per_s"),
        ("frequency_Hz,speed_um_per_s,speed_err_um_per_s\n1,2,1e300\n2,3,1\n", "speed_err"),
    ],
)
def test_reader_refuses_with_a_reason(tmp_path, text, match):
    f = tmp_path / "d.csv"
    f.write_text(text)
    with pytest.raises(ParameterError, match=match):
        read_speed_csv(f)


def test_reader_bom_and_limits(tmp_path):
    from magswim.design import fit

    f = tmp_path / "bom.csv"
    f.write_bytes(b"\xef\xbb\xbffrequency_Hz,speed_um_per_s\r\n1,2\r\n\r\n2,3\r\n")
    got = read_speed_csv(f)  # a spreadsheet's UTF-8 with a byte-order mark and CRLF
    assert got.frequency.tolist() == [1.0, 2.0] and got.speed == pytest.approx([2e-6, 3e-6])
    rows = tmp_path / "rows.csv"
    rows.write_text("frequency_Hz,speed_um_per_s\n" + "".join(f"{i + 1},1\n" for i in range(1001)))
    with pytest.raises(ParameterError, match="at most 1000 data rows"):
        read_speed_csv(rows)
    big = tmp_path / "big.csv"
    big.write_text("frequency_Hz,speed_um_per_s\n" + "1" * (fit.MAX_BYTES + 1))
    with pytest.raises(ParameterError, match="bytes"):
        read_speed_csv(big)
    with pytest.raises(ParameterError, match="not a regular file"):
        read_speed_csv("/dev/zero")
    with pytest.raises(ParameterError, match="no such file"):
        read_speed_csv(tmp_path / "none.csv")
