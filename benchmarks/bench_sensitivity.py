"""Cost of the adjoint gradient of V against one periodic solve and against finite differences.

Run: ``.venv/bin/python benchmarks/bench_sensitivity.py``. The point is a two-link swimmer
(case I, ``alpha = 5``) in a 7-harmonic waveform of ``b_y`` at ``omega = sqrt 5``: ``2 H + 1 =
15`` design variables (the cos and sin coefficients and the frequency), as in ``magswim
waveform --harmonics 7``. Three timings, best of 5, in the same run: one solve
(:func:`periodic_orbit`), the adjoint gradient of that orbit (:func:`orbit_sensitivity`, every
parameter at once), and the central-difference gradient (two solves per variable). Both
gradients must agree to 1e-6 of their size. A batch of 256 points is timed too.
"""

from __future__ import annotations

import time

import numpy as np

from magswim import ChainModel, FourierField
from magswim.solvers.periodic import periodic_orbit
from magswim.solvers.periodic.sensitivity import orbit_sensitivity

H = 7
RNG = np.random.default_rng(1)
COS = 0.4 * RNG.uniform(-1, 1, H) / np.arange(1, H + 1) ** 2
SIN = 0.4 * RNG.uniform(-1, 1, H) / np.arange(1, H + 1) ** 2
SIN[0] = 0.4
OMEGA = float(np.sqrt(5.0))


def model(omega=OMEGA, cos=COS, sin=SIN):  # noqa: ANN001, ANN201
    return ChainModel.dimensionless(
        alpha=5.0, beta=0.0, field=FourierField(1.0, omega, by_cos=cos, by_sin=sin)
    )


def best(fn, repeat=5):  # noqa: ANN001, ANN201
    t_best, out = np.inf, None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        t_best = min(t_best, time.perf_counter() - t)
    return t_best, out


def fd_gradient() -> np.ndarray:
    h = 1e-5
    grad = []
    for name in ("cos", "sin"):
        for i in range(H):
            c = {"cos": COS.copy(), "sin": SIN.copy()}
            c[name][i] += h
            vp = float(periodic_orbit(model(**c)).V)
            c[name][i] -= 2 * h
            vm = float(periodic_orbit(model(**c)).V)
            grad.append((vp - vm) / (2 * h))
    w = np.sqrt(5.0)
    vp = float(periodic_orbit(model(omega=w + h)).V)
    vm = float(periodic_orbit(model(omega=w - h)).V)
    grad.append((vp - vm) / (2 * h))
    return np.array(grad)


def main() -> None:
    m = model()
    t_solve, orbit = best(lambda: periodic_orbit(m))
    t_adj, sens = best(lambda: orbit_sensitivity(m, orbit))
    t_fd, fd = best(fd_gradient, repeat=2)
    adj = np.concatenate([sens.dV["by_cos"], sens.dV["by_sin"], [sens.dV["omega"]]])
    err = np.max(np.abs(adj - fd)) / np.max(np.abs(fd))
    print(f"one point, {2 * H + 1} variables, K = {int(orbit.n_harmonics)} harmonics")
    print(f"  one periodic solve         {t_solve * 1e3:8.2f} ms")
    print(
        f"  adjoint gradient (V)       {t_adj * 1e3:8.2f} ms  = {t_adj / t_solve:5.2f} x one solve"
    )
    print(f"  central differences        {t_fd * 1e3:8.2f} ms  = {t_fd / t_solve:5.1f} x one solve")
    print(f"  ratio finite differences / adjoint: {t_fd / t_adj:6.1f} x  (max rel diff {err:.1e})")
    if err > 1e-6:
        raise SystemExit("adjoint and finite differences disagree")
    n = 256
    batch = ChainModel.dimensionless(
        alpha=np.linspace(1.0, 10.0, n), beta=0.0,
        field=FourierField(1.0, np.sqrt(5.0), by_cos=COS, by_sin=SIN),
    )  # fmt: skip
    t_bs, bo = best(lambda: periodic_orbit(batch), repeat=3)
    t_ba, _ = best(lambda: orbit_sensitivity(batch, bo), repeat=3)
    print(f"batch of {n} points: solve {t_bs * 1e3:8.1f} ms, adjoint {t_ba * 1e3:8.1f} ms "
          f"= {t_ba / t_bs:5.2f} x the solve")  # fmt: skip


if __name__ == "__main__":
    main()
