"""Progress of a posterior chain on standard error: steps done and the time left (a chain
that runs until it is long enough: the steps done and the time so far).

A tqdm bar (the ``plots`` or ``sweep`` extra) on a terminal; otherwise, or without tqdm, a
plain line every :data:`EVERY_S` seconds, which a log keeps readable. Drawn by default
only when standard error is a terminal (``bendoframe fit --progress`` asks for the lines
in a log too, ``--no-progress`` for nothing); standard output, where ``--json`` goes,
never sees it.
"""

from __future__ import annotations

import sys
import time
from typing import IO

from bendoframe.cli.progress import bar_size

#: Seconds between plain progress lines.
EVERY_S = 10.0


class ChainProgress:
    """Call with the steps done after each step of the chain; :meth:`close` at the end.

    ``until``: the chain stops once it is long enough, so ``total`` is only its most (the
    bar counts steps without a time left)."""

    def __init__(self, total: int, desc: str, show: bool | None = None, stream: IO[str] | None = None,
                 until: bool = False) -> None:
        self.total, self.desc, self.until = total, desc, until
        self.stream = stream or sys.stderr
        terminal = self.stream.isatty()
        self.show = terminal if show is None else show
        self.bar = None
        self.start = self.last = time.perf_counter()
        if not (self.show and terminal):
            return
        try:
            from tqdm import tqdm
        except ImportError:  # plain lines
            return
        ncols, nrows = bar_size(self.stream)
        self.bar = tqdm(total=None if until else total, desc=desc, unit="step", file=self.stream, leave=False,
                        ncols=ncols, nrows=nrows)

    def __call__(self, done: int) -> None:
        if self.bar is not None:
            self.bar.update(done - self.bar.n)
            return
        now = time.perf_counter()
        if self.show and (now - self.last >= EVERY_S or done == self.total):
            self.last = now
            elapsed = now - self.start
            if self.until:
                print(f"{self.desc}: step {done} (until long enough, at most {self.total}), {elapsed:.0f} s",
                      file=self.stream, flush=True)
                return
            left = elapsed * (self.total - done) / done
            print(f"{self.desc}: step {done}/{self.total}, {elapsed:.0f} s, about {left:.0f} s left",
                  file=self.stream, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
