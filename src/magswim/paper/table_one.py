"""Experimental magnetic microswimmers against the model's bounds (paper, Table I).

The data of Dreyfus et al. [4, 13] and Pak et al. [5] ship with magswim as
``magswim/data/experiments.csv`` with their sources in ``magswim/data/experiments_sources.json``.
They are the one input that is transcribed (they are measurements); ``eps = b_y/b_x`` is recomputed
from the printed field components.

The model row is computed by the project: the swimmer's total length is ``L = 2 l``, so

* ``X*/(eps^2 L) = (X_max/(eps^2 l))/2``, the supremum of the leading-order displacement per cycle
  over **all** stable designs, ``|beta| <= 1``
  (:func:`magswim.paper.bound_check.leading_order_supremum`: ``pi/8``, approached as
  ``omega_x -> 0`` on the stability boundary at ``(alpha, beta) -> (-4, 1/3)``).
  The paper's 0.31 is the case I value ``pi/10`` (kept as ``X_star_case_I_norm``);
* ``V*/(eps^2 L f_v) = X(omega_v)/(eps^2 L) = (2 pi/omega_v) (V/(eps^2 l/t_m))/2`` at the fastest
  design (case III), since ``V/(L f) = X/L``;
* ``f_v = omega_v/(2 pi)`` in units of ``1/t_m``.

The optimal designs come from :mod:`magswim.design.optimum`.
"""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass, fields
from importlib import resources

from magswim.design.optimum import displacement_bound_case_I, leading_order_optimum
from magswim.errors import ParameterError
from magswim.paper.bound_check import body_length_in_links, leading_order_supremum

DATA_PACKAGE = "magswim.paper"
DATA_FILE = "experiments.csv"
SOURCES_FILE = "experiments_sources.json"


@dataclass(frozen=True)
class Experiment:
    """One experimental microswimmer of Table I.

    Attributes
    ----------
    key, name, references, actuation
        Identifier, display name, the paper's reference numbers, and how it is driven.
    L_um
        Total body length ``L`` [micrometre].
    b_y, b_x
        Field components as printed (only their ratio is used).
    eps_printed
        ``b_y/b_x`` as printed (rounded).
    X_star_norm, f_x_Hz
        Maximal displacement per period ``X*/(eps^2 L)`` and its frequency [Hz].
    V_star_norm, f_v_Hz
        Maximal speed ``V*/(eps^2 L f_v)`` and its frequency [Hz].
    sources
        Which reference each value comes from.
    """

    key: str
    name: str
    references: str
    actuation: str
    L_um: float
    b_y: float
    b_x: float
    eps_printed: float
    X_star_norm: float
    f_x_Hz: float
    V_star_norm: float
    f_v_Hz: float
    sources: str

    @property
    def eps(self) -> float:
        """``eps = b_y/b_x`` recomputed from the printed components."""
        return self.b_y / self.b_x

    @property
    def X_star(self) -> float:
        """Maximal displacement per period ``X* = (X*/(eps^2 L)) eps^2`` in units of ``L``."""
        return self.X_star_norm * self.eps**2

    @property
    def V_star_um_s(self) -> float:
        """Maximal speed ``V*`` [micrometre/s] = ``(V*/(eps^2 L f_v)) eps^2 L f_v``."""
        return self.V_star_norm * self.eps**2 * self.L_um * self.f_v_Hz


_FLOAT_COLUMNS = (
    "L_um",
    "b_y",
    "b_x",
    "eps_printed",
    "X_star_norm",
    "f_x_Hz",
    "V_star_norm",
    "f_v_Hz",
)


def load_experiments() -> list[Experiment]:
    """The experimental rows of Table I from the packaged CSV file."""
    text = resources.files(DATA_PACKAGE).joinpath("data", DATA_FILE).read_text(encoding="utf-8")
    rows = list(csv.DictReader(text.splitlines()))
    out = []
    for row in rows:
        try:
            values = {c: float(row[c]) for c in _FLOAT_COLUMNS}
        except (KeyError, ValueError) as exc:
            raise ParameterError(DATA_FILE, row, "rows with numeric Table I columns") from exc
        out.append(
            Experiment(
                key=row["key"],
                name=row["microswimmer"],
                references=row["references"],
                actuation=row["actuation"],
                sources=row["sources"],
                **values,
            )
        )
    return out


def load_sources() -> dict:
    """The references and column meanings of the experimental data (packaged JSON file)."""
    text = resources.files(DATA_PACKAGE).joinpath("data", SOURCES_FILE).read_text(encoding="utf-8")
    return json.loads(text)


# ---------------------------------------------------------------------- the model's bounds
@dataclass(frozen=True)
class ModelBounds:
    """The model row of Table I, computed by magswim.

    Attributes
    ----------
    X_star_norm
        ``X*/(eps^2 L)`` with ``L = 2l``: half the supremum of ``X(omega_x)/(eps^2 l)`` over every
        stable design with ``|beta| <= 1``.
    X_star_case_I_norm
        The same supremum over case I only (``beta = 0``, ``alpha -> 0``): the paper's 0.31.
    X_star_alpha, X_star_beta
        Where the supremum is approached (on the stability boundary ``D -> 0+``).
    V_star_norm
        ``V*/(eps^2 L f_v)`` at the fastest design.
    f_v_t_m
        ``f_v t_m = omega_v/(2 pi)`` of the fastest design.
    alpha, beta, omega_v
        The fastest design.
    X_max_norm_l, V_max_norm_l
        The same bounds per link length: ``X_max/(eps^2 l)`` and ``V/(eps^2 l/t_m)``.
    source
        The functions they were computed with.
    """

    X_star_norm: float
    X_star_case_I_norm: float
    X_star_alpha: float
    X_star_beta: float
    V_star_norm: float
    f_v_t_m: float
    alpha: float
    beta: float
    omega_v: float
    X_max_norm_l: float
    V_max_norm_l: float
    source: str


def model_bounds() -> ModelBounds:
    """The model row of Table I (``L = 2 l``; module docstring), computed once here.

    ``X*`` from :func:`~magswim.paper.bound_check.leading_order_supremum` (all stable designs),
    its case I value from :func:`~magswim.design.optimum.displacement_bound_case_I`, and ``V*,
    f_v`` from the case III optimum :func:`~magswim.design.optimum.leading_order_optimum`
    ``("III")``.
    """
    sup = leading_order_supremum()
    bound = displacement_bound_case_I()
    best = leading_order_optimum("III")
    links = body_length_in_links()  # L/l
    return ModelBounds(
        X_star_norm=sup.per_L,
        X_star_case_I_norm=bound.value / links,
        X_star_alpha=sup.alpha,
        X_star_beta=sup.beta,
        V_star_norm=(2.0 * math.pi / best.omega) * best.V_norm / links,
        f_v_t_m=best.omega / (2.0 * math.pi),
        alpha=best.alpha,
        beta=best.beta,
        omega_v=best.omega,
        X_max_norm_l=sup.value,
        V_max_norm_l=best.V_norm,
        source=(
            "magswim.paper.bound_check.leading_order_supremum(), magswim.design: "
            'displacement_bound_case_I(), leading_order_optimum("III")'
        ),
    )


# ---------------------------------------------------------------------- the table
@dataclass(frozen=True)
class ComparisonRow:
    """One row of the comparison table (values already formatted for display)."""

    name: str
    L: str
    eps: str
    X_star_norm: str
    f_x: str
    V_star_norm: str
    f_v: str
    f_v_t_m: str
    X_fraction: str = ""
    V_fraction: str = ""

    def cells(self) -> tuple[str, ...]:
        """The row's cells in the order of :attr:`ComparisonTable.HEADER`."""
        return tuple(getattr(self, f.name) for f in fields(self))


@dataclass(frozen=True)
class ComparisonTable:
    """Table I with the model row computed by magswim, and each experiment's fraction of the
    model's bounds.

    """

    experiments: list[Experiment]
    model: ModelBounds

    HEADER = (
        "Microswimmer",
        "L (um)",
        "eps = b_y/b_x",
        "X*/(eps^2 L)",
        "f_x (Hz)",
        "V*/(eps^2 L f_v)",
        "f_v (Hz)",
        "f_v t_m",
        "X*/X*_model",
        "V*/V*_model",
    )

    def rows(self) -> list[ComparisonRow]:
        out = []
        for e in self.experiments:
            xf = f"{e.X_star_norm / self.model.X_star_norm:.2f}"
            vf = f"{e.V_star_norm / self.model.V_star_norm:.2f}"
            out.append(
                ComparisonRow(
                    f"{e.name} {e.references}",
                    f"{e.L_um:g}",
                    f"{e.b_y:g}/{e.b_x:g} = {e.eps:.2f}",
                    f"{e.X_star_norm:g}",
                    f"{e.f_x_Hz:g}",
                    f"{e.V_star_norm:g}",
                    f"{e.f_v_Hz:g}",
                    "-",
                    xf,
                    vf,
                )
            )
        m = self.model
        out.append(
            ComparisonRow(
                "Our model (magswim)",
                "2l",
                "",
                f"{m.X_star_norm:.3f} (case I: {m.X_star_case_I_norm:.3f})",
                "-",
                f"{m.V_star_norm:.3f}",
                "-",
                f"{m.f_v_t_m:.3f}",
                "1",
                "1",
            )
        )
        return out

    def to_markdown(self) -> str:
        """The table as GitHub-flavoured Markdown."""
        lines = ["| " + " | ".join(self.HEADER) + " |", "|" + " --- |" * len(self.HEADER)]
        for r in self.rows():
            lines.append("| " + " | ".join(r.cells()) + " |")
        return "\n".join(lines)

    def as_records(self) -> list[dict[str, str]]:
        """Rows as dictionaries keyed by :attr:`HEADER`."""
        recs = []
        for r in self.rows():
            recs.append(dict(zip(self.HEADER, r.cells(), strict=True)))
        return recs


def comparison_table() -> ComparisonTable:
    """Table I: the experiments and the model's bounds computed by magswim."""
    return ComparisonTable(load_experiments(), model_bounds())
