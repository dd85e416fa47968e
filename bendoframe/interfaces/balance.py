"""Systems written as balances, d Phi(y)/dt + G dy/dt = F(y), some rows algebraic (0 = F(y)):
the form of the spectral-pressure scheme, advanced by the balance-form BDF and Radau IIA."""

from __future__ import annotations

from abc import abstractmethod
from collections.abc import Hashable, Sequence

import numpy as np

from bendoframe.interfaces.system import System


class BalanceSystem(System):
    """A semi-discrete system in balance form, advanced by :class:`bendoframe.solver.balance_bdf.BalanceBDF`
    or :class:`bendoframe.solver.balance_radau.BalanceRadau`.

    ``Phi`` holds the conserved quantities (masses); rows flagged in ``algebraic`` are
    constraints ``F(y) = 0`` with ``Phi = 0``. A linear combination of the ``Phi`` rows
    whose ``F`` rows sum to zero identically is kept exactly by the BDF formulas, however
    nonlinear ``Phi`` is in ``y``: that is how a scheme whose unknowns are not the masses
    still conserves volume to round-off.
    """

    #: Which rows are algebraic constraints.
    algebraic: np.ndarray
    #: Entries of y whose local error the integrator measures besides the balanced rows.
    measured: tuple[int, ...] = ()
    #: The rows of Phi whose sum is the drop volume (``None``: every differential row).
    volume_rows: np.ndarray | None = None
    #: The entry of y the integrator moves to put that volume, to round-off, where the
    #: formulas' volume row puts it (linear in the volume, so solved exactly): the initial
    #: volume if ``conserves_volume``, else the budget of the losses. ``None``: the Newton
    #: tolerance.
    volume_coordinate: int | None = None
    #: True when :meth:`masses` is holomorphic and accepts complex ``y``: the integrator then
    #: puts the volume back with one complex-step evaluation (exact to round-off).
    complex_step: bool = False
    conserves_volume = True
    form = "balance"

    @abstractmethod
    def balance(self, t: float, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(Phi(y), G(y), F(y))`` of ``d Phi/dt + G dy/dt = F``: the discretised mass balance
        of the drop (eq. S26 with the kinematic conditions, eq. S18, as its fluxes through the
        menisci) in its differential rows, and the meniscus conditions (the wetting law's
        pressure, eq. S17) as algebraic rows with ``Phi = 0``. G is the frame matrix of the
        terms linear in dy/dt that are not d Phi/dt (the moving map of the drop; zeros if none)."""

    def balances(self, t: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`balance` at several states at once (``t[k]``, ``y[k]``: the stages of an
        implicit Runge-Kutta step), stacked: ``(Phi[k], G[k], F[k])``. Override where one
        vectorised evaluation is cheaper than the loop."""
        rows = [self.balance(float(tk), yk) for tk, yk in zip(t, y)]
        return tuple(np.array(part) for part in zip(*rows))

    @abstractmethod
    def balance_jacobian(self, t: float, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(dPhi/dy, dF/dy)`` of :meth:`balance`, as dense arrays (Newton's matrix; the frame
        matrix G enters it as evaluated)."""

    def holding(self, t: float, y: np.ndarray, volume: float) -> tuple[np.ndarray, np.ndarray] | None:
        """``(y', Phi(y'))``: ``y`` moved to hold ``volume`` exactly, for a system that can do
        so in closed form (``y`` is off by the Newton tolerance, so the move is tiny), or
        ``None`` (the default): the integrator then moves ``volume_coordinate``."""
        return None

    def masses(self, t: float, y: np.ndarray) -> np.ndarray:
        """``Phi(y)`` alone (override when it is cheaper than the whole balance)."""
        return self.balance(t, y)[0]

    # -- many cases of one layout at once ------------------------------------------------
    # A batch of runs ("cases") advanced in lockstep calls these on its first case, giving
    # them all; arrays carry a leading case axis. The defaults loop over the single-case
    # methods, so any balance-form system runs in a batch; a scheme overrides them with one
    # vectorised evaluation where the cases share its fixed maps.

    def batch_layout(self) -> Hashable | None:
        """What this system shares with the cases it may be evaluated with (cases with equal
        keys go through the ``cases_*`` methods together); ``None`` (the default): it is
        evaluated alone. A system whose :meth:`holding` may give ``None`` gives a key only if
        it takes complex steps (``complex_step``): a batch then moves ``volume_coordinate``."""
        return None

    def cases_balances(self, systems: Sequence[BalanceSystem], t: np.ndarray,
                       y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(Phi[b, k], G[b, k], F[b, k])`` = ``systems[b].balances(t[b], y[b])``: ``t`` is
        (B, K), ``y`` (B, K, n)."""
        rows = [system.balances(tb, yb) for system, tb, yb in zip(systems, t, y)]
        return tuple(np.array(part) for part in zip(*rows))

    def cases_jacobians(self, systems: Sequence[BalanceSystem], t: np.ndarray,
                        y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(dPhi/dy[b], dF/dy[b])`` = ``systems[b].balance_jacobian(t[b], y[b])``: ``t`` is
        (B,), ``y`` (B, n)."""
        rows = [system.balance_jacobian(float(tb), yb) for system, tb, yb in zip(systems, t, y)]
        return tuple(np.array(part) for part in zip(*rows))

    def cases_masses(self, systems: Sequence[BalanceSystem], t: np.ndarray, y: np.ndarray) -> np.ndarray:
        """``Phi[b]`` = ``systems[b].masses(t[b], y[b])``, (B, n)."""
        return np.array([system.masses(float(tb), yb) for system, tb, yb in zip(systems, t, y)])

    def cases_holding(self, systems: Sequence[BalanceSystem], t: np.ndarray, y: np.ndarray,
                      volume: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        """``(y'[b], Phi(y')[b])`` = ``systems[b].holding(t[b], y[b], volume[b])``, or ``None``
        if any case cannot hold its volume in closed form."""
        held = [system.holding(float(tb), yb, float(vb)) for system, tb, yb, vb in zip(systems, t, y, volume)]
        if any(h is None for h in held):
            return None
        return np.array([h[0] for h in held]), np.array([h[1] for h in held])

    def cases_min_gaps(self, systems: Sequence[BalanceSystem], y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(gap[b], x[b])`` = ``systems[b].min_gap(y[b])``: the narrowest half-gap and where."""
        gaps = np.array([system.min_gap(yb) for system, yb in zip(systems, y)], dtype=float).reshape(-1, 2)
        return gaps[:, 0], gaps[:, 1]

    def cases_speeds(self, systems: Sequence[BalanceSystem], t: np.ndarray, y: np.ndarray) -> np.ndarray:
        """``(dx_-/dt, dx_+/dt)[b]`` = ``systems[b].meniscus_speeds(t[b], y[b])``, (B, 2)."""
        speeds = [system.meniscus_speeds(float(tb), yb) for system, tb, yb in zip(systems, t, y)]
        return np.array(speeds, dtype=float).reshape(-1, 2)

    def cases_volumes(self, systems: Sequence[BalanceSystem], y: np.ndarray) -> np.ndarray:
        """``V[b]`` = ``systems[b].volume(y[b])``, (B,)."""
        return np.array([system.volume(yb) for system, yb in zip(systems, y)], dtype=float)
