"""Checks of effects: known terms, and a short reference run with the effect on every installed
scheme that carries its terms, which finishes and keeps the volume unless the effect removes
liquid."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from bendoframe.interfaces import Effect, Status
from bendoframe.interfaces.effect import TERMS
from bendoframe.testing.params import instance
from bendoframe.testing.runs import Run, Runs, reference_model


def check_terms(effect: Effect) -> None:
    """The effect provides at least one of the known terms."""
    assert any(effect.provides(term) for term in TERMS), (
        f"expected at least one of the terms {', '.join(TERMS)}; the effect overrides none")


def _short_runs(effect: Effect, runs: Runs) -> list[Run]:
    model = reference_model(runs.plugins, effects=(effect,))
    what = f"the reference drop with effect {effect.name!r}"
    return [runs.run(scheme, model, "short") for scheme in runs.schemes(model, what)]


def check_finishes(effect: Effect, runs: Runs) -> None:
    """The short reference run with the effect does not fail (an effect's own terminal event
    may end it early)."""
    for run in _short_runs(effect, runs):
        assert run.traj.status is not Status.FAILED, f"expected the run to finish; {run.describe()}"


def check_volume(effect: Effect, runs: Runs) -> None:
    """The effect adds no source or sink of liquid: the volume is kept to the scheme's
    tolerance (eq. S18 conserves it)."""
    for run in _short_runs(effect, runs):
        tolerance = run.scheme.volume_tolerance(run.system)
        assert run.volume_drift <= tolerance, (
            f"expected the volume kept to {tolerance:.0e}; it changed by {run.volume_drift:.2e}: "
            f"{run.describe()}")


def check_only_removes(effect: Effect, runs: Runs) -> None:
    """An effect with a meniscus loss removes liquid and never adds it: the volume falls, step
    by step, to round-off (the volume budget dV/dt = -(e_- + e_+), e >= 0)."""
    for run in _short_runs(effect, runs):
        volume = run.traj.volume / run.traj.volume[0]
        rise = float(np.max(np.diff(volume), initial=0.0))
        # a step keeps the budget to its local error, below rtol of the volume
        assert rise <= run.scheme.rtol and volume[-1] < 1.0, (
            f"expected the volume to fall (a meniscus loss removes liquid); it rose by {rise:.2e} "
            f"in a step and ended at {volume[-1]:.8f} of its start: {run.describe()}")


def effect_checks(cls: type[Effect], params: dict[str, Any] | None, runs: Runs,
                  **options: Any) -> list[tuple[str, Callable[[], None]]]:
    """The named checks of an effect: its terms, then the short reference run with it."""
    def effect() -> Effect:
        return instance(cls, params)

    named = [
        ("provides_a_term", lambda: check_terms(effect())),
        ("finishes_the_reference_run", lambda: check_finishes(effect(), runs)),
    ]
    if cls.meniscus_loss is not Effect.meniscus_loss:  # provides a loss (evaporation)
        return named + [("only_removes_liquid", lambda: check_only_removes(effect(), runs))]
    return named + [("keeps_its_volume", lambda: check_volume(effect(), runs))]
