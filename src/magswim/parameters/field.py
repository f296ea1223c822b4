"""Applied magnetic fields ``B(t)`` (planar, uniform in space).

The paper's field is :class:`OscillatingField`, ``B(t) = b_x (1, eps sin(omega t))``. A field
whose two components are finite Fourier series in ``omega t`` (elliptic and rotating fields,
arbitrary periodic waveforms) is :class:`FourierField`; any planar field can be supplied with
:class:`CustomField`. Every field evaluates vectorised: ``B(t)`` accepts
an array of times (and the field's own parameters may be arrays that broadcast against it) and
returns an array of shape ``t.shape + (2,)``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import ClassVar, Protocol, runtime_checkable

import numpy as np

from magswim import _validation as check
from magswim.errors import ParameterError
from magswim.parameters.quantities import si

#: Most harmonics of a field waveform, one limit for every place that takes a number of
#: harmonics or a list of coefficients: the ``[field]`` waveform of a device file and the
#: waveform optimisation (:func:`magswim.optimal_waveform`, ``magswim waveform --harmonics``),
#: whose work grows with the cube of the number of harmonics (``H = 16``: two minutes of CPU;
#: ``H = 9``, the largest of the documented study: about half a minute). A
#: :class:`FourierField` built in Python may have more.
MAX_HARMONICS = 9


@runtime_checkable
class Field(Protocol):
    """A planar, spatially uniform magnetic field."""

    def B(self, t: np.ndarray | float) -> np.ndarray:  # noqa: N802 (physics name)
        """Field vector at time(s) ``t``; shape ``np.shape(t) + (2,)`` [T]."""
        ...

    @property
    def period(self) -> float | None:
        """Period of the field [s], or ``None`` when it is not periodic."""
        ...


@dataclass(frozen=True)
class OscillatingField:
    """The paper's field ``B(t) = b_x (1, eps sin(omega t))`` (Fig. 1(a)).

    Parameters
    ----------
    b_x
        Constant x component [T] (or any consistent unit of field); must be > 0.
    eps
        Ratio ``b_y/b_x`` of the oscillating amplitude to the constant component; >= 0.
    omega
        Angular frequency of the oscillation [rad/s]; > 0.
    phase
        Phase offset [rad] of the oscillation (0 in the paper).
    rotation
        Angle [rad] by which the whole field is rotated in the plane (0 in the paper). Used to
        check rotational invariance.
    """

    b_x: float = 1.0
    eps: float = 0.4
    omega: float = 1.0
    phase: float = 0.0
    rotation: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "b_x", si(self.b_x, "b_x", "magnetic_field"))
        object.__setattr__(self, "omega", si(self.omega, "omega", "angular_frequency"))
        object.__setattr__(self, "b_x", check.positive("b_x", self.b_x))
        object.__setattr__(self, "eps", check.nonnegative("eps", self.eps))
        object.__setattr__(self, "omega", check.positive("omega", self.omega))
        object.__setattr__(self, "phase", check.finite("phase", self.phase))
        object.__setattr__(self, "rotation", check.finite("rotation", self.rotation))

    def B(self, t: np.ndarray | float) -> np.ndarray:  # noqa: N802
        t = np.asarray(t, dtype=float)
        bx = np.full_like(t, self.b_x)
        by = self.b_x * self.eps * np.sin(self.omega * t + self.phase)
        if self.rotation:
            c, s = math.cos(self.rotation), math.sin(self.rotation)
            bx, by = c * bx - s * by, s * bx + c * by
        return np.stack([bx, by], axis=-1)

    @classmethod
    def from_frequency(
        cls, b_x: object, eps: float, frequency: object, **kwargs: float
    ) -> OscillatingField:
        """The field at ``frequency`` [Hz] (a number, a Quantity or ``"14.6 Hz"``):
        ``omega = 2 pi f``."""
        f = si(frequency, "frequency", "frequency")
        return cls(b_x, eps, 2.0 * math.pi * check.positive("frequency", f), **kwargs)

    @property
    def period(self) -> float:
        """Oscillation period ``2 pi/omega`` [s]."""
        return 2.0 * math.pi / self.omega


def _coefficients(name: str, value: object) -> np.ndarray:
    """Fourier coefficients as a float array ``(..., H)`` (a trailing axis of harmonics)."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise ParameterError(name, value, "a sequence of finite real numbers") from None
    arr = np.atleast_1d(arr)
    if not np.all(np.isfinite(arr)):
        raise ParameterError(name, value, "a sequence of finite real numbers")
    return arr


@dataclass(frozen=True, eq=False)
class FourierField:
    """A planar field whose components are finite Fourier series in the phase ``s = omega t``.

    ``b_x(t) = b_x [bx_mean + sum_n (bx_cos[n-1] cos(n s) + bx_sin[n-1] sin(n s))]`` and
    ``b_y(t) = b_x [by_mean + sum_n (by_cos[n-1] cos(n s) + by_sin[n-1] sin(n s))]``,
    ``n = 1..H``: every coefficient is in units of the reference field ``b_x``. The paper's field
    (Fig. 1(a)) is ``FourierField(b_x, omega, by_sin=[eps])``; see :meth:`from_oscillating`.

    Parameters
    ----------
    b_x
        Reference field [T] (a number in T, a Quantity or ``"5 mT"``); > 0. It is the constant x
        component when ``bx_mean = 1`` (the default), and sets ``t_m`` as in the paper.
    omega
        Fundamental angular frequency [rad/s]; > 0 (an array gives a batch of frequencies).
    bx_mean, by_mean
        Mean of each component, in units of ``b_x`` (defaults 1 and 0).
    bx_cos, bx_sin, by_cos, by_sin
        Coefficients of ``cos(n s)``, ``sin(n s)`` for ``n = 1..len``, in units of ``b_x``. The
        sequences may have different lengths (missing ones are 0). Arrays with leading axes give
        a batch of waveforms (every coefficient array and mean must broadcast together).

    Examples
    --------
    >>> import numpy as np
    >>> from magswim.parameters.field import FourierField, OscillatingField
    >>> f = FourierField(1.0, 2.0, by_sin=[0.4])
    >>> bool(np.allclose(f.B([0.1, 0.7]), OscillatingField(1.0, 0.4, 2.0).B([0.1, 0.7])))
    True
    >>> f.harmonics, round(f.eps, 12)
    (1, 0.4)
    """

    #: Names of the Fourier coefficient fields, in the order of their components.
    COEFFICIENTS: ClassVar[tuple[str, ...]] = ("bx_cos", "bx_sin", "by_cos", "by_sin")

    b_x: float = 1.0
    omega: float | np.ndarray = 1.0
    bx_mean: float | np.ndarray = 1.0
    bx_cos: object = ()
    bx_sin: object = ()
    by_mean: float | np.ndarray = 0.0
    by_cos: object = ()
    by_sin: object = ()

    def __post_init__(self) -> None:
        b_x = check.positive("b_x", si(self.b_x, "b_x", "magnetic_field"))
        omega = check.finite_array(
            "omega", si(self.omega, "omega", "angular_frequency"), positive_only=True
        )
        object.__setattr__(self, "b_x", b_x)
        object.__setattr__(self, "omega", float(omega) if omega.ndim == 0 else omega)
        names = self.COEFFICIENTS
        coef = [_coefficients(k, getattr(self, k)) for k in names]
        means = [_coefficients(k, getattr(self, k))[..., 0] for k in ("bx_mean", "by_mean")]
        h = max(1, *(c.shape[-1] for c in coef))
        coef = [np.concatenate([c, np.zeros(c.shape[:-1] + (h - c.shape[-1],))], -1) for c in coef]
        try:
            batch = np.broadcast_shapes(
                *(c.shape[:-1] for c in coef), *(m.shape for m in means), omega.shape
            )
        except ValueError:
            raise ParameterError(
                "coefficients", [c.shape for c in coef], "arrays whose batch shapes broadcast"
            ) from None
        for k, c in zip(names, coef, strict=True):
            object.__setattr__(self, k, np.broadcast_to(c, batch + (h,)))
        object.__setattr__(self, "bx_mean", np.broadcast_to(means[0], batch)[()])
        object.__setattr__(self, "by_mean", np.broadcast_to(means[1], batch)[()])

    @classmethod
    def from_oscillating(cls, field: OscillatingField) -> FourierField:
        """The paper's field ``b_x (1, eps sin(omega t + phase))`` as a Fourier series."""
        if field.rotation:
            raise ParameterError("rotation", field.rotation, "0 (rotate the coefficients instead)")
        e = field.eps
        return cls(
            field.b_x,
            field.omega,
            by_cos=[e * math.sin(field.phase)],
            by_sin=[e * math.cos(field.phase)],
        )

    @classmethod
    def rotating(cls, b_x: object, omega: object, *, direction: int = 1) -> FourierField:
        """A field of constant magnitude ``b_x`` rotating at ``omega`` (``direction`` +1 counter-
        clockwise, -1 clockwise): ``B = b_x (cos omega t, +-sin omega t)``."""
        if direction not in (1, -1):
            raise ParameterError("direction", direction, "+1 or -1")
        return cls(b_x, omega, bx_mean=0.0, bx_cos=[1.0], by_sin=[float(direction)])

    @property
    def harmonics(self) -> int:
        """Number of harmonics ``H`` (the length of the coefficient sequences)."""
        return int(self.bx_cos.shape[-1])  # type: ignore[union-attr]

    @property
    def batch_shape(self) -> tuple[int, ...]:
        """Leading shape of a batch of waveforms (``()`` for one)."""
        return tuple(self.bx_cos.shape[:-1])  # type: ignore[union-attr]

    @property
    def eps(self) -> float | np.ndarray:
        """Equivalent amplitude of the oscillating part, in units of ``b_x``: the root of the sum
        of the squared coefficients of both components (``eps`` for the paper's field; the RMS
        of the oscillation is ``eps/sqrt(2)``)."""
        sq = sum(np.sum(np.square(getattr(self, k)), axis=-1) for k in self.COEFFICIENTS)
        out = np.sqrt(sq)
        return float(out) if np.ndim(out) == 0 else out

    def components(self, s: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
        """``b_x(s)/b_x`` and ``b_y(s)/b_x`` at phases ``s = omega t`` (broadcast against the
        batch shape)."""
        s = np.asarray(s, dtype=float)
        n = np.arange(1, self.harmonics + 1)
        ns = s[..., None] * n
        c, sn = np.cos(ns), np.sin(ns)
        bx = self.bx_mean + np.sum(self.bx_cos * c + self.bx_sin * sn, axis=-1)
        by = self.by_mean + np.sum(self.by_cos * c + self.by_sin * sn, axis=-1)
        return bx, by

    def B(self, t: np.ndarray | float) -> np.ndarray:  # noqa: N802
        bx, by = self.components(np.asarray(self.omega * np.asarray(t, dtype=float)))
        bx, by = np.broadcast_arrays(bx, by)
        return self.b_x * np.stack([bx, by], axis=-1)

    @property
    def period(self) -> float | np.ndarray:
        """Period ``2 pi/omega`` [s] of the fundamental."""
        return 2.0 * math.pi / self.omega

    def __repr__(self) -> str:
        parts = [f"b_x={self.b_x!r}", f"omega={self.omega!r}"]
        for k in ("bx_mean", "by_mean", *self.COEFFICIENTS):
            v = np.asarray(getattr(self, k))
            parts.append(f"{k}={v.tolist()!r}")
        return f"FourierField({', '.join(parts)})"


@dataclass(frozen=True)
class CustomField:
    """Any planar field given as a function.

    Parameters
    ----------
    function
        ``function(t) -> array of shape np.shape(t) + (2,)``, the field [T] at times ``t`` [s].
        It must accept NumPy arrays of times.
    period
        Period [s] of the field, or ``None``. Gait metrics (displacement per cycle) need it.
    """

    function: Callable[[np.ndarray], np.ndarray]
    period: float | None = None

    def __post_init__(self) -> None:
        if not callable(self.function):
            raise ParameterError("function", self.function, "a callable t -> B(t)")
        if self.period is not None:
            object.__setattr__(self, "period", check.positive("period", self.period))

    def B(self, t: np.ndarray | float) -> np.ndarray:  # noqa: N802
        t = np.asarray(t, dtype=float)
        out = np.asarray(self.function(t), dtype=float)
        if out.shape != t.shape + (2,):
            raise ParameterError(
                "function", self.function, f"a function returning shape {t.shape + (2,)}"
            )
        return out
