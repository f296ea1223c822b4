"""``magswim optimize``: the optimal design of the leading-order theory (case I, II or III)."""

from __future__ import annotations

import argparse

from magswim.cli.commands._common import print_json
from magswim.cli.commands._output import SOLVED_DIGITS

CASES = ("I", "II", "III")

NAME = "optimize"
HELP = "optimal design (alpha, beta, omega_v) maximising the leading-order speed V"
DESCRIPTION = """\
Maximise the leading-order speed V(omega_v)/(eps^2 l/t_m) = (1 - beta) D/T^2 over the design:
case I (beta = 0, alpha free), case II (alpha = 0, beta free), case III (both free, within the
stable region of eq. (5) and |beta| < 1). Prints alpha and beta (dimensionless), omega_v in units
of 1/t_m, V_norm in units of eps^2 l/t_m and X_norm = X(omega_v)/(eps^2 l).

examples:
  magswim optimize --case III --json
"""


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--case",
        choices=CASES,  # magswim.design.optimum.CASES (not imported: scipy.optimize is slow)
        type=str.upper,
        required=True,
        help="design case (no unit): I = one magnetized link (beta = 0), II = free joint "
        "(alpha = 0), III = both free",
    )
    parser.add_argument(
        "--json",
        action="store_true",
        help="print one JSON object instead of text (no unit; docs/output.md)",
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from magswim.design.optimum import leading_order_optimum

    d = leading_order_optimum(args.case)
    out = {
        "case": d.case,
        "alpha": d.alpha,
        "beta": d.beta,
        "omega_v": d.omega,
        "V_norm": d.V_norm,
        "X_norm": d.X_norm,
        "stable": d.stable,
        "message": d.message,
    }
    if args.json:
        print_json(NAME, out, digits=SOLVED_DIGITS)
    else:
        print(
            f"case {d.case}: alpha = {d.alpha:.6g}, beta = {d.beta:.6g}, "
            f"omega_v = {d.omega:.6g} [1/t_m]"
        )
        print(
            f"V(omega_v) = {d.V_norm:.6g} [eps^2 l/t_m], X(omega_v) = {d.X_norm:.6g} [eps^2 l]"
            f" ({'stable' if d.stable else 'unstable'}; {d.message})"
        )
    return 0
