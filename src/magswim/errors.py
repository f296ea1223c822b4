"""Exceptions and failure statuses shared by every layer of magswim.

Invalid input raises :class:`ParameterError`, a subclass of :class:`ValueError` whose message
names the parameter, its value and the valid range. Numerical failures raise
:class:`NumericalError` (or are reported through a :class:`SolverStatus` on a result object);
magswim never returns a silent NaN.

:class:`SolverStatus` is the one vocabulary of outcomes, from the solvers' to a sweep's per-point
error: :func:`label_of` and :func:`ok` read codes (or members, or arrays of either),
:func:`codes_of` turns members into codes, and :func:`cf_flag_attributes` gives the CF
``flag_values``/``flag_meanings`` of a status variable, all from the enumeration itself.
"""

from __future__ import annotations

import enum

import numpy as np


class MagswimError(Exception):
    """Base class of every exception raised by magswim."""


class ParameterError(MagswimError, ValueError):
    """An input value outside its valid range.

    Parameters
    ----------
    name
        Name of the offending parameter (as the user wrote it).
    value
        The value that was given.
    valid
        Human-readable description of the valid range, e.g. ``"> 0"``.
    """

    def __init__(self, name: str, value: object, valid: str, detail: str | None = None) -> None:
        self.name = name
        self.value = value
        self.valid = valid
        msg = f"invalid {name}={value!r}: must be {valid}"
        if detail:
            msg += f" ({detail})"
        super().__init__(msg)


class NumericalError(MagswimError, RuntimeError):
    """A numerical method failed; ``status`` says how."""

    def __init__(self, message: str, status: SolverStatus | None = None) -> None:
        self.status = status
        super().__init__(message)


class TransientNotSettledError(NumericalError):
    """Time-marching did not reach a periodic steady state within its time limit."""


class SolverStatus(enum.Enum):
    """Outcome of a solver call, with a readable message for each value.

    The integer values are explicit and stable: they are written into sweep files (NetCDF
    ``flag_values``), so a value is never renumbered or reused. ``label`` is the lower-case name
    printed by the CLI and written as ``flag_meanings``. (A plain :class:`enum.Enum`, not an
    ``IntEnum``, so that NumPy keeps members as objects in status arrays.)

    ``POINT_ERROR`` (``-1``, negative so that no solver outcome can take it) is a sweep's point
    for which the solver raised an error on its own (e.g. a value outside its numerical range):
    no orbit was computed, the rest of its chunk is kept. It is the last member, so iteration
    gives the solver outcomes ``0..8`` first, as the files written before it was added list them.
    """

    SUCCESS = 0
    INTEGRATION_FAILED = 1
    NOT_SETTLED = 2
    NOT_CONVERGED = 3
    DIVERGED = 4
    UNSTABLE_ORBIT = 5
    UNSTABLE_PARAMETERS = 6
    NON_FINITE = 7
    INACCURATE = 8
    POINT_ERROR = -1

    @property
    def code(self) -> int:
        """The stable integer value written into files."""
        return self.value

    @property
    def label(self) -> str:
        """Lower-case name, e.g. ``"unstable_orbit"`` (what the CLI prints)."""
        return self.name.lower()

    @property
    def message(self) -> str:
        return _STATUS_MESSAGES[self]

    @property
    def ok(self) -> bool:
        return self is SolverStatus.SUCCESS

    def __str__(self) -> str:
        return self.label


_STATUS_MESSAGES = {
    SolverStatus.SUCCESS: "the solver converged",
    SolverStatus.INTEGRATION_FAILED: "the ODE integrator failed (step size too small or error)",
    SolverStatus.NOT_SETTLED: (
        "the transient did not settle to a periodic state within the time limit"
    ),
    SolverStatus.NOT_CONVERGED: "the iteration did not converge within its iteration limit",
    SolverStatus.DIVERGED: "the iteration diverged",
    SolverStatus.UNSTABLE_ORBIT: (
        "the periodic orbit is unstable (a Floquet multiplier has |mu| >= 1)"
    ),
    SolverStatus.UNSTABLE_PARAMETERS: (
        "the straight state is unstable: parameters violate the stability conditions of eq. (5)"
    ),
    SolverStatus.NON_FINITE: "the computation produced non-finite values",
    SolverStatus.INACCURATE: (
        "the result lost precision to rounding (cancellation): its error estimate exceeds the "
        "stated accuracy"
    ),
    SolverStatus.POINT_ERROR: (
        "the solver raised an error for this point alone (e.g. a value outside its numerical "
        "range): no orbit computed"
    ),
}

_BY_CODE = {s.code: s for s in SolverStatus}
_LABEL = {s.code: s.label for s in SolverStatus}


def _code(value: object) -> int:
    if isinstance(value, SolverStatus):
        return value.code
    try:
        code = int(value)  # type: ignore[call-overload]
    except (TypeError, ValueError):
        code = None
    if code is None or code != value or code not in _BY_CODE:
        valid = f"a SolverStatus or one of its codes {sorted(_BY_CODE)}"
        raise ParameterError("status", value, valid)
    return code


def status_of(code: object) -> SolverStatus:
    """The :class:`SolverStatus` of an integer ``code`` (or of a member, returned as it is).

    Examples
    --------
    >>> status_of(5).label, status_of(-1).label
    ('unstable_orbit', 'point_error')
    """
    return _BY_CODE[_code(code)]


def codes_of(statuses: object) -> np.ndarray | int:
    """Integer codes (``int8``) of members or codes, elementwise over an array (a NumPy array of
    the same shape, 0-d included); an ``int`` for one value that is not an array.

    Examples
    --------
    >>> codes_of([SolverStatus.SUCCESS, SolverStatus.POINT_ERROR]).tolist()
    [0, -1]
    """
    if not isinstance(statuses, np.ndarray) and np.ndim(statuses) == 0:
        return _code(statuses)
    arr = np.asarray(statuses, dtype=object)
    return np.fromiter((_code(v) for v in arr.ravel()), np.int8, arr.size).reshape(arr.shape)


def label_of(codes: object) -> str | np.ndarray:
    """Labels (``"success"``, ``"point_error"``, ...) of codes or members, elementwise over an
    array (a string array of the same shape); a ``str`` for one value. An unknown code raises
    :class:`ParameterError`.

    Examples
    --------
    >>> label_of(0), label_of([2, -1]).tolist()
    ('success', ['not_settled', 'point_error'])
    """
    c = codes_of(codes)
    if isinstance(c, int):
        return _LABEL[c]
    return np.array([_LABEL[int(v)] for v in c.ravel()], dtype=str).reshape(c.shape)


def ok(codes: object) -> bool | np.ndarray:
    """``True`` where the status is ``SUCCESS`` (code 0), elementwise over an array of codes or
    members (a bool array of the same shape); a ``bool`` for one value.

    Examples
    --------
    >>> ok(0), ok([0, 3, -1]).tolist()
    (True, [True, False, False])
    """
    if isinstance(codes, np.ndarray) and codes.dtype.kind in "iu":
        return codes == SolverStatus.SUCCESS.code  # the fast path of stored status arrays
    return codes_of(codes) == SolverStatus.SUCCESS.code


def cf_flag_attributes() -> dict[str, object]:
    """The CF attributes of a status variable: ``flag_values`` (every code, a list of ``int``
    in the order of the enumeration, so that it serialises to JSON as it is), ``flag_meanings``
    (their labels, blank-separated) and ``flag_messages`` (``"code: message"``, ``" | "``
    separated).

    Examples
    --------
    >>> attrs = cf_flag_attributes()
    >>> attrs["flag_values"][-1], attrs["flag_meanings"].split()[-1]
    (-1, 'point_error')
    """
    members = list(SolverStatus)
    return {
        "flag_values": [s.code for s in members],
        "flag_meanings": " ".join(s.label for s in members),
        "flag_messages": " | ".join(f"{s.code}: {s.message}" for s in members),
    }
