"""Checks of effects: known terms, and a short reference run with the effect on every installed
scheme that carries its terms, which finishes and keeps the volume unless the effect removes
liquid."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from bendoframe.interfaces import DropState, Effect, Side, Status
from bendoframe.interfaces.effect import TERMS
from bendoframe.testing.case_axis import check_cases_agree
from bendoframe.testing.discretisers import coarsest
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


#: The rows a batched effect's terms are compared on: (t, x_-, x_+, h_-, h_+, volume, V_hat, nu).
ROWS = ((0.1, 0.4, 0.7, 1.02, 0.97, 0.3, 0.3, 5.0), (0.5, 0.1, 0.35, 1.1, 1.05, 0.24, 0.25, -2.0),
        (2.0, 0.62, 0.9, 0.9, 0.8, 0.2, 0.28, 12.0))


def check_batched_effect(effect: Effect) -> None:
    """An effect that declares ``batched`` gives, on a DropState of arrays (one entry per row:
    the cases of a batch), each row's own terms: what each row's scalar state gives, to
    round-off (the same formulas on arrays: 1e-12 of each term's size)."""
    columns = [np.array(column) for column in zip(*ROWS)]
    rows = DropState(*columns)
    singles = [DropState(*row) for row in ROWS]
    x = np.array([[0.4, 0.5, 0.7], [0.1, 0.2, 0.35], [0.62, 0.8, 0.9]])
    terms: list[tuple[str, Callable[[DropState, Any], Any]]] = []
    if effect.provides("body_force"):
        terms.append(("body_force", lambda state, k: effect.body_force(state, x if k is None else x[k])))
    for name in ("meniscus_loss", "shear_jump"):
        if effect.provides(name):
            for side in Side:
                terms.append((f"{name}({side.value})",
                              lambda state, k, name=name, side=side: getattr(effect, name)(side, state)))
    if effect.provides("events"):
        for i, event in enumerate(effect.events()):
            terms.append((f"events()[{i}].g", lambda state, k, g=event.g: g(state)))
    for name, term in terms:
        together = np.asarray(term(rows, None))
        alone = np.array([np.asarray(term(state, k)) for k, state in enumerate(singles)])
        assert together.shape == alone.shape, (
            f"expected {name} on 3 rows shaped {alone.shape}, one per row (the effect declares batched = True); "
            f"got {together.shape}")
        scale = max(float(np.max(np.abs(alone))), 1e-300)
        assert np.allclose(together, alone, rtol=1e-12, atol=1e-12 * scale), (
            f"expected {name} on a DropState of 3 rows to give each row's own value (the effect declares "
            f"batched = True); got {together.tolist()} against {alone.tolist()}")


def check_cases_with_effect(effect: Effect, runs: Runs) -> None:
    """Each installed scheme that evaluates many cases at once gives, with the effect, what
    its loop over the cases gives (:func:`~bendoframe.testing.case_axis.check_cases_agree`;
    a scheme that runs such cases alone has nothing to check)."""
    model = reference_model(runs.plugins, effects=(effect,))
    for scheme in runs.schemes(model, f"the reference drop with effect {effect.name!r}"):
        cls = type(scheme.discretiser)
        check_cases_agree(cls, None, runs.plugins, coarsest(cls), (effect,))


def effect_checks(cls: type[Effect], params: dict[str, Any] | None, runs: Runs,
                  **options: Any) -> list[tuple[str, Callable[[], None]]]:
    """The named checks of an effect: its terms, then the short reference run with it."""
    def effect() -> Effect:
        return instance(cls, params)

    named = [
        ("provides_a_term", lambda: check_terms(effect())),
        ("finishes_the_reference_run", lambda: check_finishes(effect(), runs)),
    ]
    if cls.batched:
        named += [("gives_each_row_its_terms_when_batched", lambda: check_batched_effect(effect())),
                  ("evaluates_many_cases_as_one_at_a_time", lambda: check_cases_with_effect(effect(), runs))]
    if cls.meniscus_loss is not Effect.meniscus_loss:  # provides a loss (evaporation)
        return named + [("only_removes_liquid", lambda: check_only_removes(effect(), runs))]
    return named + [("keeps_its_volume", lambda: check_volume(effect(), runs))]
