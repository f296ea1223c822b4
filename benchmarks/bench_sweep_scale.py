"""A sweep at scale on a local Dask cluster: driver memory, store I/O against compute, and the
throughput from 1 to 2 workers.

1. ``--points`` points (default 1e6: alpha 100 values x omega log-spaced in [0.01, 100]; beta 0,
   eps 0.4) with the exact periodic solver on a ``distributed.LocalCluster`` of 2 worker
   processes (1 thread each), written to a Zarr store: the driver's peak resident memory
   (``ru_maxrss`` of this process, which also runs the Dask scheduler), the seconds the driver
   spends writing chunks (``Store.write``: values, then checksum) against the seconds the
   workers spend computing them (timed inside each task), and the store's size on disk.
2. ``--scaling-points`` points (default 1e5) on 1 worker, then on 2: the ratio of throughputs
   (the baseline, 1 worker, measured in the same run).

With ``--write-on-workers`` the workers write their chunks (``write_on_workers=True``) and the
driver's time per chunk is that of recording the checksum (``Store.commit``).

The per-core rate of run 2's single worker is what ``docs/sweeps.md`` scales to a cluster.
Run: ``.venv/bin/python benchmarks/bench_sweep_scale.py [--points N] [--scaling-points M]``.
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np

from magswim.sweeps import run as run_mod
from magswim.sweeps import store as store_mod
from magswim.sweeps import sweep
from magswim.sweeps import tasks as ex

_solve = ex.solve_chunk


def timed_solve_chunk(grid, k, options):  # noqa: ANN001, ANN201
    """``solve_chunk`` that also returns the seconds it took (``_seconds``, ignored by the
    store)."""
    t = time.perf_counter()
    values = _solve(grid, k, options)
    values["_seconds"] = np.array([time.perf_counter() - t])
    return values


def timed_solve_and_write(grid, k, options, path):  # noqa: ANN001, ANN201
    t = time.perf_counter()
    summary = _solve_write(grid, k, options, path)
    summary["_seconds"] = time.perf_counter() - t
    return summary


_solve_write = ex.solve_and_write_chunk


class WriteTimer:
    def __init__(self, on_workers: bool = False) -> None:
        self.on_workers = on_workers
        self.seconds = 0.0
        self.compute = 0.0
        self.chunks = 0
        self._write = store_mod.Store.write
        self._commit = store_mod.Store.commit

    def __enter__(self) -> WriteTimer:
        timer = self

        def write(self, k, values):  # noqa: ANN001, ANN202
            timer.compute += float(values["_seconds"][0])
            t = time.perf_counter()
            timer._write(self, k, values)  # values, then its checksum (timer._commit)
            timer.seconds += time.perf_counter() - t
            timer.chunks += 1

        def commit(self, k, value):  # noqa: ANN001, ANN202 - only a chunk a worker wrote
            t = time.perf_counter()
            timer._commit(self, k, value)
            timer.seconds += time.perf_counter() - t
            timer.chunks += 1

        def add_summary(tally, summary):  # noqa: ANN001, ANN202
            timer.compute += float(summary.get("_seconds", 0.0))  # 0: a chunk of this process
            timer._add_summary(tally, summary)

        self._add_summary = run_mod.Tally.add_summary
        run_mod.Tally.add_summary = add_summary
        store_mod.Store.write = write
        ex.solve_chunk = timed_solve_chunk
        ex.solve_and_write_chunk = timed_solve_and_write
        if self.on_workers:  # the driver only records checksums
            store_mod.Store.commit = commit
        return self

    def __exit__(self, *exc: object) -> None:
        store_mod.Store.write = self._write
        store_mod.Store.commit = self._commit
        run_mod.Tally.add_summary = self._add_summary
        ex.solve_chunk = _solve
        ex.solve_and_write_chunk = _solve_write


def axes(points: int) -> tuple[np.ndarray, np.ndarray]:
    n_alpha = 100 if points >= 1000 else 1
    return np.linspace(1.0, 20.0, n_alpha), np.geomspace(0.01, 100.0, points // n_alpha)


def run(
    points: int, workers: int, out: Path, chunk_size: int, on_workers: bool = False
) -> tuple[float, WriteTimer]:
    import distributed

    alpha, omega = axes(points)
    with (
        distributed.LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
        WriteTimer(on_workers) as timer,
    ):
        client.run(lambda: __import__("magswim.sweeps.run"))  # imports outside the timing
        t = time.perf_counter()
        ds = sweep(alpha=alpha, beta=0.0, eps=0.4, omega=omega, out=out, client=client,
                   chunk_size=chunk_size, progress=False, max_points=10**9,
                   write_on_workers=on_workers)  # fmt: skip
        wall = time.perf_counter() - t
        assert int(ds.attrs["points_computed"]) == alpha.size * omega.size
    return wall, timer


def du(path: Path) -> int:
    return sum(f.stat().st_size for f in path.rglob("*") if f.is_file())


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--points", type=int, default=1_000_000)
    p.add_argument("--scaling-points", type=int, default=100_000)
    p.add_argument("--chunk-size", type=int, default=1000)
    p.add_argument("--write-on-workers", action="store_true")
    a = p.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="bench_sweep_"))
    try:
        load = os.getloadavg()
        rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        print(f"load average before: {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} on "
              f"{os.cpu_count()} CPUs")  # fmt: skip
        # 2. scaling first (short), 1 worker then 2
        rates = {}
        for w in (1, 2):
            wall, _ = run(a.scaling_points, w, tmp / f"scale{w}.zarr", a.chunk_size)
            rates[w] = a.scaling_points / wall
            print(f"{a.scaling_points:,} points on {w} worker(s): {wall:.1f} s, "
                  f"{rates[w]:.0f} points/s")  # fmt: skip
        print(f"throughput 2 workers / 1 worker: {rates[2] / rates[1]:.2f}x (target >= 1.8x)")
        # 1. the big one
        out = tmp / "big.zarr"
        wall, timer = run(a.points, 2, out, a.chunk_size, a.write_on_workers)
        who = "workers write their chunks" if a.write_on_workers else "the driver writes"
        rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        size = du(out)
        print(f"{a.points:,} points on 2 workers ({who}): {wall:.1f} s "
              f"({a.points / wall:.0f} points/s), {timer.chunks} chunks")  # fmt: skip
        print(f"driver peak RSS: {rss:.0f} MB (after imports: {rss0:.0f} MB; target < 500 MB)")
        print(f"driver write time {timer.seconds:.1f} s against worker compute "
              f"{timer.compute:.1f} s: {100 * timer.seconds / timer.compute:.2f} % "
              f"(target < 10 %); {1000 * timer.seconds / timer.chunks:.1f} ms "
              "per chunk")  # fmt: skip
        print(f"store: {size / 1e6:.1f} MB, {size / a.points:.1f} bytes/point")
        per_core = rates[1]
        cores = 100 * 32
        t9 = 1e9 / (per_core * cores)
        print(f"1e9 points on 100 nodes x 32 cores at {per_core:.0f} points/s/core: "
              f"{t9 / 60:.0f} min, store {1e9 * size / a.points / 1e9:.0f} GB")  # fmt: skip
        load = os.getloadavg()
        print(f"load average after: {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
