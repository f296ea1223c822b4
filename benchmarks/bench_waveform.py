"""Cost of a waveform optimisation with adjoint gradients against the same with finite
differences.

Run: ``.venv/bin/python benchmarks/bench_waveform.py``. Case I (``alpha = 5, beta = 0``),
``eps_max = 0.4``, peak limit, ``H = 5`` (10 variables). Both runs use the same starts and SLSQP;
the baseline replaces the adjoint gradient of each evaluation by central differences of the
periodic solver (two solves per variable), as an optimiser without the adjoint would. Both must
reach the same optimum (gain to 1e-6).
"""

from __future__ import annotations

import time

import numpy as np

from magswim.design import waveform as wf


def fd_jac(self, x):  # noqa: ANN001, ANN201
    h = 1e-6
    g = np.zeros_like(x)
    for i in range(x.size):
        xp, xm = x.copy(), x.copy()
        xp[i] += h
        xm[i] -= h
        g[i] = (self.fun(xp) - self.fun(xm)) / (2 * h)
    return g


def run() -> tuple[float, object, int]:
    t = time.perf_counter()
    opt = wf.optimal_waveform(alpha=5.0, beta=0.0, eps_max=0.4, harmonics=5)
    return time.perf_counter() - t, opt, opt.evaluations


def main() -> None:
    t_adj, adj, n_adj = run()
    original = wf.WaveformProblem.jac
    wf.WaveformProblem.jac = fd_jac
    try:
        t_fd, fd, n_fd = run()
    finally:
        wf.WaveformProblem.jac = original
    print("case I, eps_max = 0.4, peak limit, H = 5 (10 variables)")
    print(
        f"  adjoint gradients      {t_adj:7.2f} s  {n_adj:5d} periodic solves  gain {adj.gain:.6f}"
    )
    print(f"  finite differences     {t_fd:7.2f} s  {n_fd:5d} periodic solves  gain {fd.gain:.6f}")
    print(f"  ratio finite differences / adjoint: {t_fd / t_adj:5.1f} x")
    if abs(adj.gain - fd.gain) > 1e-6 * adj.gain:
        raise SystemExit("the two optimisations disagree")


if __name__ == "__main__":
    main()
