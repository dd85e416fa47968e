"""Checks of beam supports: their conditions alone, then where they send a drop.

The static checks ask what linear elasticity asks of a support: a unique deflection, the
reciprocity of a passive support and a positive elastic energy. The runs ask what follows from
them (:mod:`bendoframe.testing.compliance`): a drop climbs the self-compliance G(s, s), so it
leaves by an end when G(s, s) rises toward it from the start and otherwise settles at a
maximum; it does so whichever the sign of nu, and keeps its volume on the way.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from bendoframe.interfaces import BeamSupport, EndConditions, Status, SupportConditions
from bendoframe.interfaces.params import PluginConfigError
from bendoframe.interfaces.support import check_well_posed
from bendoframe.testing.compliance import Fate, point_load_deflection, predicted_fate
from bendoframe.testing.params import instance
from bendoframe.testing.runs import FATE_T, REFERENCE, Run, Runs, reference_model

LEAVES = "leaves_by_a_free_end"
RESTS = "comes_to_rest_where_no_end_is_free"
#: Points where the Green's matrix is sampled: spread over the strip, none at an end.
POINTS = np.array([0.2, 0.45, 0.7, 0.95])
_START = (REFERENCE["x_plus0"] - REFERENCE["volume"], REFERENCE["x_plus0"])


def same_end(a: EndConditions, b: EndConditions) -> bool:
    """True when two ends impose the same conditions (same row space and right-hand side)."""
    stacked = np.hstack([a.matrix, a.rhs[:, None]])
    other = np.hstack([b.matrix, b.rhs[:, None]])
    return np.linalg.matrix_rank(np.vstack([stacked, other]), tol=1e-10) == 2


def _green(conditions: SupportConditions) -> tuple[np.ndarray, float]:
    green = np.array([point_load_deflection(conditions, s, POINTS) for s in POINTS])
    return green, float(np.max(np.abs(green)))


def check_conditions(support: BeamSupport) -> SupportConditions:
    """Two conditions at each end that pin the unloaded strip down (no rigid-body motion is
    free, so every load gives one deflection); returns them."""
    conditions = support.conditions()
    assert isinstance(conditions, SupportConditions), (
        f"conditions() must return SupportConditions, got {type(conditions).__name__}")
    assert isinstance(conditions.at_0, EndConditions) and isinstance(conditions.at_1, EndConditions), (
        "SupportConditions.at_0 and .at_1 must be EndConditions")
    try:
        check_well_posed(conditions)
    except PluginConfigError as exc:
        raise AssertionError(f"expected a unique deflection for every load; {exc}") from None
    return conditions


def check_reciprocal(support: BeamSupport) -> None:
    """Maxwell-Betti: the deflection at x under a unit load at s equals that at s under a
    load at x (the Green's function of a self-adjoint beam problem is symmetric)."""
    green, scale = _green(check_conditions(support))
    # Round-off in an 8x8 solve with O(1) entries: 1e-10 leaves six orders of margin.
    asymmetry = float(np.max(np.abs(green - green.T)))
    assert asymmetry <= 1e-10 * scale, (
        f"expected G(x, s) = G(s, x) (Maxwell-Betti reciprocity of a passive elastic support); "
        f"the point-load responses at x, s in {POINTS.tolist()} differ by {asymmetry:.3g} "
        f"(largest entry {scale:.3g}): are the end conditions those of an elastic support?")


def check_energy(support: BeamSupport) -> None:
    """The work sum_ij f_i G(x_i, x_j) f_j of any point loads is twice the elastic energy
    stored (the strip's and its supports'): the sampled Green's matrix is positive definite.
    A spring of the wrong sign stronger than the strip breaks this (its end gives way)."""
    green, scale = _green(check_conditions(support))
    energy = np.linalg.eigvalsh(0.5 * (green + green.T))
    # Positive beyond round-off: the entries' round-off is below 1e-10 of the largest, while an
    # elastic support's smallest eigenvalue here is ~1e-3 of it (clamped-free, clamped-clamped).
    assert np.all(np.diag(green) > 0.0) and energy[0] > 1e-10 * scale, (
        f"expected a positive elastic energy for every set of point loads; the Green's matrix "
        f"G(x_i, x_j) has eigenvalue {energy[0]:.3g} (largest entry {scale:.3g}): does a spring "
        "or a moment condition have the wrong sign?")


def _fate_runs(runs: Runs, support: BeamSupport, sign: int) -> list[Run]:
    """The reference drop on ``support`` at nu = sign * 5, run to its fate on every carrier."""
    model = reference_model(runs.plugins, support=support,
                            bendability=sign * REFERENCE["bendability"])
    what = f"the reference drop on support {support.name!r}"
    return [runs.run(scheme, model, ("fate", sign), FATE_T) for scheme in runs.schemes(model, what)]


def _fate(support: BeamSupport) -> Fate:
    return predicted_fate(check_conditions(support), *_START)


def _holds_the_maximum(run: Run, where: float) -> bool:
    """The maximum lies in the drop at rest, with a tenth of its length to spare: the
    point-force scheme puts its load at x_+, the others spread it over the drop, so the rest
    position is known to within the drop."""
    x_minus, x_plus = run.traj.x_minus[-1], run.traj.x_plus[-1]
    spare = 0.1 * (x_plus - x_minus)
    return x_minus - spare <= where <= x_plus + spare


def check_fate(support: BeamSupport, runs: Runs, name: str) -> None:
    """The reference drop (nu = 5) ends as its climb of G(s, s) says: at the end it rises to
    (``leaves_by_a_free_end``), or at rest holding the maximum (``comes_to_rest_...``)."""
    fate = _fate(support)
    applies = LEAVES if fate.status is not Status.EQUILIBRIUM else RESTS
    assert name == applies, f"{name} does not apply to this support ({fate.describe()}): {applies} does"
    for run in _fate_runs(runs, support, +1):
        status = run.traj.status
        assert status is fate.status, f"expected {fate.status.value}: {fate.describe()}; {run.describe()}"
        if status is Status.EQUILIBRIUM:
            assert _holds_the_maximum(run, fate.where), (
                f"expected the drop to rest around the maximum of G(s, s) at s = {fate.where:.3g}: "
                f"{fate.describe()}; {run.describe()}")


def check_volume(support: BeamSupport, runs: Runs) -> None:
    """Both runs to the drop's fate (nu = +5 and -5) keep the volume to the scheme's tolerance."""
    for sign in (+1, -1):
        for run in _fate_runs(runs, support, sign):
            tolerance = run.scheme.volume_tolerance(run.system)
            assert run.volume_drift <= tolerance, (
                f"expected the volume kept to {tolerance:.0e} (eq. S18 conserves it); it changed "
                f"by {run.volume_drift:.2e}: {run.describe()}")


def check_both_signs(support: BeamSupport, runs: Runs) -> None:
    """nu = 5 and nu = -5 end the same way (the drift |nu| V_hat dG(s, s)/ds / 6 does not
    depend on the sign of nu): the same status, at rest in the same place, and both moved the
    way G(s, s) rises where the drop starts, when it rises the same way all across the drop."""
    fate = _fate(support)
    span = _START[0] <= fate.where <= _START[1]  # the maximum within the drop: no clear way
    for wetting, drying in zip(_fate_runs(runs, support, +1), _fate_runs(runs, support, -1)):
        both = f"nu = +5: {wetting.describe()}; nu = -5: {drying.describe()}"
        assert wetting.traj.status is drying.traj.status, (
            f"expected both signs of nu to end the same way; {both}")
        moved = [run.centre[-1] - run.centre[0] for run in (wetting, drying)]
        if wetting.traj.status is Status.EQUILIBRIUM:
            assert abs(moved[0] - moved[1]) <= 0.25 * REFERENCE["volume"], (
                f"expected both signs of nu to come to rest in the same place; {both}")
        if fate.direction and not span:
            toward = "x = 1" if fate.direction > 0 else "x = 0"
            assert all(np.sign(m) == fate.direction for m in moved), (
                f"expected both signs of nu to move the drop toward {toward}: {fate.describe()}; "
                f"{both}")


def support_checks(cls: type[BeamSupport], params: dict[str, Any] | None, runs: Runs,
                   **options: Any) -> list[tuple[str, Callable[[], None]]]:
    """The named checks of a support: its conditions, then the reference drop's runs.

    Of ``leaves_by_a_free_end`` and ``comes_to_rest_where_no_end_is_free`` the one the
    support's G(s, s) implies is listed (both, if the conditions cannot even be solved).
    """
    def support() -> BeamSupport:
        return instance(cls, params)

    named = [
        ("fixes_a_unique_deflection", lambda: check_conditions(support())),
        ("is_reciprocal", lambda: check_reciprocal(support())),
        ("stores_positive_elastic_energy", lambda: check_energy(support())),
    ]
    try:
        fates = [LEAVES if _fate(support()).status is not Status.EQUILIBRIUM else RESTS]
    except (AssertionError, NotImplementedError, ValueError, np.linalg.LinAlgError):
        # the support cannot be built or solved: the checks above say why
        fates = [LEAVES, RESTS]
    named += [(name, lambda name=name: check_fate(support(), runs, name)) for name in fates]
    named += [
        ("keeps_its_volume", lambda: check_volume(support(), runs)),
        ("moves_the_same_way_for_both_signs_of_nu", lambda: check_both_signs(support(), runs)),
    ]
    return named
