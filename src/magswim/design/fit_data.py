"""The measured speed-frequency curve of a fit: :class:`SpeedData` and :func:`read_speed_csv`.

Part of :mod:`magswim.design.fit` (which re-exports both).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from magswim.errors import ParameterError

#: Largest data file read [bytes] and number of rows: a speed curve has tens of points, and each
#: model evaluation solves every row (1000 rows take about a second per evaluation).
MAX_BYTES = 1_000_000
MAX_ROWS = 1000
#: Speeds and errors [um/s] magswim accepts: magnitudes up to 1e9 um/s (1 km/s), errors at least
#: 1e-9 of the largest speed (the model's own accuracy; a smaller error could not be met).
MAX_SPEED_UM_PER_S = 1e9
MIN_RELATIVE_ERROR = 1e-9

_COLUMNS = ("frequency_Hz", "speed_um_per_s", "speed_err_um_per_s")


@dataclass(frozen=True)
class SpeedData:
    """A measured speed-frequency curve, SI units: ``frequency`` [Hz], ``speed`` [m/s],
    ``error`` [m/s] (``None``: unweighted)."""

    frequency: np.ndarray
    speed: np.ndarray
    error: np.ndarray | None = None
    source: str = "<data>"

    def __post_init__(self) -> None:
        f = np.asarray(self.frequency, dtype=float)
        v = np.asarray(self.speed, dtype=float)
        name = self.source
        if f.ndim != 1 or f.shape != v.shape or f.size == 0:
            raise ParameterError(f"{name}: columns", f.shape, "equal-length 1-D columns")
        if not (np.all(np.isfinite(f)) and np.all(np.isfinite(v))):
            raise ParameterError(f"{name}: values", "NaN/inf", "finite numbers")
        if np.any(f <= 0):
            raise ParameterError(f"{name}: frequency_Hz", float(f[f <= 0][0]), "> 0 [Hz]")
        if np.unique(f).size != f.size:
            dup = float(f[np.flatnonzero(np.diff(np.sort(f)) == 0)[0]])
            raise ParameterError(f"{name}: frequency_Hz", dup, "distinct frequencies (duplicated)")
        vmax = MAX_SPEED_UM_PER_S * 1e-6
        if np.any(np.abs(v) > vmax):
            big = float(v[np.abs(v) > vmax][0]) * 1e6
            raise ParameterError(
                f"{name}: speed_um_per_s", big, f"|speed| <= {MAX_SPEED_UM_PER_S:g} um/s"
            )
        object.__setattr__(self, "frequency", f)
        object.__setattr__(self, "speed", v)
        if self.error is not None:
            e = np.asarray(self.error, dtype=float)
            if e.shape != f.shape or not np.all(np.isfinite(e)) or np.any(e <= 0):
                raise ParameterError(f"{name}: speed_err_um_per_s", "", "finite values > 0")
            lo = MIN_RELATIVE_ERROR * float(np.max(np.abs(v)))
            bad = (e < lo) | (e > vmax)
            if np.any(bad):
                raise ParameterError(
                    f"{name}: speed_err_um_per_s",
                    float(e[bad][0]) * 1e6,
                    f"in [{lo * 1e6:.3g}, {MAX_SPEED_UM_PER_S:g}] um/s (at least "
                    f"{MIN_RELATIVE_ERROR:g} of the largest speed: the model's accuracy)",
                )
            object.__setattr__(self, "error", e)


def _read_rows(path: Path) -> tuple[list[str], list[tuple[int, list[str]]]]:
    """The header and the non-blank rows (line number, cells) of the CSV file ``path``, within
    :data:`MAX_BYTES` and :data:`MAX_ROWS`."""
    name = path.name
    try:
        if not path.is_file():
            what = "no such file" if not path.exists() else "not a regular file"
            raise ParameterError("data", str(path), "a CSV file", what)
        size = path.stat().st_size
        if size > MAX_BYTES:
            raise ParameterError(
                "data", str(path), f"a CSV file of at most {MAX_BYTES} bytes", f"{size} bytes"
            )
        with path.open("rb") as fh:
            raw = fh.read(MAX_BYTES + 1)
        if len(raw) > MAX_BYTES:
            raise ParameterError("data", str(path), f"a CSV file of at most {MAX_BYTES} bytes")
        text = raw.decode("utf-8-sig")
        reader = csv.reader(text.splitlines())
        header = [h.strip() for h in next(reader, [])]
        rows: list[tuple[int, list[str]]] = []
        for cells in reader:
            if not any(c.strip() for c in cells):
                continue  # a blank line
            if len(rows) >= MAX_ROWS:
                raise ParameterError(
                    f"{name}", f"more than {MAX_ROWS} rows", f"at most {MAX_ROWS} data rows"
                )
            rows.append((reader.line_num, cells))
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise ParameterError("data", str(path), "a readable UTF-8 CSV file", str(exc)) from None
    return header, rows


def read_speed_csv(path: str | Path) -> SpeedData:
    """Read ``frequency_Hz``, ``speed_um_per_s`` and optional ``speed_err_um_per_s`` columns.

    The file must be a regular file of at most :data:`MAX_BYTES` bytes and
    :data:`MAX_ROWS` rows (UTF-8, a byte-order mark allowed); every row has one cell per
    header column. Errors name the file, the line and the columns found.
    """
    path = Path(path)
    name = path.name
    header, rows = _read_rows(path)
    found = ", ".join(header) if any(header) else "none"
    for need in _COLUMNS[:2]:
        if need not in header:
            raise ParameterError(
                f"{name}: {need}", None, "a column of the CSV file", f"columns found: {found}"
            )
    if not rows:
        raise ParameterError(f"{name}", "", "a CSV file with a header and at least one row")
    weighted = _COLUMNS[2] in header
    index = {c: header.index(c) for c in _COLUMNS if c in header}

    def num(cells: list[str], col: str, line: int) -> float:
        text = cells[index[col]].strip()
        try:
            v = float(text)
        except ValueError:
            raise ParameterError(f"{name}: line {line} {col}", text, "a number") from None
        if not math.isfinite(v):
            raise ParameterError(f"{name}: line {line} {col}", text, "a finite number")
        return v

    for line, cells in rows:
        if len(cells) != len(header):
            raise ParameterError(
                f"{name}: line {line}",
                ",".join(cells),
                f"{len(header)} cells, one per header column ({found})",
                f"{len(cells)} found",
            )
    f = [num(c, "frequency_Hz", i) for i, c in rows]
    v = [num(c, "speed_um_per_s", i) * 1e-6 for i, c in rows]
    e = [num(c, _COLUMNS[2], i) * 1e-6 for i, c in rows] if weighted else None
    return SpeedData(np.array(f), np.array(v), None if e is None else np.array(e), name)


__all__ = ["SpeedData", "read_speed_csv"]
