"""The case-axis defaults of the balance-form and resolvable interfaces: the ``cases_*``
methods of :class:`BalanceSystem` and :class:`Resolvable` loop over the single-case ones, on a
system that overrides none of them."""

from __future__ import annotations

import numpy as np

from bendoframe.interfaces.balance import BalanceSystem
from bendoframe.interfaces.resolution import Resolvable, SpatialError


class _Exchange(BalanceSystem):
    """A two-row balance system that overrides none of the ``cases_*`` methods: d(y0 + y1)/dt
    = -k y1 and 0 = y0 - a y1, its rate k and ratio a per case; it holds a volume only for a > 0."""

    algebraic = np.array([False, True])

    def __init__(self, k: float, a: float) -> None:
        self.k, self.a = k, a

    @property
    def y0(self):
        return np.array([self.a, 1.0])

    def balance(self, t, y):
        return (np.array([y[0] + y[1], 0.0]), np.zeros((2, 2)), np.array([-self.k * y[1] * (1.0 + t), y[0] - self.a * y[1]]))

    def balance_jacobian(self, t, y):
        return np.array([[1.0, 1.0], [0.0, 0.0]]), np.array([[0.0, -self.k * (1.0 + t)], [1.0, -self.a]])

    def holding(self, t, y, volume):
        if self.a <= 0.0:
            return None
        y = y * volume / (y[0] + y[1])
        return y, self.balance(t, y)[0]

    def menisci(self, y):
        return 0.0, float(y[1])

    def meniscus_speeds(self, t, y):
        return 0.0, -self.k * float(y[1])

    def volume(self, y):
        return float(y[0] + y[1])

    def profile(self, y, x):
        return np.ones_like(x)

    def min_gap(self, y):
        return float(min(y)), float(np.argmin(y))


def test_the_default_loops_stack_the_single_case_results():
    """The base class's ``cases_*`` on a system without overrides: case b of each output is
    systems[b]'s own result (exact: the same calls), ``None`` from holding if any case has none."""
    systems = [_Exchange(k, a) for k, a in ((1.0, 2.0), (3.0, 0.5), (0.5, 1.0))]
    first = systems[0]
    assert first.batch_layout() is None
    t = np.array([0.0, 1.0, 2.0])
    y = np.array([[1.0, 2.0], [3.0, 4.0], [5.0, 7.0]])
    ts, ys = np.stack([t, t + 0.5], axis=1), np.stack([y, 2.0 * y], axis=1)
    phi, frame, force = first.cases_balances(systems, ts, ys)
    assert phi.shape == (3, 2, 2) and frame.shape == (3, 2, 2, 2)
    assert np.array_equal(force[1, 1], systems[1].balance(1.5, ys[1, 1])[2])
    phi_y, force_y = first.cases_jacobians(systems, t, y)
    assert np.array_equal(force_y[2], systems[2].balance_jacobian(2.0, y[2])[1]) and phi_y.shape == (3, 2, 2)
    assert np.array_equal(first.cases_masses(systems, t, y), y.sum(axis=1, keepdims=True) * [[1.0, 0.0]])
    held, masses = first.cases_holding(systems, t, y, np.array([1.0, 2.0, 3.0]))
    assert np.allclose(held.sum(axis=1), [1.0, 2.0, 3.0], rtol=1e-15) and np.allclose(masses[:, 0], [1.0, 2.0, 3.0])
    assert first.cases_holding([*systems, _Exchange(1.0, -1.0)], np.zeros(4), np.ones((4, 2)), np.ones(4)) is None
    gap, where = first.cases_min_gaps(systems, y)
    assert np.array_equal(gap, [1.0, 3.0, 5.0]) and np.array_equal(where, [0.0, 0.0, 0.0])
    assert np.array_equal(first.cases_speeds(systems, t, y), [[0.0, -2.0], [0.0, -12.0], [0.0, -3.5]])
    assert np.array_equal(first.cases_volumes(systems, y), [3.0, 7.0, 12.0])


class _Estimated(_Exchange, Resolvable):
    """:class:`_Exchange` with an estimate wherever y1 > 0 (None elsewhere)."""

    resolution_range = (1, 2)

    def spatial_error(self, t, y):
        return SpatialError(rates=float(y[0]), gap=self.k, decay=0.5) if y[1] > 0.0 else None

    def at_resolution(self, t, y, resolution):
        return self, y


def test_the_default_estimate_loop_marks_the_cases_without_one():
    systems = [_Estimated(k, 1.0) for k in (1.0, 2.0, 3.0)]
    y = np.array([[1.0, 1.0], [2.0, -1.0], [3.0, 1.0]])
    rates, gap, decay, made = Resolvable.cases_spatial_errors(systems[0], systems, np.zeros(3), y)
    assert made.tolist() == [True, False, True]
    assert np.array_equal(rates[made], [1.0, 3.0]) and np.array_equal(gap[made], [1.0, 3.0])
    assert np.array_equal(decay[made], [0.5, 0.5])
    assert np.isnan(rates[1]) and np.isnan(gap[1]) and np.isnan(decay[1])
