"""``magswim theory``: leading-order perturbation theory at one design (paper, eqs. 4-10)."""

from __future__ import annotations

import argparse
import math

import numpy as np

from magswim import theory
from magswim.cli.commands._common import finite_float, positive_float, print_json
from magswim.cli.commands._output import exact, length_unit, quantity, zero_small

NAME = "theory"
HELP = "leading-order theory: stability, optimal frequencies, X and V (paper eqs. 4-10)"
DESCRIPTION = """\
Evaluate the leading-order perturbation theory of the two-link swimmer at one design
(alpha, beta): the eigenvalues of the first-order system (eq. 4, units 1/t_m), its stability
(eq. 5), the optimal frequencies omega_x (eq. 9) and omega_v (eq. 10) in units of 1/t_m, the
maximal displacement X_max_norm = X(omega_x)/(eps^2 l) and speed V_max_norm =
V(omega_v)/(eps^2 l/t_m), and with --omega also X_norm and V_norm at that frequency (eq. 8).
Outside the stable region of eq. (5) the steady-state quantities are null.

With --device (a two-link device file or preset), alpha and beta come from the device, the
optimal frequencies are also given in Hz (f_x, f_v), the best leading-order speed in the
device's length unit per second (um/s for a micro-swimmer), and --frequency [Hz] takes the place
of --omega. The --json keys carry their units (docs/output.md).

examples:
  magswim theory --alpha 5 --json
  magswim theory --alpha -2.7 --beta 0.45 --omega 1.82
  magswim theory --device example --frequency 14.6Hz
"""


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--alpha",
        type=finite_float,
        default=None,
        help="alpha = t_m/t_k = 16 k/(b_x h2) (dimensionless; negative = destabilizing spring); "
        "required unless --device",
    )
    parser.add_argument(
        "--beta",
        type=finite_float,
        default=None,
        help="beta = h1/h2 (dimensionless magnetization ratio; default 0)",
    )
    parser.add_argument(
        "--omega",
        type=positive_float,
        default=None,
        help="field angular frequency in units of 1/t_m (optional; adds X_norm and V_norm)",
    )
    parser.add_argument(
        "--device",
        default=None,
        metavar="NAME|FILE",
        help="a two-link device file or preset (no unit; replaces --alpha/--beta)",
    )
    parser.add_argument(
        "--frequency",
        default=None,
        metavar="F",
        help="with --device: field frequency [Hz] (units allowed: '14.6 Hz')",
    )
    parser.add_argument(
        "--json",
        action="store_true",
        help="print one JSON object instead of text (no unit; keys and units: docs/output.md)",
    )
    parser.set_defaults(func=run)


def _device_inputs(args: argparse.Namespace) -> tuple[float, float, float | None, dict]:
    """``alpha, beta, omega`` and the SI scales of a device (``--device``)."""
    from magswim.errors import ParameterError
    from magswim.parameters.device import load_device
    from magswim.parameters.quantities import to_si

    if args.alpha is not None or args.beta is not None or args.omega is not None:
        raise ParameterError("--device", args.device, "given without --alpha/--beta/--omega")
    d = load_device(args.device)
    f = None if args.frequency is None else to_si(args.frequency, "--frequency", "frequency")
    if f is not None and not f > 0:
        raise ParameterError("--frequency", args.frequency, "> 0 [Hz]")
    g = d.groups(frequency=f)
    f = d.field.frequency if f is None else f  # the file's frequency gives omega too
    scales = {"t_m_s": g["t_m"], "t_k_s": g["t_k"], "l_m": d.links[0].length, "eps": g["eps"],
              "frequency_Hz": f, "device": d.name}  # fmt: skip
    return g["alpha"], g["beta"], g.get("omega"), scales


def _physical(out: dict, s: dict) -> dict:
    """Unit-explicit values of a device's theory (SI units in the key names)."""
    t_m, l, eps = s["t_m_s"], s["l_m"], s["eps"]
    res = {"t_m_s": t_m, "t_k_s": s["t_k_s"], "l_m": l, "eps": eps}
    for w, key in (("omega_x", "f_x_Hz"), ("omega_v", "f_v_Hz")):
        res[key] = None if out[w] is None else out[w] / (2 * math.pi * t_m)
    res["V_max_m_per_s"] = (
        None if out["V_max_norm"] is None else out["V_max_norm"] * eps**2 * l / t_m
    )
    res["X_max_m"] = None if out["X_max_norm"] is None else out["X_max_norm"] * eps**2 * l
    if "V_norm" in out:
        res["frequency_Hz"] = exact(s["frequency_Hz"], converted=True)
        res["V_m_per_s"] = None if out["V_norm"] is None else out["V_norm"] * eps**2 * l / t_m
    return res


def _num(v: float) -> float | None:
    v = float(v)
    return None if math.isnan(v) else v


def evaluate(alpha: float, beta: float, omega: float | None = None) -> dict[str, object]:
    """The JSON object printed by ``magswim theory``."""
    nan = float("nan")
    lam = theory.eigenvalues(alpha=alpha, beta=beta)
    out: dict[str, object] = {
        "alpha": alpha,
        "beta": beta,
        "stable": bool(theory.is_stable(alpha=alpha, beta=beta)),
        "eigenvalues": [{"real": float(z.real), "imag": float(z.imag)} for z in np.ravel(lam)],
        "minus_trace": float(theory.minus_trace(alpha=alpha, beta=beta)),
        "determinant": float(theory.determinant(alpha=alpha, beta=beta)),
        "omega_x": _num(theory.omega_x(alpha=alpha, beta=beta, where_unstable=nan)),
        "omega_v": _num(theory.omega_v(alpha=alpha, beta=beta, where_unstable=nan)),
        "X_max_norm": _num(theory.X_max_norm(alpha=alpha, beta=beta, where_unstable=nan)),
        "V_max_norm": _num(theory.V_max_norm(alpha=alpha, beta=beta, where_unstable=nan)),
    }
    if omega is not None:
        out["omega"] = omega
        out["psi"] = float(theory.psi(omega=omega, alpha=alpha, beta=beta))
        out["X_norm"] = _num(theory.X_norm(omega=omega, alpha=alpha, beta=beta, where_unstable=nan))
        out["V_norm"] = _num(theory.V_norm(omega=omega, alpha=alpha, beta=beta, where_unstable=nan))
    return out


def _complex_text(re: float, im: float) -> str:
    re, im = zero_small([re, im], math.hypot(re, im))
    return f"{re + 0.0:.6g}" if im == 0 else f"{re + 0.0:.6g}{im:+.6g}i"


def run(args: argparse.Namespace) -> int:
    from magswim.errors import ParameterError

    scales = None
    if args.device is not None:
        alpha, beta, omega, scales = _device_inputs(args)
    else:
        if args.frequency is not None:
            raise ParameterError("--frequency", args.frequency, "used with --device")
        if args.alpha is None:
            raise ParameterError("--alpha", None, "given (or --device)")
        alpha, beta, omega = args.alpha, 0.0 if args.beta is None else args.beta, args.omega
    args.alpha, args.beta, args.omega = alpha, beta, omega
    out = evaluate(alpha, beta, omega)
    if scales is None:  # the inputs, echoed as given
        out["alpha"], out["beta"] = exact(alpha), exact(beta)
        if omega is not None:
            out["omega"] = exact(omega)
    else:
        out = {"device": scales["device"], **out, "physical": _physical(out, scales)}
    if args.json:
        print_json(NAME, out)
        return 0
    lam = ", ".join(_complex_text(e["real"], e["imag"]) for e in out["eigenvalues"])  # type: ignore[index, union-attr]
    print(
        f"alpha = {args.alpha:.6g}, beta = {args.beta:.6g}: "
        f"{'stable' if out['stable'] else 'UNSTABLE'} (eq. 5); eigenvalues {lam} [1/t_m]"
    )
    for key, unit in (
        ("omega_x", "1/t_m"),
        ("omega_v", "1/t_m"),
        ("X_max_norm", "eps^2 l"),
        ("V_max_norm", "eps^2 l/t_m"),
    ):
        v = out[key]
        print(f"{key} = {'n/a' if v is None else f'{v:.6g}'} [{unit}]")
    if args.omega is not None:
        for key, unit in (("X_norm", "eps^2 l"), ("V_norm", "eps^2 l/t_m")):
            v = out[key]
            print(f"{key}(omega={args.omega:.6g}) = {'n/a' if v is None else f'{v:.6g}'} [{unit}]")
    if scales is not None:
        ph = out["physical"]
        lu = length_unit(scales["l_m"])

        def hz(v: float | None) -> str:
            return "n/a" if v is None else f"{v:.4g} Hz"

        print(
            f"device {args.device} (t_m = {ph['t_m_s']:.4g} s, eps = {ph['eps']:.3g}): "
            f"f_x = {hz(ph['f_x_Hz'])}, f_v = {hz(ph['f_v_Hz'])}, "
            f"X_max = {quantity(ph['X_max_m'], lu)}, V_max = {quantity(ph['V_max_m_per_s'], lu)}/s"
        )
        if "V_m_per_s" in ph:
            print(
                f"at f = {ph['frequency_Hz']:.6g} Hz: V = {quantity(ph['V_m_per_s'], lu)}/s "
                "(leading order, eq. 8)"
            )
    return 0
