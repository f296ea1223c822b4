"""Running chunks: every chunk recorded once with the values of the worker task, whatever the
executor, and at most ``2 slots + 2`` chunks in flight."""

from __future__ import annotations

import concurrent.futures as cf
import threading

import numpy as np

from magswim.sweeps import tasks
from magswim.sweeps.grid import Grid
from magswim.sweeps.interrupt import Signals
from magswim.sweeps.runner import Runner

GRID = Grid.build("dimensionless", dict(alpha=[1.0, 5.0, 20.0], beta=[0.0, 0.3], eps=0.4,
                                        drag_ratio=2.0, omega=[0.5, 2.0]), 2)  # fmt: skip


class CountingPool(cf.ThreadPoolExecutor):
    """A thread pool that records the most futures submitted and not yet finished."""

    def __init__(self, n: int) -> None:
        super().__init__(n)
        self.open, self.most, self.lock = 0, 0, threading.Lock()

    def submit(self, fn, *args, **kwargs):  # noqa: ANN001, ANN002, ANN003, ANN201
        with self.lock:
            self.open += 1
            self.most = max(self.most, self.open)
        fut = super().submit(fn, *args, **kwargs)
        fut.add_done_callback(lambda _: self._done())
        return fut

    def _done(self) -> None:
        with self.lock:
            self.open -= 1


def test_every_chunk_once_with_the_task_s_values_and_a_bounded_window():
    got: dict[int, dict] = {}
    with CountingPool(1) as pool:
        runner = Runner(pool, None, None, 1, 1, 60.0)
        runner.run(GRID, np.arange(GRID.n_chunks), {}, lambda k, v: got.setdefault(k, v),
                   Signals())  # fmt: skip
        runner.close()
        assert pool.most <= 2 * 1 + 2
    assert sorted(got) == list(range(GRID.n_chunks)) == list(range(6))
    for k, values in got.items():
        np.testing.assert_array_equal(values["X"], tasks.solve_chunk(GRID, k, {})["X"])


def test_in_this_process_without_a_pool():
    order: list[int] = []
    runner = Runner(None, None, None, 1, 2, 60.0)
    runner.run(GRID, np.array([4, 1]), {}, lambda k, v: order.append(k), Signals())
    assert order == [4, 1] and runner.pool is None  # in the order asked, no process started
