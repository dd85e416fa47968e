"""Interrupts held back while something the user asked for is written.

Ctrl-C (SIGINT) and SIGTERM normally raise wherever the main thread happens to be. A
result or a sweep's table being written when one arrives would be left unwritten: the
atomic write removes its temporary and re-raises, and the old file (or none) stays. Inside
:func:`interrupts_held` the two signals are recorded instead and delivered, to the handlers
that were in place, when the block ends: the file is complete, then the interrupt ends the
program as it would have.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager

_HELD = (signal.SIGINT, signal.SIGTERM)


@contextmanager
def interrupts_held() -> Iterator[None]:
    """SIGINT and SIGTERM wait for the block to end (in the main thread; elsewhere, where
    Python delivers no signals, this does nothing)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pending: list[int] = []
    previous = {signum: signal.getsignal(signum) for signum in _HELD}

    def hold(signum: int, frame) -> None:
        pending.append(signum)

    for signum in _HELD:
        signal.signal(signum, hold)
    try:
        yield
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
        for signum in dict.fromkeys(pending):  # each signal once, in the order they came
            signal.raise_signal(signum)
