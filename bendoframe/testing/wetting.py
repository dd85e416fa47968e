"""Checks of wetting laws: pressures that are finite, real, holomorphic and of the sign their
nu implies, and a short run in which the drop keeps its volume and heads for the free end."""

from __future__ import annotations

from collections.abc import Callable
from itertools import product
from typing import Any

import numpy as np

from bendoframe.interfaces import MeniscusState, Side, WettingLaw
from bendoframe.interfaces.params import PluginConfigError
from bendoframe.interfaces.pinning import PinningLaw
from bendoframe.interfaces.wetting import MeniscusMode
from bendoframe.testing.params import instance
from bendoframe.testing.runs import REFERENCE, Run, Runs, reference_model


def _meniscus_states(law: WettingLaw) -> list[MeniscusState]:
    modes = (
        (MeniscusMode.ADVANCING, MeniscusMode.RECEDING) if isinstance(law, PinningLaw) else (None,)
    )
    return [
        MeniscusState(side=side, x=x, h=h, h_x=h_x, t=t, bendability=nu, mode=mode)
        for side, (x, h, h_x), t, nu, mode in product(
            Side,
            [(0.4, 0.8, -0.3), (0.7, 1.1, 0.2), (0.95, 0.05, 0.0)],
            (0.0, 3.0),
            (5.0, -0.5),
            modes,
        )
    ]


def pressures(law: WettingLaw) -> np.ndarray:
    """The law's pressure at each of the sampled meniscus states."""
    return np.array([complex(law.pressure(s)) for s in _meniscus_states(law)])


def _with_h(state: MeniscusState, h: complex) -> MeniscusState:
    return MeniscusState(state.side, state.x, h, state.h_x, state.t, state.bendability, state.mode)


def check_finite(law: WettingLaw) -> None:
    """Finite, real pressures on a spread of meniscus states."""
    p = pressures(law)
    assert np.all(np.isfinite(p)) and np.all(p.imag == 0.0), (
        f"expected finite, real pressures; got {p[~(np.isfinite(p) & (p.imag == 0.0))][:3]}")


def check_sign(law: WettingLaw) -> None:
    """The pressure at a meniscus has the sign its nu implies: p nu < 0.

    Notes
    -----
    Eq. S17 (``E:BC_pressure``) is the Laplace pressure -gamma cos(theta) / h under a
    meniscus across the gap, scaled with B H0 / L^4: p = -nu / h for equal angles, with the
    bendability nu = L^4 gamma cos(theta) / (H0^2 B). A general law changes the angle (per
    side, with the state, the time, the pinning mode), p = -nu (cos theta_m / cos theta_ref) / h,
    but nu is defined with an angle theta_ref on the same side of 90 degrees as the drop's:
    nu > 0 says the liquid wets. So cos theta_m / cos theta_ref > 0 at every meniscus of a law
    consistent with its nu, and p < 0 for nu > 0 (a wetting drop's pressure is below the
    ambient's and pulls the walls together) and p > 0 for nu < 0 (a non-wetting drop pushes
    them apart), at every gap h > 0; for a pinning law, at both ends of its window.
    """
    for state in _meniscus_states(law):
        p = complex(law.pressure(state)).real
        assert p * state.bendability < 0.0, (
            f"expected p < 0 for a wetting nu > 0 and p > 0 for nu < 0 (eq. S17: p = -nu c / h, "
            f"c > 0); at the {state.side.value} meniscus with nu = {state.bendability:g}, "
            f"h = {state.h:g}{'' if state.mode is None else f', {state.mode.value}'}: p = {p:.4g}")


def check_holomorphic(law: WettingLaw, eps: float = 1e-20, dh: float = 1e-6) -> None:
    """The complex step of p in h is dp/dh (the Jacobians are complex steps)."""
    for state in _meniscus_states(law)[::3]:
        complex_step = complex(law.pressure(_with_h(state, state.h + 1j * eps))).imag / eps
        central = (
            complex(law.pressure(_with_h(state, state.h + dh))).real
            - complex(law.pressure(_with_h(state, state.h - dh))).real
        ) / (2 * dh)
        # central differences: O(dh^2 p''') ~ 1e-12 / h^4 relative; 1e-6 is far above that
        assert abs(complex_step - central) <= 1e-6 * (1.0 + abs(central)), (
            f"expected a pressure holomorphic in h: complex step {complex_step:.6g}, central "
            f"difference {central:.6g}; avoid abs, float() and branches on h")


def check_together(law: WettingLaw, eps: float = 1e-20) -> None:
    """``pressures`` on arrays (a law's own, or the default loop) is ``pressure`` state by
    state, in its value and in its complex-step slope."""
    _arrays_are_states(law, eps, nu_per_state=False)


def check_batched(law: WettingLaw, eps: float = 1e-20) -> None:
    """A law that declares ``batched`` takes one nu per state: ``pressures`` with
    ``bendability`` an array, over states of several nu mixed (the cases of a batch of runs),
    is ``pressure`` state by state, in its value and in its complex-step slope."""
    _arrays_are_states(law, eps, nu_per_state=True)


def _arrays_are_states(law: WettingLaw, eps: float, nu_per_state: bool) -> None:
    """``pressures`` over each side's (and mode's) states, with one nu for all of them or, with
    ``nu_per_state``, an array of theirs, against ``pressure`` state by state."""
    states = _meniscus_states(law)
    group_of = (lambda s: (s.side, s.mode)) if nu_per_state else (lambda s: (s.side, s.mode, s.bendability))
    for key in dict.fromkeys(group_of(s) for s in states):
        group = [s for s in states if group_of(s) == key]
        t, x, h, h_x, nus = (np.array([getattr(s, name) for s in group]) for name in ("t", "x", "h", "h_x", "bendability"))
        side, mode = key[:2]
        nu = nus if nu_per_state else key[2]
        together = np.asarray(law.pressures(side, t, x, h + 1j * eps, h_x, nu, mode), dtype=complex)
        alone = np.array([complex(law.pressure(_with_h(s, s.h + 1j * eps))) for s in group])
        what = "with one nu per state (the law declares batched = True)" if nu_per_state else "on arrays"
        for part, scale in ((np.real, 1.0), (np.imag, 1.0 / eps)):  # the value, then dp/dh
            a, b = part(together) * scale, part(alone) * scale
            # the same formula evaluated on arrays: they differ by rounding only, ~1e-16 relative
            assert together.shape == alone.shape and np.all(np.abs(a - b) <= 1e-13 * (1.0 + np.abs(b))), (
                f"expected pressures({side.value}, ...) {what} to be pressure() state by state; "
                f"they differ: {a[:3]} against {b[:3]}")


def check_window(law: PinningLaw) -> None:
    """A pinning law's window has p_r <= p_a (theta_a >= theta_r; the examples are wetting)."""
    for state in (s for s in _meniscus_states(law) if s.bendability > 0.0):
        p_r, p_a = law.window(state)
        assert p_r.real <= p_a.real, f"expected p_r <= p_a; got ({p_r.real:.4g}, {p_a.real:.4g})"


def _short_runs(law: WettingLaw, runs: Runs) -> list[Run]:
    """The reference drop with ``law`` at nu = +5 and -5 on every carrier, to SHORT_T; a sign
    the law refuses with its parameters (hysteresis defines nu with cos theta_ref) is left out."""
    done, refused = [], []
    for sign in (+1, -1):
        model = reference_model(runs.plugins, wetting=law, bendability=sign * REFERENCE["bendability"])
        for scheme in runs.schemes(model, f"the reference drop with wetting law {law.name!r}"):
            try:
                done.append(runs.run(scheme, model, ("short", sign)))
            except PluginConfigError as exc:
                refused.append(f"nu = {model.bendability:g} on {scheme.label}: {exc}")
    assert done, "expected the reference drop to run with one sign of nu at least; " + "; ".join(refused)
    return done


def check_volume(law: WettingLaw, runs: Runs) -> None:
    """The short runs keep the volume to the scheme's tolerance (eq. S18 conserves it)."""
    for run in _short_runs(law, runs):
        tolerance = run.scheme.volume_tolerance(run.system)
        assert run.volume_drift <= tolerance, (
            f"expected the volume kept to {tolerance:.0e}; it changed by {run.volume_drift:.2e}: "
            f"{run.describe()}")


def check_toward_free_end(law: WettingLaw, runs: Runs) -> None:
    """In the short runs the drop's centre moves toward the free end x = 1 (bendotaxis: the
    same way for both signs of nu), or, for a pinning law, is held where it is."""
    for run in _short_runs(law, runs):
        moved = run.centre[-1] - run.centre[0]
        held = isinstance(law, PinningLaw) and abs(moved) <= 1e-12
        assert moved > 0.0 or held, (
            f"expected the drop to move toward the free end x = 1; its centre moved by "
            f"{moved:+.3g}: {run.describe()}")


def wetting_checks(cls: type[WettingLaw], params: dict[str, Any] | None, runs: Runs,
                   **options: Any) -> list[tuple[str, Callable[[], None]]]:
    """The named checks of a wetting law: its pressures, then short reference runs."""
    def law() -> WettingLaw:
        return instance(cls, params)

    named = [
        ("gives_finite_real_pressures", lambda: check_finite(law())),
        ("gives_the_pressure_sign_its_nu_implies", lambda: check_sign(law())),
        ("is_holomorphic_in_h", lambda: check_holomorphic(law())),
        ("gives_the_same_pressures_on_arrays", lambda: check_together(law())),
    ]
    if cls.batched:
        named.append(("takes_one_nu_per_state_when_batched", lambda: check_batched(law())))
    if issubclass(cls, PinningLaw):
        named.append(("orders_its_pinning_window", lambda: check_window(law())))
    return named + [
        ("keeps_its_volume", lambda: check_volume(law(), runs)),
        ("moves_the_drop_toward_the_free_end_for_both_signs_of_nu",
         lambda: check_toward_free_end(law(), runs)),
    ]
