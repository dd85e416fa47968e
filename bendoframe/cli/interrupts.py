"""Interrupts: SIGTERM is handled as Ctrl-C is, and the exit status says which one came.

Ctrl-C raises :class:`KeyboardInterrupt` in the main thread; :func:`install` makes SIGTERM
raise :class:`Terminated`, a subclass, so that every ``except KeyboardInterrupt`` clean-up
(a sweep stopping its workers and writing its table, a run keeping its path) runs for
both. The shell's convention for the exit status is 128 + the signal number: 130 for
SIGINT, 143 for SIGTERM.
"""

from __future__ import annotations

import signal
import sys


class Terminated(KeyboardInterrupt):
    """SIGTERM arrived (raised where Ctrl-C would be)."""


_received: list[int] = []


def _on_sigterm(signum: int, frame) -> None:
    _received.append(signum)
    # a second SIGTERM during the clean-up would cut it short: the first one is enough
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    raise Terminated()


def install() -> None:
    """Raise :class:`Terminated` on SIGTERM (call from the main thread)."""
    signal.signal(signal.SIGTERM, _on_sigterm)


def exit_status() -> int:
    """128 + the signal that interrupted: 143 after SIGTERM, else 130 (SIGINT).

    An interrupt raised inside ``exec`` of source text (dataclasses and namedtuples make
    their methods so while modules load) leaves CPython noting an unhandled
    KeyboardInterrupt even once it is handled, and under ``python -m`` the interpreter
    then ends the process by SIGINT instead of with this status. Any later ``exec`` of
    source text clears that note, so this makes one.
    """
    exec("None")  # noqa: S102 - a constant: it only clears the note (see above)
    return 128 + (_received[0] if _received else int(signal.SIGINT))


def report(kept: str) -> int:
    """Print one line saying what was interrupted and what was ``kept``; the exit status."""
    what = "terminated (SIGTERM)" if _received else "interrupted"
    print(f"bendoframe: {what}; {kept}", file=sys.stderr)
    return exit_status()
