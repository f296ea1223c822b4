"""Device files: a real swimmer of N links in physical units, read from TOML.

A device file describes the fluid, the links (rear link first), the joints and the field. Values
are numbers in SI units or strings with units (``"10 um"``, ``"5 mT"``, ``"1 mPa s"``), read
with :mod:`tomllib` and converted by :mod:`magswim.parameters.quantities`::

    name = "example"
    [fluid]
    viscosity = "1 mPa s"
    [[links]]                       # link 1: the rear link
    length = "10 um"
    c_t = "1.5 mPa s"               # axial drag per unit length; or radius = "0.5 um"
    drag_ratio = 2                  # c_n/c_t (default 2)
    magnetic_moment = "2e-15 A m^2" # signed, along the link's axis (towards the front)
    [[links]]                       # link 2
    length = "10 um"
    c_t = "1.5 mPa s"
    magnetic_moment = "1e-14 A m^2"
    [[joints]]                      # joint 1, between links 1 and 2
    stiffness = "1.875e-17 N m"     # per radian; or k_tilde, l0, b: the Fig. 4 spring
    [field]
    b_x = "5 mT"                    # constant component
    b_y = "4 mT"                    # amplitude of the oscillating component
    frequency = "10 Hz"             # optional

Keys
----
``name`` (text), ``description`` (text), ``[fluid] viscosity`` [Pa s]; per link ``length`` [m],
``c_t`` [Pa s] **or** ``radius`` [m], ``drag_ratio`` (``c_n/c_t``, default 2),
``magnetic_moment`` [A m^2]; per joint ``stiffness`` [N m/rad] **or** the pre-loaded spring of the
paper's Fig. 4, ``k_tilde`` [N/m], ``l0`` [m], ``b`` [m]; ``[field] b_x`` [T], ``b_y`` [T],
``frequency`` [Hz] (optional). A ``[sources]`` table may say where each value comes from (keys are
parameter paths such as ``"link1.length"``).

Drag from the radius: resistive-force theory for a slender rod of length ``l`` and radius ``a``
gives ``c_t = 2 pi mu / ln(l/a)`` (paper, after eq. 1, from Gray & Hancock, J. Exp. Biol. 32, 802
(1955), and Lighthill, *Mathematical Biofluiddynamics* (1975)); ``c_n = drag_ratio c_t``.

Parameter paths name one value of a device, 1-based, ``link1`` being the rear link:
``link2.magnetic_moment``, ``link1.c_t``, ``joint1.stiffness``, ``field.b_y``,
``fluid.viscosity``; ``links.c_t``, ``links.drag_ratio`` and ``links.length`` set every link.
:meth:`Device.get` and :meth:`Device.with_values` use them (fitting and design vary them).

Every error names the file, the key, the value and the expected unit, in one line.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from magswim.errors import ParameterError
from magswim.parameters import units
from magswim.parameters.field import MAX_HARMONICS, FourierField, OscillatingField
from magswim.parameters.quantities import SI_UNITS, to_si
from magswim.parameters.swimmer import Swimmer

#: Package holding the preset device files (``<name>.toml``).
PRESET_PACKAGE = "magswim.parameters.devices"

_TOP_KEYS = {"name", "description", "fluid", "links", "joints", "field", "sources"}
_LINK_KINDS = {
    "length": "length",
    "c_t": "drag",
    "radius": "length",
    "drag_ratio": "dimensionless",
    "magnetic_moment": "magnetic_moment",
}
_JOINT_KINDS = {
    "stiffness": "torsion_stiffness",
    "k_tilde": "spring_stiffness",
    "l0": "length",
    "b": "length",
}
_FIELD_KINDS = {"b_x": "magnetic_field", "b_y": "magnetic_field", "frequency": "frequency"}
_FLUID_KINDS = {"viscosity": "viscosity"}
#: Waveform keys of ``[field]``: coefficients (units of ``b_x``, or fields with units).
_WAVE_KEYS = ("b_x_cos", "b_x_sin", "b_y_cos", "b_y_sin")
#: Most harmonics a waveform may give: the one limit of magswim's waveforms
#: (:data:`~magswim.parameters.field.MAX_HARMONICS`, also that of ``magswim waveform``).
MAX_WAVE_HARMONICS = MAX_HARMONICS


@dataclass(frozen=True)
class Link:
    """One rigid link [SI]: ``length`` [m], drag per unit length ``c_t``, ``c_n`` [Pa s],
    ``magnetic_moment`` [A m^2] (signed, along the link axis)."""

    length: float
    c_t: float
    c_n: float
    magnetic_moment: float

    @property
    def drag_ratio(self) -> float:
        """``c_n/c_t``."""
        return self.c_n / self.c_t


@dataclass(frozen=True)
class Joint:
    """One joint: a torsion spring ``stiffness`` [N m/rad], or the Fig. 4 pre-loaded spring
    (``k_tilde`` [N/m], ``l0`` [m], ``b`` [m])."""

    stiffness: float | None = None
    k_tilde: float | None = None
    l0: float | None = None
    b: float | None = None

    @property
    def is_spring_mechanism(self) -> bool:
        return self.stiffness is None

    @property
    def effective_stiffness(self) -> float:
        """Linear stiffness about ``phi = 0`` [N m/rad]: ``k``, or ``1/2 k~ b (l0 - 2b)``."""
        if self.stiffness is not None:
            return self.stiffness
        return 0.5 * self.k_tilde * self.b * (self.l0 - 2.0 * self.b)  # type: ignore[operator]


@dataclass(frozen=True)
class FieldSpec:
    """``B(t) = (b_x, b_y sin(2 pi f t))`` [T]; ``frequency`` [Hz] optional.

    With a waveform (the ``[field]`` keys ``b_x_cos, b_x_sin, b_y_cos, b_y_sin``: coefficients
    of ``cos(2 pi n f t)``, ``sin(2 pi n f t)``, ``n = 1, 2, ...``, in units of ``b_x``) the field
    is the :class:`~magswim.parameters.field.FourierField` ``b_x (1 + sum_n ..., sum_n ...)``
    (:meth:`Device.fourier_field`), and ``b_y`` is the equivalent amplitude of ``b_y(t)``, ``b_x
    sqrt(sum_n (b_y_cos_n^2 + b_y_sin_n^2))`` (the amplitude of the sinusoid of the same power).
    """

    b_x: float
    b_y: float
    frequency: float | None = None
    b_x_cos: tuple[float, ...] = ()
    b_x_sin: tuple[float, ...] = ()
    b_y_cos: tuple[float, ...] = ()
    b_y_sin: tuple[float, ...] = ()

    @property
    def eps(self) -> float:
        """``eps = b_y/b_x``."""
        return self.b_y / self.b_x

    @property
    def has_waveform(self) -> bool:
        """Whether the file gives a waveform (any of the four coefficient keys)."""
        return bool(self.b_x_cos or self.b_x_sin or self.b_y_cos or self.b_y_sin)


@dataclass(frozen=True)
class Device:
    """A swimmer of ``N`` links in physical units, with its fluid and field.

    Build one with :func:`load_device` (a file or a preset name) or :func:`parse_device` (TOML
    text). All values are SI floats. Its equations of motion are
    :func:`magswim.model.device.device_model`.
    """

    name: str
    viscosity: float
    links: tuple[Link, ...]
    joints: tuple[Joint, ...]
    field: FieldSpec
    source: str = "<device>"
    description: str = ""
    sources: Mapping[str, str] = dataclasses.field(default_factory=dict)

    # ------------------------------------------------------------------ derived
    @property
    def n_links(self) -> int:
        return len(self.links)

    @property
    def total_length(self) -> float:
        """Body length ``L = sum l_i`` [m]."""
        return float(sum(link.length for link in self.links))

    def swimmer(self) -> Swimmer:
        """The :class:`Swimmer` (links must share ``c_t`` and ``c_n``: the resistive-force core
        takes one drag pair per swimmer)."""
        c_t = {link.c_t for link in self.links}
        c_n = {link.c_n for link in self.links}
        if len(c_t) > 1 or len(c_n) > 1:
            raise ParameterError(
                f"{self.source}: links[*].c_t",
                sorted(c_t),
                "the same c_t and drag_ratio on every link (per-link drag is not supported yet)",
            )
        first = self.links[0]
        return Swimmer(
            tuple(link.length for link in self.links),
            tuple(link.magnetic_moment for link in self.links),
            tuple(j.effective_stiffness for j in self.joints),
            first.c_t,
            first.drag_ratio,
        )

    def oscillating_field(self, frequency: float | None = None) -> OscillatingField:
        """The field at ``frequency`` [Hz] (default: the file's ``frequency``)."""
        f = self.field.frequency if frequency is None else frequency
        if f is None:
            raise ParameterError(
                f"{self.source}: field.frequency", None, "given (in the file or as an argument)"
            )
        if not (isinstance(f, int | float) and math.isfinite(f) and f > 0):
            raise ParameterError("frequency", f, "> 0 [Hz]")
        return OscillatingField(self.field.b_x, self.field.eps, 2.0 * math.pi * float(f))

    def fourier_field(self, frequency: float | None = None) -> FourierField:
        """The field at ``frequency`` [Hz] (default: the file's) as a :class:`FourierField`:
        the file's waveform, or the sinusoid ``b_y sin(2 pi f t)`` when it gives none."""
        osc = self.oscillating_field(frequency)
        fs = self.field
        if not fs.has_waveform:
            return FourierField.from_oscillating(osc)
        by_sin = fs.b_y_sin if (fs.b_y_cos or fs.b_y_sin) else (fs.eps,)
        return FourierField(
            fs.b_x, osc.omega, bx_cos=fs.b_x_cos, bx_sin=fs.b_x_sin, by_cos=fs.b_y_cos,
            by_sin=by_sin,
        )  # fmt: skip

    def groups(self, frequency: float | None = None) -> dict[str, float]:
        """The paper's groups of a two-link device with equal links: ``t_m`` [s], ``t_k`` [s],
        ``alpha``, ``beta``, ``eps`` and, with a frequency [Hz], ``omega = 2 pi f t_m``."""
        if self.n_links != 2 or self.links[0].length != self.links[1].length:
            raise ParameterError(
                f"{self.source}: links",
                self.n_links,
                "two links of equal length for the paper's alpha, beta, t_m",
            )
        h1, h2 = (link.magnetic_moment for link in self.links)
        if h2 == 0:
            raise ParameterError(
                f"{self.source}: links[2].magnetic_moment",
                h2,
                "nonzero (t_m = 4 c_t l^3/(3 b_x h2))",
            )
        f = self.field.frequency if frequency is None else frequency
        g = units.to_dimensionless(
            length=self.links[0].length,
            c_t=self.links[0].c_t,
            stiffness=self.joints[0].effective_stiffness,
            h1=h1,
            h2=h2,
            b_x=self.field.b_x,
            omega=None if f is None else 2.0 * math.pi * f,
        )
        out = {k: float(v) for k, v in g.items()}
        out["eps"] = self.field.eps
        return out

    # ------------------------------------------------------------------ parameter paths
    def get(self, path: str) -> float:
        """The SI value at a parameter path (``"joint1.stiffness"``, ``"field.b_y"``, ...)."""
        part, attr, index = _split_path(path, self)
        if part == "fluid":
            return self.viscosity
        if part == "links":
            found = {getattr(link, attr) for link in self.links}
            if len(found) > 1:
                raise ParameterError("parameter", path, f"equal {attr} on every link")
            return float(found.pop())
        if part == "field":
            value = getattr(self.field, attr)
        else:
            value = getattr((self.links if part == "link" else self.joints)[index], attr)
        if value is None:
            raise ParameterError("parameter", path, "a value the device defines")
        return float(value)

    def with_values(self, values: Mapping[str, float]) -> Device:
        """A copy with the values at the given parameter paths replaced (SI floats)."""
        links, joints = list(self.links), list(self.joints)
        field, viscosity = self.field, self.viscosity
        for path, value in values.items():
            part, attr, index = _split_path(path, self)
            v = float(value)
            if part == "fluid":
                viscosity = v
            elif part == "field" and attr == "b_y" and (field.b_y_cos or field.b_y_sin):
                # a waveform of b_y: b_y is its equivalent amplitude, so scale the waveform
                k = v / field.b_y if field.b_y else 0.0
                field = dataclasses.replace(
                    field, b_y=v, b_y_cos=tuple(k * c for c in field.b_y_cos),
                    b_y_sin=tuple(k * c for c in field.b_y_sin),
                )  # fmt: skip
            elif part == "field":
                field = dataclasses.replace(field, **{attr: v})
            elif part in ("link", "links"):
                for k in range(len(links)) if part == "links" else (index,):
                    link = links[k]
                    if attr == "c_t":
                        link = dataclasses.replace(link, c_t=v, c_n=v * link.drag_ratio)
                    elif attr == "drag_ratio":
                        link = dataclasses.replace(link, c_n=link.c_t * v)
                    else:
                        link = dataclasses.replace(link, **{attr: v})
                    links[k] = link
            else:
                joints[index] = dataclasses.replace(joints[index], **{attr: v})
        return dataclasses.replace(
            self, links=tuple(links), joints=tuple(joints), field=field, viscosity=viscosity
        )

    def to_toml(self) -> str:
        """The device as a TOML file (SI values with their units), readable by
        :func:`parse_device`."""
        out = [f"name = {_toml_str(self.name)}"]
        if self.description:
            out.append(f"description = {_toml_str(self.description)}")
        out += ["", "[fluid]", f'viscosity = "{self.viscosity!r} Pa s"']
        for link in self.links:
            out += [
                "",
                "[[links]]",
                f'length = "{link.length!r} m"',
                f'c_t = "{link.c_t!r} Pa s"',
                f"drag_ratio = {link.drag_ratio!r}",
                f'magnetic_moment = "{link.magnetic_moment!r} A m^2"',
            ]
        for j in self.joints:
            out += ["", "[[joints]]"]
            if j.stiffness is not None:
                out.append(f'stiffness = "{j.stiffness!r} N m"')
            else:
                out += [f'k_tilde = "{j.k_tilde!r} N/m"', f'l0 = "{j.l0!r} m"', f'b = "{j.b!r} m"']
        fs = self.field
        out += ["", "[field]", f'b_x = "{fs.b_x!r} T"']
        if not (fs.b_y_cos or fs.b_y_sin):
            out.append(f'b_y = "{fs.b_y!r} T"')
        if fs.frequency is not None:
            out.append(f'frequency = "{fs.frequency!r} Hz"')
        for key in _WAVE_KEYS:
            if getattr(fs, key):
                out.append(f"{key} = [{', '.join(repr(c) for c in getattr(fs, key))}]")
        if self.sources:
            out += ["", "[sources]"] + [
                f"{_toml_str(k)} = {_toml_str(v)}" for k, v in self.sources.items()
            ]
        return "\n".join(out) + "\n"


# ---------------------------------------------------------------------- parameter paths
def parameter_unit(path: str) -> str:
    """The SI unit of the value at a parameter path (``"joint1.stiffness"`` -> ``"N m"``)."""
    part, _, attr = path.partition(".")
    kinds = {"fluid": _FLUID_KINDS, "field": _FIELD_KINDS}.get(part.rstrip("0123456789"))
    if kinds is None:
        kinds = _LINK_KINDS if part.startswith("link") else _JOINT_KINDS
    return SI_UNITS[kinds.get(attr, "dimensionless")]


#: Attributes a parameter path may name on each part of a device.
_PATH_ATTRS = {
    "links": ("length", "c_t", "drag_ratio"),
    "link": ("length", "c_t", "drag_ratio", "magnetic_moment"),
    "joint": tuple(_JOINT_KINDS),
}


def parameter_paths(device: Device | None = None, *, n_links: int = 2) -> list[str]:
    """Every parameter path of ``device`` (or of an ``n_links`` chain): ``link1.length`` ..
    ``linkN.magnetic_moment`` (1-based, link1 the rear link), ``links.length``, ``links.c_t``,
    ``links.drag_ratio`` (every link), ``joint1.stiffness`` .. (or ``k_tilde``, ``l0``, ``b`` of a
    Fig. 4 spring joint), ``field.b_x``, ``field.b_y``, ``field.frequency``, ``fluid.viscosity``.

    Examples
    --------
    >>> parameter_paths(n_links=2)[:3]
    ['link1.length', 'link1.c_t', 'link1.drag_ratio']
    >>> "joint1.stiffness" in parameter_paths(load_device("example"))
    True
    """
    n = device.n_links if device is not None else n_links
    paths = [f"link{i}.{a}" for i in range(1, n + 1) for a in _PATH_ATTRS["link"]]
    paths += [f"links.{a}" for a in _PATH_ATTRS["links"]]
    for j in range(1, n):
        if device is None:
            attrs: tuple[str, ...] = ("stiffness",)
        elif device.joints[j - 1].is_spring_mechanism:
            attrs = ("k_tilde", "l0", "b")
        else:
            attrs = ("stiffness",)
        paths += [f"joint{j}.{a}" for a in attrs]
    paths += [f"field.{a}" for a in _FIELD_KINDS] + [f"fluid.{a}" for a in _FLUID_KINDS]
    return paths


def did_you_mean(word: str, choices: list[str]) -> str | None:
    """``"did you mean 'X'?"`` for the choice nearest ``word`` (difflib), or ``None``."""
    import difflib

    near = difflib.get_close_matches(str(word), choices, n=1, cutoff=0.6)
    return f"did you mean {near[0]!r}?" if near else None


def _split_path(path: str, device: Device) -> tuple[str, str, int]:
    def invalid() -> ParameterError:
        paths = parameter_paths(device)
        return ParameterError(
            "parameter", path, f"a parameter path of this device ({', '.join(paths)})",
            did_you_mean(path, paths),
        )  # fmt: skip

    if not isinstance(path, str) or path.count(".") != 1:
        raise invalid()
    part, attr = path.split(".")
    if part == "fluid" and attr in _FLUID_KINDS:
        return "fluid", attr, 0
    if part == "field" and attr in _FIELD_KINDS:
        return "field", attr, 0
    if part == "links" and attr in _PATH_ATTRS["links"]:
        return "links", attr, -1
    for prefix, count, attrs in (
        ("link", device.n_links, _PATH_ATTRS["link"]),
        ("joint", device.n_links - 1, _PATH_ATTRS["joint"]),
    ):
        if part.startswith(prefix) and part[len(prefix) :].isdigit() and attr in attrs:
            i = int(part[len(prefix) :])
            if not 1 <= i <= count:
                raise ParameterError("parameter", path, f"{prefix}1 .. {prefix}{count}")
            return prefix, attr, i - 1
    raise invalid()


# ---------------------------------------------------------------------- reading
def _toml_str(text: str) -> str:
    return '"' + str(text).replace("\\", "\\\\").replace('"', '\\"') + '"'


def _table(source: str, key: str, value: object, allowed: Mapping[str, str]) -> dict:
    if not isinstance(value, dict):
        raise ParameterError(f"{source}: {key}", value, "a table")
    unknown = sorted(set(value) - set(allowed))
    if unknown:
        raise ParameterError(
            f"{source}: {key}.{unknown[0]}",
            value[unknown[0]],
            f"a known key (one of {', '.join(allowed)})",
        )
    return value


def _value(source: str, key: str, table: Mapping, name: str, kind: str) -> float:
    return to_si(table[name], f"{source}: {key}.{name}", kind)


def _required(source: str, key: str, table: Mapping, name: str, kind: str) -> float:
    if name not in table:
        unit = SI_UNITS[kind]
        raise ParameterError(f"{source}: {key}.{name}", None, f"given (a quantity in {unit})")
    return _value(source, key, table, name, kind)


def _positive(source: str, key: str, name: str, v: float, unit: str) -> float:
    if not v > 0:
        raise ParameterError(f"{source}: {key}.{name}", v, f"> 0 [{unit}]")
    return v


def _wave(source: str, table: Mapping, key: str, b_x: float) -> tuple[float, ...]:
    """Waveform coefficients in units of ``b_x``: a list of numbers (units of ``b_x``) or of
    fields with units (``"1 mT"``, divided by ``b_x``)."""
    raw = table[key]
    name = f"{source}: field.{key}"
    valid = (
        f"a list of 1 to {MAX_WAVE_HARMONICS} coefficients (numbers in units of b_x, or fields "
        "with units such as '1 mT')"
    )
    if not isinstance(raw, list) or not 1 <= len(raw) <= MAX_WAVE_HARMONICS:
        raise ParameterError(name, raw, valid)
    out = []
    for item in raw:
        if isinstance(item, bool) or not isinstance(item, int | float | str):
            raise ParameterError(name, raw, valid)
        v = to_si(item, name, "magnetic_field") / b_x if isinstance(item, str) else float(item)
        if not math.isfinite(v):
            raise ParameterError(name, raw, valid)
        out.append(v)
    return tuple(out)


def _link(source: str, i: int, raw: object, viscosity: float | None) -> Link:
    key = f"links[{i}]"
    t = _table(source, key, raw, _LINK_KINDS)
    length = _positive(source, key, "length", _required(source, key, t, "length", "length"), "m")
    ratio = _value(source, key, t, "drag_ratio", "dimensionless") if "drag_ratio" in t else 2.0
    _positive(source, key, "drag_ratio", ratio, "1")
    if ("c_t" in t) == ("radius" in t):
        raise ParameterError(
            f"{source}: {key}", sorted(k for k in ("c_t", "radius") if k in t) or None,
            "exactly one of c_t [Pa s] or radius [m]",
        )  # fmt: skip
    if "c_t" in t:
        c_t = _positive(source, key, "c_t", _value(source, key, t, "c_t", "drag"), "Pa s")
    else:
        a = _positive(source, key, "radius", _value(source, key, t, "radius", "length"), "m")
        if viscosity is None:
            raise ParameterError(f"{source}: fluid.viscosity", None, "given when a link has radius")
        if a >= length:
            raise ParameterError(
                f"{source}: {key}.radius", t["radius"], f"< length ({length:g} m): a slender link"
            )
        c_t = 2.0 * math.pi * viscosity / math.log(length / a)
    moment = _required(source, key, t, "magnetic_moment", "magnetic_moment")
    return Link(length, c_t, ratio * c_t, moment)


def _joint(source: str, i: int, raw: object) -> Joint:
    key = f"joints[{i}]"
    t = _table(source, key, raw, _JOINT_KINDS)
    spring = [k for k in ("k_tilde", "l0", "b") if k in t]
    if "stiffness" in t:
        if spring:
            raise ParameterError(
                f"{source}: {key}", sorted(t), "either stiffness or k_tilde, l0, b (not both)"
            )
        return Joint(stiffness=_value(source, key, t, "stiffness", "torsion_stiffness"))
    if len(spring) != 3:
        raise ParameterError(
            f"{source}: {key}", sorted(t) or None, "stiffness [N m], or all of k_tilde, l0, b"
        )
    k_tilde = _positive(
        source, key, "k_tilde", _value(source, key, t, "k_tilde", "spring_stiffness"), "N/m"
    )
    b = _positive(source, key, "b", _value(source, key, t, "b", "length"), "m")
    l0 = _value(source, key, t, "l0", "length")
    if l0 < 0:
        raise ParameterError(f"{source}: {key}.l0", t["l0"], ">= 0 [m]")
    return Joint(k_tilde=k_tilde, l0=l0, b=b)


def parse_device(text: str, source: str = "<string>") -> Device:
    """A :class:`Device` from TOML text; ``source`` names it in error messages."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(source, "", "a valid TOML device file", str(exc)) from None
    unknown = sorted(set(data) - _TOP_KEYS)
    if unknown:
        raise ParameterError(
            f"{source}: {unknown[0]}",
            data[unknown[0]],
            f"a known key (one of {', '.join(sorted(_TOP_KEYS))})",
        )
    fluid = _table(source, "fluid", data.get("fluid", {}), _FLUID_KINDS)
    viscosity = None
    if "viscosity" in fluid:
        viscosity = _positive(
            source, "fluid", "viscosity", _value(source, "fluid", fluid, "viscosity", "viscosity"),
            "Pa s",
        )  # fmt: skip
    raw_links = data.get("links")
    if not isinstance(raw_links, list) or len(raw_links) < 2:
        raise ParameterError(f"{source}: links", raw_links, "at least two [[links]] tables")
    links = tuple(_link(source, i + 1, r, viscosity) for i, r in enumerate(raw_links))
    raw_joints = data.get("joints")
    n = len(links)
    if not isinstance(raw_joints, list) or len(raw_joints) != n - 1:
        raise ParameterError(
            f"{source}: joints", raw_joints, f"{n - 1} [[joints]] table(s) for {n} links"
        )
    joints = tuple(_joint(source, i + 1, r) for i, r in enumerate(raw_joints))
    if "field" not in data:
        raise ParameterError(f"{source}: field", None, "given ([field] with b_x and b_y)")
    ft = _table(source, "field", data["field"], {**_FIELD_KINDS, **dict.fromkeys(_WAVE_KEYS)})
    b_x = _positive(
        source, "field", "b_x", _required(source, "field", ft, "b_x", "magnetic_field"), "T"
    )
    wave = {k: _wave(source, ft, k, b_x) for k in _WAVE_KEYS if k in ft}
    if "b_y" in ft and ("b_y_cos" in wave or "b_y_sin" in wave):
        raise ParameterError(
            f"{source}: field.b_y", ft["b_y"], "not given with b_y_cos/b_y_sin (they give b_y(t))"
        )
    if "b_y_cos" in wave or "b_y_sin" in wave:
        b_y = b_x * math.sqrt(sum(c * c for k in ("b_y_cos", "b_y_sin") for c in wave.get(k, ())))
    else:
        b_y = _required(source, "field", ft, "b_y", "magnetic_field")
    if b_y < 0:
        raise ParameterError(f"{source}: field.b_y", ft["b_y"], ">= 0 [T]")
    freq = None
    if "frequency" in ft:
        freq = _positive(
            source,
            "field",
            "frequency",
            _value(source, "field", ft, "frequency", "frequency"),
            "Hz",
        )
    srcs = data.get("sources", {})
    if not isinstance(srcs, dict) or not all(isinstance(v, str) for v in srcs.values()):
        raise ParameterError(f"{source}: sources", srcs, "a table of texts")
    for name in ("name", "description"):
        if name in data and not isinstance(data[name], str):
            raise ParameterError(f"{source}: {name}", data[name], "a text")
    return Device(
        name=data.get("name", Path(source).stem),
        viscosity=math.nan if viscosity is None else viscosity,
        links=links,
        joints=joints,
        field=FieldSpec(b_x, b_y, freq, **wave),
        source=source,
        description=data.get("description", ""),
        sources=dict(srcs),
    )


def preset_names() -> list[str]:
    """Names of the preset devices shipped with magswim."""
    files = resources.files(PRESET_PACKAGE).iterdir()
    return sorted(p.name[: -len(".toml")] for p in files if p.name.endswith(".toml"))


def load_device(source: str | Path) -> Device:
    """A device from a preset name (:func:`preset_names`) or a TOML file path.

    Examples
    --------
    >>> d = load_device("example")
    >>> g = d.groups()
    >>> round(g["t_m"], 6), round(g["alpha"], 6), round(g["beta"], 6), round(g["eps"], 6)
    (0.04, 6.0, 0.2, 0.8)
    """
    text_source = str(source)
    if isinstance(source, str) and source in preset_names():
        text = resources.files(PRESET_PACKAGE).joinpath(f"{source}.toml").read_text("utf-8")
        return parse_device(text, f"preset {source}")
    path = Path(source)
    if not path.is_file():
        names = preset_names()
        why = "not a file" if path.exists() else "no such file"
        hint = did_you_mean(text_source, names)
        raise ParameterError(
            "device", text_source, f"a device file or a preset name ({', '.join(names)})",
            f"{why}: {path}" + (f"; {hint}" if hint else ""),
        )  # fmt: skip
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ParameterError(
            "device", text_source, "a readable UTF-8 TOML file", str(exc)
        ) from None
    return parse_device(text, path.name)


__all__ = [
    "Device",
    "FieldSpec",
    "Joint",
    "Link",
    "load_device",
    "parameter_paths",
    "parameter_unit",
    "parse_device",
    "preset_names",
]
