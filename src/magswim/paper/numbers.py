"""Every number the paper states, and how magswim computes it.

The printed data (key, quantity, where it is printed, the printed text, its value, the agreement
tolerance and why, the method) are a data file shipped in the package,
``magswim/paper/data/paper_numbers.toml`` (:func:`load_numbers`); the computations are code,
:data:`COMPUTATIONS` (key -> function of no arguments returning a float) built on the model, the
perturbation theory of :mod:`magswim.theory.leading_order`, the optimal designs of
:mod:`magswim.design.optimum`, the bound check of :mod:`magswim.paper.bound_check`, the spring
derivation and the experimental data. :func:`evaluate_all` evaluates every number; each gets a
:class:`Verdict`.

Tolerances: a number printed with ``d`` decimals (``"0.523"``, ``"approx 2.7"``) agrees when
``|computed - printed| <= 0.5 * 10^-d`` (rounding of the print); exact printed expressions
(``sqrt(5)``, ``1/3``, ``4/3``) agree to a tolerance set by the numerical method that computes
them, stated per entry. The comparison is always absolute; the relative difference is shown only
where the printed value is not 0.
"""

from __future__ import annotations

import csv
import enum
import io
import math
import tomllib
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass
from functools import cache
from importlib import resources

import numpy as np

from magswim._numerics import hessian_entry, jacobian

#: Sample point at which the printed coefficient formulas of eqs. (4) and (6) are checked.
SAMPLE_ALPHA, SAMPLE_BETA = 2.0, 0.3

#: The data file of printed numbers, inside the package ``magswim.paper``.
DATA_FILE = "paper_numbers.toml"


class Verdict(enum.Enum):
    """Outcome of comparing one computed number with the print (``str()`` is the word shown)."""

    AGREES = "agrees"
    DIFFERS = "differs"
    FAILED = "failed"

    def __str__(self) -> str:
        return self.value


def digits_tolerance(text: str) -> float:
    """Half a unit of the last printed digit of a decimal ``text`` (``"0.523"`` -> 5e-4)."""
    t = text.strip().lstrip("~≈-+ ").rstrip("%")
    if "." in t:
        return 0.5 * 10.0 ** -len(t.split(".")[1])
    return 0.5


@dataclass(frozen=True)
class PaperNumber:
    """One number printed in the paper (a row of the data file) with its computation.

    Attributes
    ----------
    key
        Identifier.
    quantity
        What it is.
    where
        Where the paper prints it.
    printed
        The printed text.
    value
        Its value (for a printed expression, its exact value).
    tolerance
        Absolute agreement tolerance.
    tolerance_reason
        Why that tolerance.
    method
        How magswim computes it.
    compute
        The computation (no arguments, returns a float).
    """

    key: str
    quantity: str
    where: str
    printed: str
    value: float
    tolerance: float
    tolerance_reason: str
    method: str
    compute: Callable[[], float]


@dataclass(frozen=True)
class NumberRow:
    """A :class:`PaperNumber` evaluated.

    ``difference = computed - value``; ``relative_difference`` is ``difference/|value|`` and
    ``None`` where the printed value is 0 (no relative comparison with 0).
    """

    key: str
    quantity: str
    where: str
    printed: str
    value: float
    computed: float | None
    difference: float | None
    relative_difference: float | None
    tolerance: float
    status: Verdict
    method: str
    message: str = ""

    def as_dict(self) -> dict:
        d = asdict(self)
        d["status"] = str(self.status)
        return d


# ---------------------------------------------------------------------- model-level helpers
def _rigid_alignment_t_m() -> float:
    """``t_m`` of a straight rigid swimmer (phi held at 0), h1 = 0, from the model with
    ``c_t = l = b_x = h2 = 1``: ``theta' = -sin(theta)/t_m`` (paper, text after Fig. 2)."""
    from magswim.model.chain import ChainModel
    from magswim.parameters.field import OscillatingField
    from magswim.parameters.swimmer import Swimmer

    model = ChainModel(
        Swimmer.two_link(l=1.0, k=0.0, h1=0.0, h2=1.0, c_t=1.0), OscillatingField(1.0, 0.0, 1.0)
    )
    theta = 1e-3
    q = np.array([0.0, 0.0, theta, 0.0])
    r = model.resistance(q)[:3, :3]  # phi frozen: rigid-body block of the resistance
    f = model.forces(0.0, q)[:3]
    theta_dot = np.linalg.solve(r, f)[2]
    return float(-math.sin(theta) / theta_dot)


def _joint_rate(phi: float) -> float:
    """``phi'/phi`` at joint angle ``phi`` with no field (h1 = h2 = 0), ``k = c_t = l = 1``."""
    from magswim.model.chain import ChainModel
    from magswim.parameters.field import OscillatingField
    from magswim.parameters.swimmer import Swimmer

    model = ChainModel(
        Swimmer.two_link(l=1.0, k=1.0, h1=0.0, h2=0.0, c_t=1.0), OscillatingField(1.0, 0.0, 1.0)
    )
    return float(model.rhs(0.0, np.array([0.0, 0.0, 0.0, phi]))[3] / phi)


def _angle_dynamics(alpha: float, beta: float, by: float = 0.0) -> Callable:
    """``(theta, phi) -> (theta', phi')`` of the dimensionless model with ``B = (1, by)``."""
    from magswim.model import equations as eq
    from magswim.model.chain import ChainModel

    model = ChainModel.dimensionless(alpha=alpha, beta=beta, eps=0.0, omega=1.0)

    def f(theta: float, phi: float, b_y: float = by) -> np.ndarray:
        q = np.array([0.0, 0.0, theta, phi])
        return eq.velocities(
            q,
            np.array([1.0, b_y]),
            model.lengths,
            model.magnetizations,
            model.c_t,
            model.c_n,
            model.joint_torques(q),
        )

    return f


def _eq4_entry(i: int, j: int | None) -> float:
    """Entry of eq. (4) at the sample point: ``A[i, j]`` by central differences of the model's
    angle dynamics at ``q = 0`` (``j = None``: the forcing vector, exact since ``q'`` is linear
    in ``B`` at fixed ``q``)."""
    f = _angle_dynamics(SAMPLE_ALPHA, SAMPLE_BETA)
    if j is None:
        return float(f(0.0, 0.0, 1.0)[2 + i])
    jac = jacobian(lambda z: f(z[0], z[1])[2:], np.zeros(2), scheme="central")
    return float(jac[i, j])


def _eq6_coefficient(a: str, b: str) -> float:
    """Coefficient of the monomial ``a b`` in ``x'_(2)`` (eq. 6) at the sample point, from the
    Hessian of the model's ``x'(theta, phi, b_y)`` at 0 by central differences."""
    f = _angle_dynamics(SAMPLE_ALPHA, SAMPLE_BETA)
    idx = {"theta": 0, "phi": 1, "s": 2}

    def xdot(z: np.ndarray) -> float:
        return float(f(z[0], z[1], z[2])[0])

    i, j = idx[a], idx[b]
    hess = hessian_entry(xdot, np.zeros(3), i, j)
    return float(hess / 2 if i == j else hess)


def _stability_threshold(case: str) -> float:
    """Where the straight swimmer loses stability: the ``alpha`` (case I, beta = 0) or ``beta``
    (case II, alpha = 0) at which the largest real part of the eigenvalues of the model's
    linearised angle dynamics crosses 0 (bisection on the numerical Jacobian)."""
    from scipy.optimize import brentq

    def growth(p: float) -> float:
        alpha, beta = (p, 0.0) if case == "I" else (0.0, p)
        return _growth_rate(alpha, beta)

    return float(brentq(growth, -0.5, 0.5, xtol=1e-12))


def _eq5_alpha_min(beta: float) -> float:
    """Smallest stable ``alpha`` at given ``beta`` (bisection on the numerical eigenvalues)."""
    from scipy.optimize import brentq

    return float(brentq(lambda alpha: _growth_rate(alpha, beta), -15.0, 0.0, xtol=1e-12))


def _growth_rate(alpha: float, beta: float) -> float:
    """Largest real part of the eigenvalues of the model's linearised angle dynamics (central
    differences of the numerical right-hand side at the straight state)."""
    f = _angle_dynamics(alpha, beta)
    jac = jacobian(lambda z: f(z[0], z[1])[2:], np.zeros(2), scheme="central")
    return float(np.max(np.linalg.eigvals(jac).real))


# ---------------------------------------------------------------------- theory / designs
def _optimum(case: str) -> dict[str, float]:
    """``alpha, beta, omega_v, V_norm`` of the optimal design of ``case`` ("I", "II", "III"):
    :func:`magswim.design.optimum.leading_order_optimum`."""
    from magswim.design.optimum import leading_order_optimum

    d = leading_order_optimum(case)
    return {"alpha": d.alpha, "beta": d.beta, "omega_v": d.omega, "V_norm": d.V_norm}


def _omega_x(alpha: float, beta: float) -> float:
    from magswim import theory

    return float(theory.omega_x(alpha=alpha, beta=beta))


def _omega_v(alpha: float, beta: float) -> float:
    from magswim import theory

    return float(theory.omega_v(alpha=alpha, beta=beta))


def _x_bound_case_i() -> float:
    """``lim_{alpha -> 0} X(omega_x)/(eps^2 l)`` of case I:
    :func:`magswim.design.optimum.displacement_bound_case_I`."""
    from magswim.design.optimum import displacement_bound_case_I

    return float(displacement_bound_case_I().value)


def _x_sup_per_L() -> float:  # noqa: N802
    """Supremum of ``X(omega_x)/(eps^2 L)`` over the stable designs, ``|beta| <= 1``."""
    from magswim.paper.bound_check import leading_order_supremum

    return leading_order_supremum().per_L


def _links_per_body() -> int:
    """``L/l`` (:func:`magswim.paper.bound_check.body_length_in_links`)."""
    from magswim.paper.bound_check import body_length_in_links

    return body_length_in_links()


@cache
def _table_i():
    from magswim.paper.table_one import model_bounds

    return model_bounds()


def _eps(key: str) -> float:
    from magswim.paper.table_one import load_experiments

    return {e.key: e for e in load_experiments()}[key].eps


def _spring_coefficient() -> float:
    """``k / (k~ b (l0 - 2b))`` from the SymPy series of the spring torque."""
    import sympy as sp

    from magswim.design.spring import derive_spring_law

    law = derive_spring_law()
    _, k_tilde, l0, b = law.symbols
    return float(sp.simplify(law.effective_stiffness / (k_tilde * b * (l0 - 2 * b))))


# ---------------------------------------------------------------------- computations
#: How magswim computes each printed number, by the key of the data file.
COMPUTATIONS: Mapping[str, Callable[[], float]] = {
    "t_m_coefficient": _rigid_alignment_t_m,
    "t_k_coefficient": lambda: -1.0 / _joint_rate(1e-6),
    "phi_relaxation_phi1": lambda: -_joint_rate(1.0),
    "eq4_A11": lambda: _eq4_entry(0, 0),
    "eq4_A12": lambda: _eq4_entry(0, 1),
    "eq4_A21": lambda: _eq4_entry(1, 0),
    "eq4_A22": lambda: _eq4_entry(1, 1),
    "eq4_b1": lambda: _eq4_entry(0, None),
    "eq4_b2": lambda: _eq4_entry(1, None),
    "eq5_case_I": lambda: _stability_threshold("I"),
    "eq5_case_II": lambda: _stability_threshold("II"),
    "eq5_alpha_min": lambda: _eq5_alpha_min(0.45),
    "eq6_theta2": lambda: _eq6_coefficient("theta", "theta"),
    "eq6_phi2": lambda: _eq6_coefficient("phi", "phi"),
    "eq6_theta_phi": lambda: _eq6_coefficient("theta", "phi"),
    "eq6_theta_s": lambda: _eq6_coefficient("theta", "s"),
    "eq6_phi_s": lambda: _eq6_coefficient("phi", "s"),
    "omega_x_alpha5": lambda: _omega_x(5.0, 0.0),
    "omega_v_alpha5": lambda: _omega_v(5.0, 0.0),
    "X_bound_case_I": _x_bound_case_i,
    "case_I_alpha": lambda: _optimum("I")["alpha"],
    "case_I_omega_v": lambda: _optimum("I")["omega_v"],
    "case_I_V": lambda: _optimum("I")["V_norm"],
    "case_II_beta": lambda: _optimum("II")["beta"],
    "case_II_omega_v": lambda: _optimum("II")["omega_v"],
    "case_II_V": lambda: _optimum("II")["V_norm"],
    "case_II_vs_I": lambda: 100 * (_optimum("II")["V_norm"] / _optimum("I")["V_norm"] - 1),
    "case_III_alpha": lambda: _optimum("III")["alpha"],
    "case_III_beta": lambda: _optimum("III")["beta"],
    "case_III_omega_v": lambda: _optimum("III")["omega_v"],
    "case_III_V": lambda: _optimum("III")["V_norm"],
    "case_III_vs_II": lambda: 100 * (_optimum("III")["V_norm"] / _optimum("II")["V_norm"] - 1),
    "spring_coefficient": _spring_coefficient,
    "table_I_X_star": _x_sup_per_L,
    "table_I_X_star_case_I": lambda: _x_bound_case_i() / _links_per_body(),
    "table_I_V_star": lambda: _table_i().V_star_norm,
    "table_I_f_v": lambda: _table_i().f_v_t_m,
    "table_I_eps_dreyfus": lambda: _eps("dreyfus"),
    "table_I_eps_pak": lambda: _eps("pak"),
}


# ---------------------------------------------------------------------- the data file
def _value(text: str) -> float:
    """A printed expression's value (SymPy syntax; ``alpha``, ``beta`` = the sample point)."""
    import sympy as sp

    sample = {"alpha": sp.Float(SAMPLE_ALPHA), "beta": sp.Float(SAMPLE_BETA)}
    return float(sp.sympify(text, locals=sample))


def load_rows() -> list[dict]:
    """The rows of the data file ``paper_numbers.toml``, as dictionaries, in print order."""
    text = resources.files("magswim.paper").joinpath("data", DATA_FILE).read_text("utf-8")
    return tomllib.loads(text)["number"]


@cache
def load_numbers() -> tuple[PaperNumber, ...]:
    """The paper's numbers: the rows of the data file joined with :data:`COMPUTATIONS`.

    Raises
    ------
    KeyError
        If a row has no computation (a test checks the two match).
    """
    out = []
    for row in load_rows():
        printed = row["printed"]
        value = _value(row.get("value", printed.strip().lstrip("~≈").rstrip("%")))
        if "tolerance" in row:
            tol, reason = float(row["tolerance"]), row["tolerance_reason"]
        else:
            tol, reason = digits_tolerance(printed), "half a unit of the last printed digit"
        out.append(
            PaperNumber(
                key=row["key"],
                quantity=row["quantity"],
                where=row["where"],
                printed=printed,
                value=value,
                tolerance=tol,
                tolerance_reason=reason,
                method=row["method"],
                compute=COMPUTATIONS[row["key"]],
            )
        )
    return tuple(out)


# ---------------------------------------------------------------------- evaluation
def evaluate(number: PaperNumber) -> NumberRow:
    """Compute one number and compare it with the print (absolute difference against the
    tolerance). An exception or a non-finite value is :attr:`Verdict.FAILED` with its message."""
    common = dict(
        key=number.key,
        quantity=number.quantity,
        where=number.where,
        printed=number.printed,
        value=number.value,
        tolerance=number.tolerance,
        method=number.method,
    )
    try:
        computed = float(number.compute())
    except Exception as exc:  # noqa: BLE001 - reported in the table
        return NumberRow(
            computed=None,
            difference=None,
            relative_difference=None,
            status=Verdict.FAILED,
            message=f"{type(exc).__name__}: {exc}",
            **common,
        )
    if not math.isfinite(computed):
        return NumberRow(
            computed=computed,
            difference=None,
            relative_difference=None,
            status=Verdict.FAILED,
            message="non-finite value",
            **common,
        )
    diff = computed - number.value
    rel = diff / abs(number.value) if number.value != 0 else None
    status = Verdict.AGREES if abs(diff) <= number.tolerance else Verdict.DIFFERS
    return NumberRow(
        computed=computed, difference=diff, relative_difference=rel, status=status, **common
    )


def evaluate_all(numbers: tuple[PaperNumber, ...] | None = None) -> list[NumberRow]:
    """Every number of ``numbers`` (default: all of :func:`load_numbers`), evaluated."""
    return [evaluate(n) for n in (load_numbers() if numbers is None else numbers)]


def _difference_cell(r: NumberRow) -> str:
    if r.relative_difference is not None:
        return f"{r.relative_difference:+.2e} (rel.)"
    if r.difference is not None:
        return f"{r.difference:+.2e} (abs.)"
    return "-"


def to_markdown(rows: list[NumberRow]) -> str:
    """The table of paper numbers as Markdown (difference relative, or absolute where the
    printed value is 0)."""
    head = ("quantity", "where", "printed", "magswim", "difference", "status", "how")
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for r in rows:
        comp = "-" if r.computed is None else f"{r.computed:.6g}"
        status = str(r.status) if r.status is Verdict.AGREES else f"**{r.status}**"
        how = r.method + (f" ({r.message})" if r.message else "")
        cells = (r.quantity, r.where, r.printed, comp, _difference_cell(r), status, how)
        lines.append("| " + " | ".join(c.replace("|", "/") for c in cells) + " |")
    return "\n".join(lines)


def to_csv(rows: list[NumberRow]) -> str:
    """The table of paper numbers as CSV."""
    buf = io.StringIO()
    fields = list(NumberRow.__dataclass_fields__)
    w = csv.DictWriter(buf, fieldnames=fields)
    w.writeheader()
    for r in rows:
        w.writerow(r.as_dict())
    return buf.getvalue()
