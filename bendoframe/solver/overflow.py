"""Newton iterates at which the balances overflow (numpy raises inside a run).

Such an iterate has diverged: the iteration fails and the step is retried smaller, as for
any Newton failure. If the step can shrink no further, the failure says what overflowed
last, so that a plugin whose value is not finite at the states it is given (a wetting law's
NaN, named by the scheme that called it) is named in the run's message.
"""

from __future__ import annotations

TOO_SMALL = "Required step size is less than spacing between numbers"
#: numpy's overflow (raised inside a run) and Python's, from scalar arithmetic on the menisci
OVERFLOWS = (FloatingPointError, OverflowError)


class OverflowingIterates:
    """What the balance integrators share about overflowing iterates."""

    _overflow: str | None = None

    def _diverged(self, exc: ArithmeticError) -> None:
        """An iterate overflowed: its matrices are evaluated again, and its reason kept."""
        self._jacobian = None
        self._overflow = str(exc)

    def _too_small(self) -> str:
        """The run's failure when the step is below the spacing of the floating-point numbers."""
        self.status = "failed"
        if self._overflow is None:
            return TOO_SMALL + "."
        return f"{TOO_SMALL}: the balances overflow at every step tried ({self._overflow})"
