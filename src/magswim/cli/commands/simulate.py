"""``magswim simulate``: integrate the equations of motion, write CSV and a PNG."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from magswim import _validation as check
from magswim.cli.commands._common import (
    add_swimmer_arguments,
    positive_float,
    positive_int,
    print_json,
    problem_from_args,
)
from magswim.cli.commands._output import SOLVED_DIGITS, exact
from magswim.errors import ParameterError
from magswim.solvers.integrate import METHODS, simulate

#: Longest run, in field periods (the work bound of the command: about a minute on one core
#: under load; longer runs belong in the library's :func:`magswim.simulate`, or in ``gait``).
MAX_PERIODS = 1000
#: Runs longer than this many periods show a progress bar (when stderr is a terminal).
PROGRESS_PERIODS = 50
#: Shortest run, in units of t_m (shorter is below the resolution of the dynamics' time scale).
MIN_T_END = 1e-9
#: Smallest absolute tolerance (states are O(1) in l and rad).
MIN_ATOL = 1e-20

NAME = "simulate"
HELP = "integrate the equations of motion from q(0) and write the trajectory (CSV + PNG)"
DESCRIPTION = """\
Integrate the nonlinear equations of motion (paper, eq. 3) from q(0) = (x, y, theta, phi_1, ...)
and write the trajectory as CSV and a PNG (+ PDF) with the theta-phi and x-y planes (paper,
Fig. 1(b)-(c)). Times are in s (physical flags, --device) or t_m (dimensionless flags); lengths
in m or l; angles in rad. The CSV header names the unit of each column as the JSON keys do
(docs/output.md): "t_s,x_m,y_m,theta_rad,phi_rad" (physical) or
"t_t_m,x_l,y_l,theta_rad,phi_rad" (dimensionless); an N-link device has phi1 .. phi{N-1}.

Work bound: at most 1000 field periods, and at most 5e4 + 2e3 per period right-hand side
evaluations (an integration that needs more stops with integration_failed). For the periodic
steady state use `magswim gait` (no transient), for longer runs the library's simulate().

examples:
  magswim simulate --t-end 30 --out fig1            # the paper's Fig. 1 example (t in t_m)
  magswim simulate --device example --frequency 10Hz --periods 20 --out micro
  magswim simulate --alpha 5 --beta 0 --eps 0.4 --omega 2.236 --periods 20 --out run
"""


def register(parser: argparse.ArgumentParser) -> None:
    add_swimmer_arguments(parser)
    s = parser.add_argument_group("integration")
    s.add_argument("--t-end", type=positive_float, help="end time [s or t_m] (default 40 t_m)")
    s.add_argument("--periods", type=positive_float, help="end time as a number of field periods")
    s.add_argument("--points", type=positive_int, default=4001, help="output times (default 4001)")
    s.add_argument(
        "--q0",
        type=str,
        default=None,
        help="initial state x,y,theta,phi_1,... [length, length, rad, rad...] (default 0)",
    )
    s.add_argument("--method", choices=METHODS, default="LSODA", help="solve_ivp method")
    s.add_argument(
        "--rtol", type=positive_float, default=1e-9, help="relative tolerance, in [1e-14, 0.1]"
    )
    s.add_argument(
        "--atol",
        type=positive_float,
        default=1e-12,
        help=f"absolute tolerance [l or m, rad], >= {MIN_ATOL:g}",
    )
    parser.add_argument(
        "--out",
        default="trajectory",
        help="output path stem: writes STEM.csv, STEM.png, STEM.pdf (a missing last directory "
        "is created, under an existing one)",
    )
    parser.add_argument("--no-plot", action="store_true", help="write the CSV only")
    parser.add_argument("--json", action="store_true", help="print a JSON summary")
    parser.set_defaults(func=run)


def plot_length_unit(args: argparse.Namespace, prob) -> tuple[str, float]:  # noqa: ANN001
    """``(label, metres per unit)`` of the lengths in the PNG, as ``magswim animate`` shows them:
    ``l`` for a dimensionless run; for a physical one the unit of the device file's link length,
    else the SI prefix that fits the link length (``µm`` for a 10 um link)."""
    if prob.mode == "dimensionless":
        return "l", 1.0
    from magswim.parameters import device_units as du

    device = getattr(args, "device", None)
    given = du.units_of_source(device).get("link1.length") if device else None
    unit = given or du.fitting_unit(prob.length, "length")
    return du.unit_label(unit), du.si_factor(unit)


def _t_end(args: argparse.Namespace, prob) -> float:  # noqa: ANN001 - a _common.Problem
    if args.t_end is not None and args.periods is not None:
        raise ParameterError("--t-end/--periods", (args.t_end, args.periods), "one of the two")
    if args.periods is not None:
        return args.periods * prob.field.period
    return 40.0 * prob.t_m if args.t_end is None else args.t_end


def _q0(text: str | None, n_q: int, names: str) -> np.ndarray:
    if text is None:
        return np.zeros(n_q)
    try:
        q0 = np.array([float(v) for v in text.split(",")])
    except ValueError:
        raise ParameterError("--q0", text, f"{n_q} comma-separated numbers {names}") from None
    if q0.shape != (n_q,) or not np.all(np.isfinite(q0)):
        raise ParameterError("--q0", text, f"{n_q} comma-separated finite numbers {names}")
    return q0


def _stem(out: str) -> Path:
    stem = Path(out)
    if stem.suffix in (".csv", ".png", ".pdf"):
        stem = stem.with_suffix("")
    check.output_path("--out", stem.with_suffix(".csv"))
    if not stem.parent.exists() and not stem.parent.parent.exists():
        raise ParameterError(
            "--out", out, "a path whose directory exists or whose parent directory exists"
        )
    return stem


def _check_work(args: argparse.Namespace, prob, t_end: float) -> float:  # noqa: ANN001
    """The number of field periods of the run, within :data:`MAX_PERIODS` and above
    :data:`MIN_T_END`."""
    if args.atol < MIN_ATOL:
        raise ParameterError("--atol", args.atol, f">= {MIN_ATOL:g}")
    n_periods = t_end / prob.field.period
    t_m_units = t_end / prob.t_m if prob.mode == "physical" else t_end
    flag = "--periods" if args.periods is not None else "--t-end"
    given = args.periods if args.periods is not None else t_end
    if not n_periods <= MAX_PERIODS:
        raise ParameterError(
            flag, given,
            f"at most {MAX_PERIODS:g} field periods (the work bound; here {n_periods:.3g})",
        )  # fmt: skip
    if not t_m_units >= MIN_T_END:
        raise ParameterError(
            flag, given, f"an end time >= {MIN_T_END:g} t_m (here {t_m_units:.3g} t_m)"
        )
    return n_periods


def csv_columns(names: str, prob) -> list[str]:  # noqa: ANN001
    """The CSV's column names, the unit in each (docs/output.md): ``t_s, x_m, y_m, theta_rad,
    phi_rad`` (physical) or ``t_t_m, x_l, y_l, theta_rad, phi_rad`` (dimensionless)."""
    tu, lu = ("s", "m") if prob.mode == "physical" else ("t_m", "l")
    return [f"t_{tu}", f"x_{lu}", f"y_{lu}", *(f"{a}_rad" for a in names.split(",")[2:])]


def _write(traj, stem: Path, names: str, prob, plot: tuple[str, float] | None) -> list[str]:  # noqa: ANN001
    """Write ``STEM.csv`` and (unless ``plot`` is None) ``STEM.png``/``.pdf``. The CSV is in
    SI (``s``, ``m``) for a physical run and in ``t_m``, ``l`` for a dimensionless one; the
    figure uses the same time unit and the length unit ``plot`` (:func:`plot_length_unit`)."""
    stem.parent.mkdir(exist_ok=True)
    csv = stem.with_suffix(".csv")
    data = np.column_stack([traj.t, traj.q])
    tu = "s" if prob.mode == "physical" else "t_m"
    header = ",".join(csv_columns(names, prob))
    np.savetxt(csv, data, delimiter=",", header=header, comments="", fmt="%.12g")
    files = [str(csv)]
    if plot is not None:
        from magswim.paper.figures.fig1 import plot_trajectory
        from magswim.plotting.style import save

        unit, size = plot
        fig = plot_trajectory(traj, time_unit=tu, length_unit=unit, length_scale=size)
        files += [str(p) for p in save(fig, stem.with_suffix(".png"))]
    return files


def run(args: argparse.Namespace) -> int:
    prob = problem_from_args(args)
    t_end = _t_end(args, prob)
    n_q = prob.model.n_coords
    names = "x,y,theta," + ",".join(f"phi{j}" for j in range(1, n_q - 2)) if n_q > 4 else None
    names = names or "x,y,theta,phi"
    q0 = _q0(args.q0, n_q, names)
    stem = _stem(args.out)
    n_periods = _check_work(args, prob, t_end)
    traj = simulate(
        prob.model,
        (0.0, t_end),
        q0,
        n_eval=args.points,
        method=args.method,
        rtol=args.rtol,
        atol=args.atol,
        max_nfev=int(5e4 + 2e3 * max(n_periods, 1.0)),
        progress=sys.stderr.isatty() and n_periods > PROGRESS_PERIODS,
    )
    plot = None if args.no_plot else plot_length_unit(args, prob)
    files = _write(traj, stem, names, prob, plot)
    tu = "s" if prob.mode == "physical" else "t_m"
    columns = csv_columns(names, prob)
    t_given = args.t_end is not None and args.periods is None
    summary = {
        "files": files,
        f"t_end_{tu}": exact(t_end) if t_given else t_end,
        "status": traj.status.label,
        "message": traj.message,
        "nfev": traj.nfev,
        "final_state": dict(zip(columns[1:], traj.q[-1], strict=True)),
        **prob.inputs(),
    }
    if prob.mode == "physical":
        summary |= {"frequency_Hz": prob.physical(0.0, 0.0)["frequency_Hz"], "t_m_s": prob.t_m}
    if args.json:
        print_json(NAME, summary, digits=SOLVED_DIGITS)
    else:
        print(
            f"integrated to t = {t_end:.6g} {tu} ({traj.nfev} evaluations); "
            f"wrote {', '.join(files)}"
        )
    return 0
