"""A progress bar for one run: the way to the nearer end the drop moves toward (x_+ from x_+(0)
to 1, or x_- from x_-(0) to 0), or t over t_end if that is further.

Drawn by tqdm (the ``plots`` or ``sweep`` extra) on standard error, only when standard
error is a terminal and only once the run has lasted :data:`DELAY_S` seconds, so quick
runs, pipes, logs and ``--json`` see nothing. Without tqdm there is no bar. The
environment variable ``BENDOFRAME_PROGRESS_DELAY`` (seconds) changes the delay.
"""

from __future__ import annotations

import os
import shutil
import sys
from typing import IO

#: A run shorter than this draws no bar.
DELAY_S = 1.0
_STEPS = 1000  # the bar's resolution


class FrontProgress:
    """Call with ``(t, x_minus, x_plus)`` after each step; :meth:`close` at the end."""

    def __init__(self, x_minus0: float, x_plus0: float, t_end: float, stream: IO[str] | None = None) -> None:
        self.x0, self.t_end = (x_minus0, x_plus0), t_end
        self.done = 0
        self.bar = None
        stream = stream or sys.stderr
        if not stream.isatty():
            return
        try:
            from tqdm import tqdm
        except ImportError:
            return
        delay = float(os.environ.get("BENDOFRAME_PROGRESS_DELAY", DELAY_S))
        ncols, nrows = bar_size(stream)
        self.bar = tqdm(total=_STEPS, file=stream, delay=delay, leave=False, unit="",
                        ncols=ncols, nrows=nrows, bar_format="{l_bar}{bar}| {elapsed}{postfix}")

    def __call__(self, t: float, x_minus: float, x_plus: float) -> None:
        if self.bar is None:
            return
        (m0, p0) = self.x0
        to_1 = (x_plus - p0) / (1.0 - p0) if p0 < 1.0 else 0.0
        to_0 = (m0 - x_minus) / m0 if m0 > 0.0 else 0.0
        fraction = min(1.0, max(to_1, to_0, t / self.t_end, 0.0))
        now = round(_STEPS * fraction)
        if now > self.done:
            self.bar.update(now - self.done)
            self.done = now
        self.bar.set_postfix_str(f"x+ = {x_plus:.4f}, t = {t:.4g}", refresh=False)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def bar_size(stream: IO[str]) -> tuple[int, int]:
    """Columns (at most 100) and lines of the terminal ``stream`` for a tqdm bar.

    A terminal that reports no size (0 x 0) gets 80 x 24, as shutil assumes: tqdm would
    otherwise hide its bar "below the screen".
    """
    size = os.get_terminal_size(stream.fileno())
    fallback = shutil.get_terminal_size()
    return min(size.columns or fallback.columns, 100), size.lines or fallback.lines
