"""Worker pools kept from one sweep to the next, for a study made of several sweeps.

A sweep's local pool lives for that sweep. A figure runs several in turn (fig. 4: its map,
then eleven levels of bisection, each needing the last one's results), and a fresh pool for
each pays again for its workers' start and for the maps of every degree their runs climb to,
which each worker builds once (0.27 s to degree 192; docs/performance.md measures what fig. 4
saves). Inside :func:`workers_kept` a sweep's pool is kept when the sweep
ends and the next sweep with the same number of workers takes it; the pools are shut down
when the block ends. A pool that a worker died in, or that an interrupt stopped, is
forgotten (:func:`forget`), so the next sweep starts a fresh one.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager

_kept: dict[int, ProcessPoolExecutor] | None = None  # None: no block is open


@contextmanager
def workers_kept() -> Iterator[None]:
    """Keep the sweeps' local pools for the block's length (a nested block is the outer one's)."""
    global _kept
    if _kept is not None:
        yield
        return
    _kept = {}
    try:
        yield
    finally:
        pools, _kept = _kept, None
        for pool in pools.values():
            pool.shutdown(wait=True)


def kept_pool(jobs: int, make: Callable[[], ProcessPoolExecutor]) -> ProcessPoolExecutor | None:
    """The pool of ``jobs`` workers kept in the open block (made by ``make`` the first time);
    ``None`` outside a block, where a sweep makes and ends its own."""
    if _kept is None:
        return None
    if jobs not in _kept:
        _kept[jobs] = make()
    return _kept[jobs]


def forget(pool: ProcessPoolExecutor) -> None:
    """No longer keep ``pool`` (broken or stopped): the caller ends it."""
    if _kept is not None:
        for jobs in [j for j, kept in _kept.items() if kept is pool]:
            del _kept[jobs]
