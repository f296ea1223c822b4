"""One parameter point: ``magswim.periodic_gait`` per call (warm) against baselines, same run.

Run: ``.venv/bin/python benchmarks/bench_one_point.py``. For each point it prints the best
per-call wall time of ``periodic_gait(model)`` (the default: half-wave symmetric grid, Hill
multipliers, a one-point solve starting at 16 harmonics) and of two baselines:

* ``whole-period + Magnus``: the same call with ``symmetry=False, floquet="magnus"`` (the
  previous algorithm's discretisation: all harmonics over the whole period, the Floquet
  multipliers by a separate Magnus integration; it shares the newer analytic Jacobian);
* ``solve_ivp, one period``: a plain ``scipy.integrate.solve_ivp`` (DOP853, rtol 1e-10) of one
  period from the orbit's own state: what a single period of any time-marcher costs at least
  (the naive marcher needs 9-55 of them, ``docs/performance.md``).

* ``closed-form path``: the same call with the small-batch evaluation switched off
  (``two_link_geometry.COMPLEX_STEP_MAX_NODES = 0``: ``dS/dphi`` in closed form and (P, 1)
  broadcast constants, the path of large batches); the scalar Newton bookkeeping and the
  closed-form straight state of one point stay on.

The ratios are baseline time / magswim time. Also printed: the CPU time per call (less
sensitive to other jobs on a shared machine), ``nproc`` and the load average.

``--baseline-src DIR`` also times the first point with another version of the package (``DIR``
holds its ``src``, e.g. ``git archive REV src | tar -x -C DIR``) in alternating subprocesses,
and prints the ratio (issue 14 goal 2: under 1 ms warm).
"""

from __future__ import annotations

import os
import subprocess
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

from magswim import ChainModel, periodic_gait
from magswim.model import two_link_geometry as shape_dynamics

POINTS = [(5.0, 0.0, 0.4, np.sqrt(5.0)), (-2.7, 0.45, 0.4, 1.82), (1.0, 0.0, 0.4, 0.1)]
CALLS, REPEAT = 50, 7


def best(fn, calls: int = CALLS, repeat: int = REPEAT) -> tuple[float, float]:
    """Best per-call wall and CPU time [s] over ``repeat`` runs of ``calls`` calls."""
    wall = cpu = np.inf
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        for _ in range(calls):
            fn()
        wall = min(wall, (time.perf_counter() - t) / calls)
        cpu = min(cpu, (time.process_time() - c) / calls)
    return wall, cpu


def main() -> None:
    print(f"nproc {os.cpu_count()}, load average {os.getloadavg()[0]:.2f} (1 min)")
    hdr = (f"{'alpha, beta, eps, omega':>26} {'magswim ms':>11} {'(cpu)':>6} "
           f"{'closed-form ms':>15} {'ratio':>6} "
           f"{'whole+Magnus ms':>16} {'ratio':>6} {'solve_ivp 1 T ms':>17} "
           f"{'ratio':>6}")  # fmt: skip
    print(hdr)
    for alpha, beta, eps, omega in POINTS:
        model = ChainModel.dimensionless(alpha=alpha, beta=beta, eps=eps, omega=omega)
        gait = periodic_gait(model)
        for _ in range(10):  # warm
            periodic_gait(model)
        t_new, c_new = best(lambda m=model: periodic_gait(m))
        t_old, _ = best(lambda m=model: periodic_gait(m, symmetry=False, floquet="magnus"))
        small = shape_dynamics.COMPLEX_STEP_MAX_NODES
        shape_dynamics.COMPLEX_STEP_MAX_NODES = 0
        try:
            t_cf, _ = best(lambda m=model: periodic_gait(m))
        finally:
            shape_dynamics.COMPLEX_STEP_MAX_NODES = small
        q0 = np.array([0.0, 0.0, *gait.extra["orbit"].shape_at(0.0)])
        period = 2 * np.pi / omega

        def one_period(m=model, q=q0, T=period):  # noqa: ANN202
            return solve_ivp(m.ode, (0.0, T), q, method="DOP853", rtol=1e-10, atol=1e-12)

        t_ivp, _ = best(one_period, calls=5, repeat=3)
        label = f"{alpha:g}, {beta:g}, {eps:g}, {omega:.4g}"
        print(f"{label:>26} {1e3 * t_new:11.3f} {1e3 * c_new:6.3f} {1e3 * t_cf:15.3f} "
              f"{t_cf / t_new:6.2f} {1e3 * t_old:16.3f} "
              f"{t_old / t_new:6.1f} {1e3 * t_ivp:17.2f} {t_ivp / t_new:6.1f}"
              f"   (K = {gait.extra['n_harmonics']})")  # fmt: skip
    print(f"load average at the end {os.getloadavg()[0]:.2f}")


#: One subprocess: best per-call wall and CPU time [ms] of the first point, warm.
_CHILD = """
import time, numpy as np
from magswim import ChainModel, periodic_gait
m = ChainModel.dimensionless(alpha=5.0, beta=0.0, eps=0.4, omega=np.sqrt(5.0))
for _ in range(50):
    periodic_gait(m)
w = c = 1e9
for _ in range(40):
    t, p = time.perf_counter(), time.process_time()
    for _ in range(20):
        periodic_gait(m)
    w = min(w, (time.perf_counter() - t) / 20)
    c = min(c, (time.process_time() - p) / 20)
print(1e3 * w, 1e3 * c)
"""


def against(baseline_src: str, rounds: int = 3) -> None:
    """The first point with this tree and with ``baseline_src/src``, alternating subprocesses."""
    here = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "src")
    best_t: dict[str, tuple[float, float]] = {}
    for _ in range(rounds):
        for name, src in (("baseline", os.path.join(baseline_src, "src")), ("this tree", here)):
            env = {**os.environ, "PYTHONPATH": src}
            out = subprocess.run(
                [sys.executable, "-c", _CHILD], env=env, capture_output=True, text=True, check=True
            )
            w, c = (float(x) for x in out.stdout.split())
            old = best_t.get(name, (np.inf, np.inf))
            best_t[name] = (min(old[0], w), min(old[1], c))
    (wb, cb), (wn, cn) = best_t["baseline"], best_t["this tree"]
    print(f"first point, alternating subprocesses ({rounds} rounds, best of 40 x 20 calls):")
    print(f"  baseline {wb:.3f} ms wall ({cb:.3f} CPU), this tree {wn:.3f} ms wall ({cn:.3f} CPU)"
          f": ratio {wb / wn:.2f} (CPU {cb / cn:.2f}); goal < 1 ms: "
          f"{'met' if wn < 1.0 else 'not met'}")  # fmt: skip
    print(f"load average at the end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
    if "--baseline-src" in sys.argv:
        against(sys.argv[sys.argv.index("--baseline-src") + 1])
