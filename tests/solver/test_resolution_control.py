"""The resolution chosen by error control: when a step is taken again finer, when a run steps
down, and what it does at the scheme's finest resolution."""

from __future__ import annotations

import pytest

from bendoframe.interfaces.resolution import Resolvable, SpatialError
from bendoframe.solver.resolution_control import (
    LEAST_RAISE,
    PATIENCE,
    SETTLE_STEPS,
    ResolutionControl,
    gap_accuracy,
)


class _Scheme(Resolvable):
    """A stand-in whose error is whatever the test sets, at resolutions 8 .. 64 in steps of 4."""

    resolution_range = (8, 64)

    def __init__(self, resolution: int, error: SpatialError) -> None:
        self.resolution, self.error = resolution, error

    def coarsest_above(self, n):
        return int(min(64, max(8, 4 * -(-n // 4))))

    def finest_below(self, n):
        return int(min(64, max(8, 4 * (n // 4))))

    def spatial_error(self, t, y):
        return self.error

    def at_resolution(self, t, y, resolution):  # pragma: no cover - the controller's part
        raise AssertionError


def settled(control: ResolutionControl, scheme: _Scheme) -> None:
    for k in range(SETTLE_STEPS):
        assert control.review(scheme, float(k), float(k + 1), None).resolution is None  # the initial layer


def test_an_estimate_above_the_target_takes_the_step_again_finer():
    scheme = _Scheme(16, SpatialError(rates=4e-6, gap=0.0, decay=0.8))
    control = ResolutionControl(1e-6, 1e-3)
    settled(control, scheme)
    review = control.review(scheme, 10.0, 11.0, None)
    # the decay says log(4) / log(1.25) = 6.2 more degrees (7, plus a margin of 2), at least
    # a quarter more, on the scheme's rungs
    assert review.redo and review.resolution == 28 >= LEAST_RAISE * 16


def test_the_gap_has_its_own_target():
    assert gap_accuracy(1e-6) == pytest.approx(1e-3) and gap_accuracy(1e-4) == 1e-2
    scheme = _Scheme(16, SpatialError(rates=1e-9, gap=2e-3, decay=0.9))
    control = ResolutionControl(1e-6, gap_accuracy(1e-6))
    settled(control, scheme)
    assert control.review(scheme, 10.0, 11.0, None).redo


def test_a_run_well_within_its_targets_steps_down_after_a_while():
    scheme = _Scheme(32, SpatialError(rates=1e-10, gap=1e-9, decay=0.5))
    control = ResolutionControl(1e-6, 1e-3)
    settled(control, scheme)
    verdicts = [control.review(scheme, 10.0 + k, 11.0 + k, None) for k in range(PATIENCE)]
    assert all(v.resolution is None for v in verdicts[:-1])
    assert verdicts[-1].resolution == 24 and not verdicts[-1].redo  # from the step's end, a fifth down


def test_at_the_finest_resolution_a_run_goes_on_and_says_so():
    scheme = _Scheme(64, SpatialError(rates=1e-3, gap=0.0, decay=0.99))
    control = ResolutionControl(1e-6, 1e-3)
    settled(control, scheme)
    review = control.review(scheme, 10.0, 11.0, None)
    assert review.resolution is None and control.at_limit


def test_a_step_is_taken_again_at_most_a_few_times():
    scheme = _Scheme(16, SpatialError(rates=1.0, gap=0.0, decay=0.99))
    control = ResolutionControl(1e-6, 1e-3)
    settled(control, scheme)
    redone = [control.review(scheme, 10.0, 10.5, None).redo for _ in range(5)]
    assert redone == [True, True, True, False, False]


def test_a_fixed_resolution_only_measures():
    scheme = _Scheme(16, SpatialError(rates=1.0, gap=1.0, decay=0.9))
    control = ResolutionControl(1e-6, 1e-3, adapt=False)
    for k in range(30):
        review = control.review(scheme, float(k), k + 1.0, None)
        assert review.resolution is None and review.error is scheme.error


def test_after_drops_merge_or_leave_the_layer_is_not_reviewed():
    """A train that changed relaxes to its new strip in a layer, as at t = 0: ``settle`` leaves
    the next steps unreviewed, and the control acts again after them."""
    scheme = _Scheme(16, SpatialError(rates=4e-6, gap=0.0, decay=0.8))
    control = ResolutionControl(1e-6, 1e-3)
    settled(control, scheme)
    assert control.review(scheme, 10.0, 11.0, None).redo
    control.settle()
    settled(control, scheme)
    assert control.review(scheme, 20.0, 21.0, None).redo
