"""Running the chunks of a sweep: in this process, on local processes or on a Dask cluster, at
most a few in flight (so the memory of the sweep process does not grow with the grid), each
recorded as it arrives; a chunk whose Dask future fails is submitted again."""

from __future__ import annotations

import concurrent.futures as cf
import math
import time
from collections.abc import Callable, Iterator, Mapping

import numpy as np

from magswim.errors import ParameterError
from magswim.sweeps import executors as ex
from magswim.sweeps import tasks
from magswim.sweeps.grid import Grid
from magswim.sweeps.interrupt import Signals, Stop

#: The most points whose results may be in flight back to the sweep process at once (about
#: 70 MB), unless the workers write their chunks themselves (``write_on_workers``).
MAX_INFLIGHT_POINTS = 1_000_000

#: Times a chunk whose Dask future failed is submitted again before the sweep stops.
CHUNK_RETRIES = 2

Record = Callable[[int, Mapping], None]


class Runner:
    """Runs chunks in this process, on local processes or on a Dask cluster; connects when made
    (before anything is written). ``slots``: chunks the executor runs at once."""

    def __init__(self, executor, scheduler, client, workers: int, slots: int,
                 cluster_timeout: float) -> None:  # noqa: ANN001  # fmt: skip
        self.pool: cf.Executor | None = executor
        self.own_pool = False
        self.client = None
        self.own_client = False
        self.watch: ex.ClusterWatch | None = None
        self.slots = slots
        if scheduler is not None:
            self.client = ex.connect(scheduler)
            self.own_client = True
        elif client is not None:
            import distributed

            if not isinstance(client, distributed.Client):
                raise ParameterError("client", client, "a distributed.Client")
            self.client = client
        if self.client is not None:
            self.watch = ex.ClusterWatch(self.client, cluster_timeout)
            self.pool = self.client.get_executor(pure=False)
            self.slots = max(1, sum(self.client.nthreads().values()))
        self.workers = workers  # local processes, started when there is work (run)
        self.inflight: dict[cf.Future, int] = {}
        self.retries: dict[int, int] = {}
        self.grid: Grid | None = None
        self.options: Mapping[str, object] = {}
        self.path: str | None = None

    def run(self, grid: Grid, todo: np.ndarray, options, record: Record, sig: Signals,
            path: str | None = None) -> None:  # noqa: ANN001  # fmt: skip
        """Solve the chunks ``todo`` and ``record`` each as it arrives; with ``path``, the
        workers write them into that store (and return a summary)."""
        if todo.size == 0:
            return
        self.grid, self.options, self.path = grid, options, path
        if self.pool is None and self.workers > 1 and todo.size > 1:
            self.pool = ex.start_pool(self.workers)
            self.own_pool = True
            self.slots = self.workers
        if self.pool is None:
            for k in todo:
                record(int(k), tasks.solve_chunk(grid, int(k), options))
            return
        chunks = iter(int(k) for k in todo)
        # results that come back to this process are bounded in points (memory); a summary of
        # a chunk written by its worker is a few numbers
        cap = None if path else max(2, MAX_INFLIGHT_POINTS // math.prod(grid.chunks_shape))
        while self._submit(chunks, cap) or self.inflight:
            done, _ = cf.wait(list(self.inflight), timeout=0.25, return_when=cf.FIRST_COMPLETED)
            for fut in done:
                k = self.inflight.pop(fut)
                values = self._result(fut, k, sig)
                if values is not None:
                    record(k, values)
            if self.watch is not None:
                self.watch.check()

    def _submit_one(self, k: int) -> None:
        if self.path is None:
            fut = self.pool.submit(tasks.solve_chunk, self.grid, k, self.options)
        else:
            fut = self.pool.submit(
                tasks.solve_and_write_chunk, self.grid, k, self.options, self.path
            )
        self.inflight[fut] = k

    def _submit(self, chunks: Iterator[int], cap: int | None) -> bool:
        """Fill the window of chunks in flight; whether chunks are left to submit."""
        threads = max(self.slots, self.watch.threads if self.watch is not None else 0)
        window = 2 * threads + 2 if cap is None else min(2 * threads + 2, cap)
        while len(self.inflight) < window:
            k = next(chunks, None)
            if k is None:
                return False
            self._submit_one(k)
        return True

    def _result(self, fut: cf.Future, k: int, sig: Signals) -> Mapping | None:
        """The values of a finished chunk, or ``None`` when it was submitted again."""
        try:
            return fut.result()
        except cf.process.BrokenProcessPool:
            time.sleep(0.5)  # a signal to the process group reaches the workers first
            if sig.signum is not None:
                raise Stop from None
            raise
        except cf.CancelledError:
            if self.client is None:
                raise
            raise ex.ClusterLostError(
                "the Dask cluster stopped answering: its scheduler is gone (it "
                "cancelled the chunks in flight)"
            ) from None
        except Exception as exc:
            if self.client is None:
                raise
            # a worker killed while its result is fetched can fail the future with an error of
            # distributed's own (seen: a ValueError from a truncated reply): the chunk is
            # submitted again (its points are pure functions of the grid), and the cluster
            # watch reports a cluster that has no worker left
            tries = self.retries.get(k, 0)
            if tries >= CHUNK_RETRIES:
                raise ex.ClusterLostError(
                    f"a chunk failed on the Dask cluster {tries + 1} times "
                    f"({type(exc).__name__}: {exc})"
                ) from None
            self.retries[k] = tries + 1
            self._submit_one(k)
            return None

    def abort(self) -> None:
        """Stop at once: pending chunks cancelled, local workers killed, own client closed."""
        for fut in self.inflight:
            fut.cancel()
        self.inflight.clear()
        if self.own_pool and self.pool is not None:
            ex.stop_pool(self.pool, kill=True)
        if self.client is not None and self.own_client:
            ex.close_client(self.client)

    def close(self) -> None:
        if self.own_pool and self.pool is not None:
            ex.stop_pool(self.pool, kill=False)
        if self.client is not None and self.own_client:
            ex.close_client(self.client)
