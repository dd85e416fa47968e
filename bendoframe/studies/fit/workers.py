"""Where a fit's independent pieces run: in this process, or on the sweep's process pool.

The points of the coarse grid, the starts of a multi-start search, the perturbed runs of
a finite-difference Jacobian, the sides of the profiles and the walkers of a posterior
sample are independent model runs. With ``jobs > 1`` they go to a
``ProcessPoolExecutor`` started by :func:`bendoframe.studies.sweep.local.pool_context` (a fork
server with bendoframe and its plugins preloaded), kept for the whole fit so workers start
once. Neither needs an extra. In this process, the independent runs go together as one
batch instead (:meth:`~bendoframe.studies.fit.model_track.ModelTrack.predict_many`).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor
from functools import partial
from typing import Any, Self


def _timed(fn: Callable[[Any], Any], item: Any) -> tuple[Any, float]:
    """``fn(item)`` and the CPU time it took in this (worker) process."""
    c0 = time.process_time()
    out = fn(item)
    return out, time.process_time() - c0


class Workers:
    """``map(fn, items)`` over ``jobs`` processes (``jobs = 1``: in this process).

    Use as a context manager; the pool is started on the first map with more than one item.
    ``worker_cpu_s`` adds up the CPU time the pool's tasks took in their workers (the
    caller's own ``time.process_time()`` does not see it).
    """

    def __init__(self, jobs: int = 1) -> None:
        self.jobs = max(1, int(jobs))
        self._pool: ProcessPoolExecutor | None = None
        self.worker_cpu_s = 0.0

    def map(self, fn: Callable[[Any], Any], items: Iterable[Any]) -> list[Any]:
        items = list(items)
        if self.jobs == 1 or len(items) <= 1:
            return [fn(item) for item in items]
        if self._pool is None:
            from bendoframe.studies.sweep.local import pool_context  # only when parallel

            self._pool = ProcessPoolExecutor(max_workers=self.jobs, mp_context=pool_context())
        out = list(self._pool.map(partial(_timed, fn), items))
        self.worker_cpu_s += sum(cpu for _, cpu in out)
        return [result for result, _ in out]

    def map_batches(self, fn: Callable[[list[Any]], list[Any]], items: Iterable[Any]) -> list[Any]:
        """``fn`` over consecutive shares of ``items``, one share per worker (all of them in
        this process when ``jobs = 1``), each share one call: ``fn`` takes a list and gives
        one output per item (a batch of runs); the outputs in the items' order."""
        items = list(items)
        n = min(self.jobs, len(items))
        shares = [items[k * len(items) // n : (k + 1) * len(items) // n] for k in range(n)]
        return [out for share in self.map(fn, shares) for out in share]

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True)
            self._pool = None

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
