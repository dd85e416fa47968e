"""One BLAS thread while a run integrates.

A run's dense algebra is small: products and LU factorisations of (N + 3)-square matrices, N the
spectral degree (at most 256), or banded ones of a few hundred cells. A multithreaded BLAS
(OpenBLAS, the numpy and scipy wheels' own) splits such products over every core once they pass
its size threshold (N >= 24 here), and its threads then spend longer waking and waiting than
computing, the more so when the cores are shared: on 2 busy cores a degree-192 run near
touching took 116 s of CPU time on OpenBLAS's default threads and 4.5 s on one. Runs are
parallel by process (sweeps, fits, figures), never by thread.

threadpoolctl sets the limit inside a process that has already loaded its BLAS; without it the
command line sets the BLAS libraries' environment variables before numpy loads
(:func:`bendoframe.cli.blas_environment`), and a Python session can do the same.
"""

from __future__ import annotations

import contextlib
import functools
from collections.abc import Iterator


@functools.cache
def _controller():
    """threadpoolctl's view of the loaded BLAS libraries (built once: it scans them), or None."""
    try:
        from threadpoolctl import ThreadpoolController
    except ImportError:
        return None
    return ThreadpoolController()


@contextlib.contextmanager
def one_blas_thread() -> Iterator[None]:
    """Limit the BLAS libraries to one thread inside the block (unchanged without threadpoolctl)."""
    controller = _controller()
    if controller is None:
        yield
        return
    with controller.limit(limits=1, user_api="blas"):
        yield
