"""The command line as fast as the library: ``magswim sweep`` of the 200 x 200 grid (alpha in
[-6, 12], beta in [-1, 1], eps 0.4, omega 1.8) to a NetCDF file, whole run as a subprocess,
against ``periodic_orbit`` on the same points in this process and the naive marcher on a sample.

In the same run, ``--repeat`` times (alternating): the library call (one batched
``periodic_orbit`` of the 40,000 points, wall and CPU time), then ``magswim sweep ... --out
grid.nc`` (process start, imports, store, chunks on the default local workers, the NetCDF file,
wall time and the CPU time of the process and its workers). Then the naive baseline of
``benchmarks/_baseline.py`` (``solve_ivp`` from rest until X settles to 1e-10) on
``--sample`` converged points, extrapolated to the grid's converged points. Prints each pair's
ratio CLI/library (goal: at most 1.2) and naive/CLI (goal: at least 5000), with the load average
(the machine may be shared) and the CPU count.

Run: ``.venv/bin/python benchmarks/bench_sweep_cli.py [--repeat 2] [--sample 4]``.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from _baseline import naive_X

from magswim.model.chain import ChainModel
from magswim.solvers.periodic import periodic_orbit

N = 200
ALPHA, BETA, EPS, OMEGA = (-6.0, 12.0), (-1.0, 1.0), 0.4, 1.8
FLAGS = [f"--alpha={ALPHA[0]}:{ALPHA[1]}:{N}", f"--beta={BETA[0]}:{BETA[1]}:{N}",
         f"--eps={EPS}", f"--omega={OMEGA}", "--no-progress"]  # fmt: skip


def load() -> str:
    return f"load {os.getloadavg()[0]:.2f}"


def library() -> tuple[float, float, object]:
    a, b = np.meshgrid(np.linspace(*ALPHA, N), np.linspace(*BETA, N), indexing="ij")
    model = ChainModel.dimensionless(alpha=a, beta=b, eps=EPS, omega=OMEGA)
    t, c = time.perf_counter(), time.process_time()
    orb = periodic_orbit(model)
    return time.perf_counter() - t, time.process_time() - c, orb


def command_line(extra: list[str], src: str | None = None) -> tuple[float, float, str]:
    """Wall and CPU seconds (the process and its workers) of the whole ``magswim sweep``; with
    ``src``, of the magswim whose sources are there (``PYTHONPATH``)."""
    tmp = Path(tempfile.mkdtemp())
    cmd = [sys.executable, "-m", "magswim.cli.main", "sweep", *FLAGS, "--out", str(tmp / "g.nc")]
    env = None if src is None else dict(os.environ, PYTHONPATH=src)
    try:
        before = os.times()
        t = time.perf_counter()
        proc = subprocess.run(cmd + extra, capture_output=True, text=True, check=True, env=env)
        wall = time.perf_counter() - t
        after = os.times()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    cpu = (after.children_user + after.children_system) - (
        before.children_user + before.children_system
    )
    return wall, cpu, proc.stdout.strip()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=2, help="library/CLI pairs (default 2)")
    ap.add_argument("--sample", type=int, default=4, help="naive points (default 4)")
    ap.add_argument("--cli-flags", default="", help="extra flags for magswim sweep")
    ap.add_argument("--baseline-src", default=None, metavar="DIR",
                    help="also time the CLI of the magswim sources in DIR (e.g. an old commit's "
                    "src/, from git archive): the before of a change")  # fmt: skip
    args = ap.parse_args()
    print(f"nproc {os.cpu_count()}, {load()} (1 min) at the start")
    ratios, cli_walls, orb = [], [], None
    for i in range(args.repeat):
        t_lib, c_lib, orb = library()
        t_cli, c_cli, out = command_line(args.cli_flags.split())
        ratios.append(t_cli / t_lib)
        cli_walls.append(t_cli)
        print(f"pair {i + 1}: library {t_lib:.2f} s wall ({c_lib:.2f} s CPU); magswim sweep "
              f"{t_cli:.2f} s wall ({c_cli:.2f} s CPU, process and workers): ratio "
              f"{t_cli / t_lib:.2f}  [{load()}]")  # fmt: skip
        if args.baseline_src:
            t_old, c_old, _ = command_line(args.cli_flags.split(), args.baseline_src)
            print(f"  baseline CLI ({args.baseline_src}): {t_old:.2f} s wall ({c_old:.2f} s "
                  f"CPU): ratio to the library {t_old / t_lib:.2f}  [{load()}]")  # fmt: skip
    print(f"  last CLI summary: {out}")
    ok = np.flatnonzero(orb.success.ravel())
    rng = np.random.default_rng(1)
    a, b = np.meshgrid(np.linspace(*ALPHA, N), np.linspace(*BETA, N), indexing="ij")
    times = []
    for i in rng.choice(ok, args.sample, replace=False):
        x, dt, _ = naive_X(a.flat[i], b.flat[i], EPS, OMEGA)
        rel = abs(x - orb.X.flat[i]) / abs(orb.X.flat[i])
        times.append(dt)
        print(f"  naive point alpha {a.flat[i]:.3f} beta {b.flat[i]:.3f}: {dt:.3f} s "
              f"(X agrees with the library to {rel:.1e})  [{load()}]")  # fmt: skip
    naive_total = float(np.mean(times)) * ok.size
    best = min(cli_walls)
    print(f"naive: {np.mean(times):.3f} s/point x {ok.size} converged points = "
          f"{naive_total:.0f} s")  # fmt: skip
    print(f"ratio CLI/library: median {statistics.median(ratios):.2f} (pairs: "
          f"{', '.join(f'{r:.2f}' for r in ratios)}; goal <= 1.2)")  # fmt: skip
    print(f"ratio naive/CLI: {naive_total / best:.0f} (fastest CLI run {best:.2f} s; "
          f"goal >= 5000)")  # fmt: skip
    print(f"{load()} at the end")


if __name__ == "__main__":
    main()
