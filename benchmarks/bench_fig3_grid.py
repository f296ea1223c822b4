"""Exact Fig. 3 grid: V(omega_v) on 200 x 200 (alpha, beta) points at eps = 0.4.

magswim: the whole grid in one batched call (points outside eq. (5) are flagged, not solved).
Naive: solve_ivp from rest until X settles to 1e-10 on a random sample of the stable points,
extrapolated to the grid's stable points. Accuracy of both on the sample against an
independent tight reference.

Run: ``.venv/bin/python benchmarks/bench_fig3_grid.py [--profile]``; ``--profile`` also prints
the top entries of a cProfile of the grid solve (a second, profiled solve). Prints ``nproc``, the
load average and the CPU time of the solve next to its wall time (the machine may be shared).
"""

from __future__ import annotations

import cProfile
import os
import pstats
import sys
import time

import numpy as np
from _baseline import naive_X, reference_X

from magswim import theory
from magswim.model.chain import ChainModel
from magswim.paper.figures.fig3 import ALPHA_RANGE, BETA_RANGE
from magswim.solvers.periodic import periodic_orbit

N = 200
N_SAMPLE = 6


def main() -> None:
    print(f"nproc {os.cpu_count()}, load average {os.getloadavg()[0]:.2f} (1 min)")
    A, B = np.meshgrid(np.linspace(*ALPHA_RANGE, N), np.linspace(*BETA_RANGE, N))
    W = theory.omega_v(alpha=A, beta=B, where_unstable=1.0)
    model = ChainModel.dimensionless(alpha=A, beta=B, eps=0.4, omega=W)
    t, c = time.perf_counter(), time.process_time()
    orb = periodic_orbit(model)
    t_grid, c_grid = time.perf_counter() - t, time.process_time() - c
    stable = theory.is_stable(alpha=A, beta=B)
    ok = orb.success
    rng = np.random.default_rng(1)
    idx = rng.choice(np.flatnonzero(ok), N_SAMPLE, replace=False)
    tn, en, ep = [], [], []
    for i in idx:
        a, b, w = A.flat[i], B.flat[i], W.flat[i]
        ref = reference_X(a, b, 0.4, w)
        x, dt, _ = naive_X(a, b, 0.4, w)
        tn.append(dt)
        en.append(abs(x - ref) / abs(ref))
        ep.append(abs(orb.X.flat[i] - ref) / abs(ref))
    naive_total = np.mean(tn) * int(stable.sum())
    print(f"exact Fig. 3 grid {N} x {N} = {N * N} points ({int(stable.sum())} stable by eq. 5)")
    print(f"  magswim: {t_grid:.2f} s wall, {c_grid:.2f} s CPU  ({orb.summary()})")
    ks, counts = np.unique(orb.n_harmonics[ok], return_counts=True)
    print(f"  harmonics used (K: points): {dict(zip(ks.tolist(), counts.tolist(), strict=True))}")
    print(f"  naive: {np.mean(tn):.3f} s/point on {N_SAMPLE} sampled points -> "
          f"{naive_total:.0f} s for the stable points")  # fmt: skip
    print(f"  ratio naive/magswim: {naive_total / t_grid:.0f}")
    print(f"  max relative error on the sample: naive {max(en):.1e}, magswim {max(ep):.1e}")
    print(f"load average at the end {os.getloadavg()[0]:.2f}")
    if "--profile" in sys.argv[1:]:
        prof = cProfile.Profile()
        prof.enable()
        periodic_orbit(model)
        prof.disable()
        pstats.Stats(prof).sort_stats("tottime").print_stats(12)


if __name__ == "__main__":
    main()
