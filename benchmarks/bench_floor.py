"""How far one batched two-link solve is from what the hardware allows (issue 27, item 5).

Solves the exact Fig. 3 grid (``N x N`` points of ``alpha, beta`` at ``omega_v``, eps 0.4) with
``periodic_orbit`` and counts, per solved point, the floating-point work of its three parts:

* the LU factorisations and solves of the Newton matrices (``numpy.linalg.solve``, LAPACK
  ``gesv``: ``2/3 N^3 + 2 N^2`` flops for an ``N x N`` matrix and one right-hand side), every call
  recorded with its shape while the grid is solved;
* Hill's eigenvalues (``numpy.linalg.eigvals``, LAPACK ``geev`` without eigenvectors: about
  ``10 N^3`` flops, Golub & Van Loan, *Matrix Computations*, table 7.7.1), recorded the same way;
* the node evaluations of the two-link dynamics with their Jacobian (``rates``): the elementwise
  operations of one call are counted by running it on an ``ndarray`` subclass whose
  ``__array_ufunc__`` tallies every ufunc's output elements (a sine or cosine counted apart:
  one call, tens of flops inside libm).

Every time is CPU time (``time.process_time``): the machine may be shared, and wall times there
measure the other jobs. The same run measures what this machine achieves: a 1000 x 1000 matrix
product (``2 n^3`` flops) on one BLAS thread (the solver's batches run on one,
``threadpoolctl``), batched ``gesv`` and ``geev`` on stacks of the matrix sizes the grid used,
and an elementwise multiply of the batch's size. It prints the time per point of each part, its
achieved GFLOP/s, and two floors: the same flops at the matrix product's rate, and at the rates
batched LAPACK and NumPy reach at the sizes used.

Run: ``.venv/bin/python benchmarks/bench_floor.py [N]`` (default 100; the issue's grid is 200).
"""

from __future__ import annotations

import collections
import os
import sys
import time

import numpy as np
from threadpoolctl import threadpool_limits

from magswim import theory
from magswim.model.chain import ChainModel
from magswim.model.two_link import TwoLinkShapeDynamics
from magswim.paper.figures.fig3 import ALPHA_RANGE, BETA_RANGE
from magswim.solvers.periodic import periodic_orbit

TRANSCENDENTAL = {"sin", "cos", "tan", "arctan2", "arctan", "exp", "log", "sqrt", "arcsin"}


def grid_model(n: int) -> ChainModel:
    A, B = np.meshgrid(np.linspace(*ALPHA_RANGE, n), np.linspace(*BETA_RANGE, n))
    W = theory.omega_v(alpha=A, beta=B, where_unstable=1.0)
    return ChainModel.dimensionless(alpha=A, beta=B, eps=0.4, omega=W)


class _Calls:
    """Wraps a ``numpy.linalg`` function: records (shape, seconds) of every call."""

    def __init__(self, fn):  # noqa: ANN001
        self.fn, self.calls = fn, []

    def __call__(self, *args, **kw):  # noqa: ANN002, ANN003, ANN204
        t = time.process_time()
        out = self.fn(*args, **kw)
        self.calls.append((np.shape(args[0]), time.process_time() - t))
        return out


class _Counting(np.ndarray):
    """An array whose ufuncs tally their output elements in :data:`_Counting.tally`."""

    tally: collections.Counter = collections.Counter()

    def __array_ufunc__(self, ufunc, method, *inputs, **kwargs):  # noqa: ANN001, ANN003, ANN204
        args = [np.asarray(x) if isinstance(x, _Counting) else x for x in inputs]
        if "out" in kwargs:
            kwargs["out"] = tuple(
                np.asarray(o) if isinstance(o, _Counting) else o for o in kwargs["out"]
            )
        result = getattr(ufunc, method)(*args, **kwargs)
        size = np.size(result[0] if isinstance(result, tuple) else result)
        kind = "transcendental" if ufunc.__name__ in TRANSCENDENTAL else "arithmetic"
        if ufunc.__name__ not in ("negative", "positive", "absolute", "isfinite"):
            _Counting.tally[kind] += size
        if isinstance(result, tuple):
            return tuple(np.asarray(r).view(_Counting) for r in result)
        return np.asarray(result).view(_Counting)


def ops_per_node(dyn: TwoLinkShapeDynamics, m: int = 16) -> collections.Counter:
    """Elementwise operations of one ``rates(jacobian=True)`` call, per node."""
    p = 8
    sub = dyn.subset(np.arange(p))
    s = np.broadcast_to(np.linspace(0, np.pi, m, endpoint=False), (p, m)).copy()
    a = (0.1 * np.ones((p, m, 2))).view(_Counting)
    _Counting.tally = collections.Counter()
    sub.rates(s.view(_Counting), a, jacobian=True, velocities=False)
    return collections.Counter({k: v / (p * m) for k, v in _Counting.tally.items()})


def gflops(flops: float, seconds: float) -> float:
    return flops / seconds / 1e9 if seconds > 0 else float("nan")


def best_of(fn, repeat: int = 5) -> float:  # noqa: ANN001
    times = []
    for _ in range(repeat):
        t = time.process_time()
        fn()
        times.append(time.process_time() - t)
    return min(times)


def main(n: int) -> None:
    print(f"nproc {os.cpu_count()}, load average {os.getloadavg()[0]:.2f} (1 min)")
    model = grid_model(n)
    periodic_orbit(grid_model(8))  # warm caches (operators, grids)
    t, c = time.perf_counter(), time.process_time()
    orb = periodic_orbit(model)
    wall, cpu = time.perf_counter() - t, time.process_time() - c
    solved = int(orb.success.sum())
    print(f"grid {n} x {n}: {wall:.2f} s wall, {cpu:.2f} s CPU; {solved} orbits solved "
          f"({orb.summary()})")  # fmt: skip
    per_point = cpu / solved

    # the same solve, with the LAPACK calls and the node evaluations recorded
    solve, eig = _Calls(np.linalg.solve), _Calls(np.linalg.eigvals)
    rates_fn = TwoLinkShapeDynamics.rates
    nodes = {"count": 0, "seconds": 0.0}

    def rates(self, s, a, **kw):  # noqa: ANN001, ANN003, ANN202
        t0 = time.process_time()
        out = rates_fn(self, s, a, **kw)
        nodes["seconds"] += time.process_time() - t0
        nodes["count"] += int(np.prod(np.shape(a)[:-1]))
        return out

    np.linalg.solve, np.linalg.eigvals, TwoLinkShapeDynamics.rates = solve, eig, rates
    try:
        t = time.process_time()
        periodic_orbit(model)
        cpu_i = time.process_time() - t
    finally:
        np.linalg.solve, np.linalg.eigvals = solve.fn, eig.fn
        TwoLinkShapeDynamics.rates = rates_fn

    def lapack_flops(calls, per_matrix):  # noqa: ANN001, ANN202
        total, sizes = 0.0, collections.Counter()
        for shape, _ in calls:
            batch = int(np.prod(shape[:-2])) if len(shape) > 2 else 1
            total += batch * per_matrix(shape[-1])
            sizes[shape[-1]] += batch
        return total, sizes, sum(dt for _, dt in calls)

    lu_f, lu_sizes, lu_s = lapack_flops(solve.calls, lambda N: 2 / 3 * N**3 + 2 * N**2)
    ev_f, ev_sizes, ev_s = lapack_flops(eig.calls, lambda N: 10.0 * N**3)
    dyn = _two_link(model)
    ops = ops_per_node(dyn)
    node_f = nodes["count"] * (ops["arithmetic"] + ops["transcendental"])
    print(f"instrumented solve {cpu_i:.2f} s CPU; per solved point (CPU times):")
    print(f"  LU: {dict(sorted(lu_sizes.items()))} (matrix size: count), "
          f"{lu_f / solved:.3g} flops, {lu_s / solved * 1e6:.1f} us")  # fmt: skip
    print(f"  Hill eigenvalues: {dict(sorted(ev_sizes.items()))}, {ev_f / solved:.3g} flops, "
          f"{ev_s / solved * 1e6:.1f} us")  # fmt: skip
    print(f"  node evaluations: {nodes['count'] / solved:.0f} nodes x ({ops['arithmetic']:.0f} "
          f"arithmetic + {ops['transcendental']:.0f} sin/cos) = {node_f / solved:.3g} ops, "
          f"{nodes['seconds'] / solved * 1e6:.1f} us")  # fmt: skip
    total_f = lu_f + ev_f + node_f
    print(f"  all: {total_f / solved:.3g} flops in {per_point * 1e6:.1f} us CPU per point "
          f"= {gflops(total_f / solved, per_point):.2f} GFLOP/s")  # fmt: skip

    # what the machine achieves, same run, one BLAS thread
    rng = np.random.default_rng(0)
    with threadpool_limits(1):
        big = rng.standard_normal((1000, 1000))
        t_mm = best_of(lambda: big @ big, 3)
        peak = gflops(2 * 1000**3, t_mm)
        print(f"machine (one BLAS thread): 1000 x 1000 matmul {peak:.1f} GFLOP/s")
        t_gesv, t_geev = {}, {}
        for N in sorted(set(lu_sizes) | set(ev_sizes)):
            P = 1024
            mats = rng.standard_normal((P, N, N)) + N * np.eye(N)
            rhs = rng.standard_normal((P, N, 1))
            t_lu = best_of(lambda m=mats, r=rhs: np.linalg.solve(m, r))
            t_ev = best_of(lambda m=mats: np.linalg.eigvals(m), 3)
            t_gesv[N], t_geev[N] = t_lu / P, t_ev / P
            print(f"  {P} x ({N} x {N}): batched gesv "
                  f"{gflops(P * (2 / 3 * N**3 + 2 * N**2), t_lu):.2f} GFLOP/s "
                  f"({t_lu / P * 1e6:.2f} us each), geev {gflops(P * 10 * N**3, t_ev):.2f} "
                  f"GFLOP/s ({t_ev / P * 1e6:.1f} us each)")  # fmt: skip
        x = rng.standard_normal(1024 * 16)
        out = np.empty_like(x)
        t_el = best_of(lambda: np.multiply(x, x, out=out), 50)
        el_rate = x.size / t_el
        print(f"  elementwise multiply of {x.size} doubles: {el_rate / 1e9:.2f} GFLOP/s")
    floor = total_f / solved / (peak * 1e9)
    print(f"floor at the matmul rate: {floor * 1e6:.2f} us per point; measured "
          f"{per_point * 1e6:.1f} us CPU: {per_point / floor:.0f}x the floor")  # fmt: skip
    small = (
        sum(c * t_gesv[N] for N, c in lu_sizes.items()),
        sum(c * t_geev[N] for N, c in ev_sizes.items()),
        node_f / el_rate,
    )
    lapack_floor = sum(small) / solved
    print(f"floor at the rates batched LAPACK and NumPy reach at these sizes: "
          f"{lapack_floor * 1e6:.1f} us per point (LU {small[0] / solved * 1e6:.1f}, Hill "
          f"{small[1] / solved * 1e6:.1f}, nodes {small[2] / solved * 1e6:.1f}); measured "
          f"{per_point / lapack_floor:.2f}x it")  # fmt: skip


def _two_link(model: ChainModel) -> TwoLinkShapeDynamics:
    from magswim.model.shape_dynamics import shape_dynamics

    return shape_dynamics(model)


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 100)
