"""The spectral-pressure scheme's evaluations on a case axis against the single-case ones.

Every ``cases_*`` method of :class:`SpectralPressureSystem` evaluates many cases of one layout
in one vectorised pass; each must give what the loop over the cases' own single-case methods
gives (the base classes' defaults), on states taken from real runs: the paper's map (nu in
{-5, -1, 1, 5, 20}, V in {0.1, 0.3, 0.6}, x_+(0) in {0.5, 0.7}), a tapered channel each way,
a tabulated channel profile, a clamped-clamped strip and unequal contact angles, at the
degrees error control chooses.

Tolerances: the two sides compute the same formulas with the summation order of a matrix
product changed (a stacked product against a matrix-vector one) and a stacked LU for 4 x 4
systems against LAPACK's gesv on each. An inner product of N + 1 terms carries about N eps of
its terms' size, and the Chebyshev maps' terms exceed their sum by up to ~100 (cancellation,
strongest in the derivatives at the ends), so 4e-14 N (~180 N eps) of each array's largest
entry: measured at most 6e-15 N from degree 12 to 192, a margin of seven, while a wrong row,
column or nu moves entries by 1e-3 or more. The meniscus speeds are one such sum, p_x at an
end, which nearly cancels in slow states: their bound is 1e-14 (N + 1) of the sum of its
terms' sizes, the speed the same p would give with no cancellation (:func:`_speed_noise`).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from bendoframe_plugins.equal_angles import EqualAngles
from bendoframe_plugins.line_force import LineForce
from bendoframe_plugins.spectral_pressure.row_plugins import RowCases
from bendoframe_plugins.spectral_pressure.system import SpectralPressureSystem
from hypothesis import given
from hypothesis import strategies as st

import bendoframe as bf
from bendoframe.interfaces import Observer
from bendoframe.interfaces.balance import BalanceSystem
from bendoframe.interfaces.resolution import Resolvable
from bendoframe.scenes.runner import build_model, build_system
from bendoframe.testing.case_axis import check_systems_agree

ROUND_OFF = 4e-14  # per unit of degree, relative to each array's largest entry (module docstring)
STAGES = 3  # states per case, as the three stages of a Radau IIA step


class _States(Observer):
    """Keeps (system, t, y) at every accepted step."""

    name = "keep-states"

    def __init__(self) -> None:
        super().__init__()
        self.kept = []

    def accepted(self, step):
        self.kept.append((step.system, step.t, step.y.copy()))

    def value(self):
        return None


def _scene(nu, volume, x_plus, **extra):
    data = {"drop": {"volume": volume, "x_plus": x_plus}, "physics": {"bendability": nu},
            "numerics": {"discretiser": {"name": "spectral-pressure"}}, "run": {"t_end": 1e4}}
    for key, value in extra.items():
        data.setdefault(key, {}).update(value)
    return bf.validate(data)


def _run_states(nu, volume, x_plus, every=6, **extra):
    """Every ``every``-th accepted state of the run (a spread from start to end)."""
    keep = _States()
    bf.run_scene(_scene(nu, volume, x_plus, **extra), watchers=[keep])
    return keep.kept[1::every] + keep.kept[-1:]


PAPER_MAP = [(nu, v, x) for nu in (-5.0, -1.0, 1.0, 5.0, 20.0) for v in (0.1, 0.3, 0.6) for x in (0.5, 0.7)
             if x - v >= 0.0]  # the drop fits between the clamp and x_+(0)
CHANNELS = {
    "paper-map": (PAPER_MAP, {}),
    "taper-opening": ([(5.0, 0.3, 0.7), (-5.0, 0.2, 0.6), (1.0, 0.3, 0.5)],
                      {"channel": {"geometry": {"name": "linear-taper", "alpha": 0.3}}}),
    "taper-closing": ([(5.0, 0.3, 0.7), (-1.0, 0.2, 0.6)],
                      {"channel": {"geometry": {"name": "linear-taper", "alpha": -0.3}}}),
    "profile": ([(5.0, 0.3, 0.7), (-2.0, 0.2, 0.6)],
                {"channel": {"geometry": {"name": "profile", "points": [[0.0, 1.0], [0.5, 1.08], [1.0, 1.1]]}}}),
    "clamped-clamped": ([(5.0, 0.2, 0.6), (-5.0, 0.2, 0.7), (20.0, 0.1, 0.5)], {"channel": {"support": "clamped-clamped"}}),
    "unequal-angles": ([(5.0, 0.3, 0.7), (-1.0, 0.3, 0.5)],
                       {"physics": {"wetting": {"name": "unequal-angles", "theta_minus": 30.0, "theta_plus": 40.0,
                                                "theta_ref": 35.0}}}),
}


@pytest.fixture(scope="module")
def layouts():
    """name -> the states of its runs grouped by layout: a list of (systems, t, y) groups."""
    out = {}
    for name, (cases, extra) in CHANNELS.items():
        groups = {}
        for case in cases:
            for system, t, y in _run_states(*case, **extra):
                groups.setdefault(system.batch_layout(), []).append((system, t, y))
        assert None not in groups, name  # these models all have a layout
        out[name] = [([s for s, _, _ in g], np.array([t for _, t, _ in g]), np.array([y for _, _, y in g]))
                     for g in groups.values()]
    return out


def _close(batched, looped, degree):
    """Equal to ROUND_OFF * degree of the largest entry of ``looped``."""
    batched, looped = np.asarray(batched), np.asarray(looped)
    assert batched.shape == looped.shape
    scale = max(np.max(np.abs(looped)), np.finfo(float).tiny)
    assert np.max(np.abs(batched - looped), initial=0.0) <= ROUND_OFF * degree * scale


def _speed_noise(system, mobility, y):
    """(B, 2): the round-off bound of each meniscus speed h^2 p_x / (3 |nu|), 1e-14 (N + 1) of
    the speed with |D| |p| in place of the end derivative D p (module docstring)."""
    N = system.N
    strips = [system.gaps(yk) for yk in y]
    h = np.array([g.ends[::2] for g in strips])
    sizes = np.abs(y[:, : N + 1]) @ np.abs(system.cheb.diff_end.T) / np.array([g.length for g in strips])[:, None]
    return 1e-14 * (N + 1) * mobility[:, None] * h**2 * sizes


def _gaps_close(systems, y):
    """The narrowest gaps equal; their places too, or, where two places tie to round-off (the
    two clamps of a clamped-clamped strip under a drop that widens it), the gap at the batched
    place is the narrowest one."""
    first = systems[0]
    (gap, where), (gap_loop, where_loop) = first.cases_min_gaps(systems, y), BalanceSystem.cases_min_gaps(first, systems, y)
    _close(gap, gap_loop, first.N)
    tolerance = ROUND_OFF * first.N * np.max(np.abs(gap_loop))
    at_batched = np.array([s.profile(yk, np.array([x]))[0] for s, yk, x in zip(systems, y, where)])
    assert np.all((np.abs(where - where_loop) <= tolerance) | (np.abs(at_batched - gap_loop) <= tolerance))


def _speeds_close(systems, t, y):
    first = systems[0]
    noise = _speed_noise(first, np.array([s.mobility for s in systems]), y)
    assert np.all(np.abs(first.cases_speeds(systems, t, y) - BalanceSystem.cases_speeds(first, systems, t, y)) <= noise)


def _stages(y, rng):
    """STAGES states per case near the run's state (a Radau step's stages differ by ~1e-3)."""
    return y[:, None, :] * (1.0 + 1e-3 * rng.standard_normal((y.shape[0], STAGES, y.shape[1])))


@pytest.mark.parametrize("name", list(CHANNELS))
def test_balances_and_jacobians_equal_the_loop(layouts, name, rng):
    for systems, t, y in layouts[name]:
        first = systems[0]
        ys, ts = _stages(y, rng), t[:, None] + 1e-3 * rng.random((len(t), STAGES))
        for batched, looped in zip(first.cases_balances(systems, ts, ys),
                                   BalanceSystem.cases_balances(first, systems, ts, ys)):
            _close(batched, looped, first.N)
        # the complex-step meniscus columns and the analytic pressure columns against balance_jacobian
        for batched, looped in zip(first.cases_jacobians(systems, t, y), BalanceSystem.cases_jacobians(first, systems, t, y)):
            _close(batched, looped, first.N)


@pytest.mark.parametrize("name", list(CHANNELS))
def test_masses_volumes_speeds_gaps_and_holding_equal_the_loop(layouts, name):
    for systems, t, y in layouts[name]:
        first = systems[0]
        _close(first.cases_masses(systems, t, y), BalanceSystem.cases_masses(first, systems, t, y), first.N)
        # masses are holomorphic (complex_step): a complex step in x_- gives their slope in it
        stepped = y.astype(complex)
        stepped[:, first.N + 1] += 1e-30j
        slope = first.cases_masses(systems, t, stepped).imag
        _close(slope, BalanceSystem.cases_masses(first, systems, t, stepped).imag, first.N)
        _close(slope, 1e-30 * BalanceSystem.cases_jacobians(first, systems, t, y)[0][:, :, first.N + 1], first.N)
        _close(first.cases_volumes(systems, y), BalanceSystem.cases_volumes(first, systems, y), first.N)
        _speeds_close(systems, t, y)
        _gaps_close(systems, y)
        # a volume off by 1e-6 (more than a Newton tolerance): one shift puts it back exactly
        volumes = BalanceSystem.cases_volumes(first, systems, y) * (1.0 + 1e-6)
        held = first.cases_holding(systems, t, y, volumes)
        for batched, looped in zip(held, BalanceSystem.cases_holding(first, systems, t, y, volumes)):
            _close(batched, looped, first.N)
        _close(first.cases_volumes(systems, held[0]), volumes, first.N)  # the volume put back: independent of the loop


@pytest.mark.parametrize("name", ["paper-map", "taper-opening", "clamped-clamped"])
def test_the_batched_balances_conserve_volume_and_their_jacobian_is_their_slope(layouts, name):
    """Independent of the single-case code: the tested masses sum to the drop volume and the
    tested fluxes to zero (the L_j sum to one, their slopes to zero: eq. S18 conserves V),
    and the Jacobian is the slope of the balances (central differences in every column)."""
    for systems, t, y in layouts[name]:
        first, N = systems[0], systems[0].N
        phi, _, force = first.cases_balances(systems, t[:, None], y[:, None, :])
        volume = first.cases_volumes(systems, y)
        # a sum of N + 1 terms of the volume's size: round-off ~N eps of it
        assert np.allclose(phi[:, 0, : N + 1].sum(axis=1), volume, rtol=ROUND_OFF * N, atol=0.0)
        flux_size = np.abs(force[:, 0, : N + 1]).max(axis=1)
        assert np.all(np.abs(force[:, 0, : N + 1].sum(axis=1)) <= ROUND_OFF * N * flux_size)
        if N > 24:
            continue  # central differences lose digits to the larger degrees' cancellation
        phi_y, force_y = first.cases_jacobians(systems, t, y)
        step = 1e-6 * np.maximum(np.abs(y), 1.0)
        # central differences: truncation O(step^2) ~ 1e-12 relative (1e-6 of the Jacobian's
        # scale allows it), and the balances' round-off over the step, 1e-12 of their size
        sizes = (np.abs(phi[:, 0]).max(axis=1, keepdims=True), np.abs(force[:, 0]).max(axis=1, keepdims=True))
        for col in range(N + 3):
            plus, minus = y.copy(), y.copy()
            plus[:, col] += step[:, col]
            minus[:, col] -= step[:, col]
            pp, _, fp = first.cases_balances(systems, t[:, None], plus[:, None, :])
            pm, _, fm = first.cases_balances(systems, t[:, None], minus[:, None, :])
            width = (2.0 * step[:, col])[:, None]
            for slope, jacobian, size in (((pp - pm)[:, 0] / width, phi_y[:, :, col], sizes[0]),
                                          ((fp - fm)[:, 0] / width, force_y[:, :, col], sizes[1])):
                tolerance = 1e-6 * np.abs(jacobian).max(axis=1, keepdims=True) + 1e-12 * size / width
                assert np.all(np.abs(slope - jacobian) <= tolerance), (name, col)


def _estimate_tolerances(systems, y, rates, gaps, decay):
    """How far round-off lets two evaluations of the estimate differ, per case, for (rates,
    gap, decay). The decay q is a ratio of the pressure's smallest Chebyshev coefficients,
    which carry the absolute round-off of the largest (measured 6e-16 of it; 1e-14 here);
    the rates are a difference of speeds at degrees N and N - 4 (:func:`_speed_noise` each),
    the gap one of narrowest gaps (ROUND_OFF N each)."""
    first = systems[0]
    N = first.N
    a = np.abs(y[:, : N + 1] @ first.cheb._coeffs.T)
    envelope = np.maximum.accumulate(a[:, ::-1], axis=1)[:, ::-1]
    noise = 1e-14 * envelope[:, 0]
    q = np.minimum(0.9, envelope[:, N] / np.maximum(envelope[:, N - 4], noise))
    q_rel = noise / envelope[:, N] + noise / envelope[:, N - 4]  # the relative round-off of q
    factor, factor_rel = q / (1.0 - q), q_rel / (1.0 - q)  # q / (1 - q) and its relative round-off
    lower = first._companion(N - 4)
    y_low = np.array([first._carried(yk, N - 4) for yk in y])
    mobility = np.array([s.mobility for s in systems])
    speeds = np.abs(BalanceSystem.cases_speeds(first, systems, np.zeros(len(y)), y)).max(axis=1)
    speed_noise = (_speed_noise(first, mobility, y) + _speed_noise(lower, mobility, y_low)).max(axis=1) / speeds
    return (rates * factor_rel + factor * speed_noise, gaps * factor_rel + factor * 2.0 * ROUND_OFF * N,
            decay * q_rel / 4.0 + ROUND_OFF)


@pytest.mark.parametrize("name", list(CHANNELS))
def test_spatial_errors_equal_the_loop(layouts, name):
    """The estimate of every case, its plateau test, companion degree and decay cap included."""
    for systems, t, y in layouts[name]:
        first = systems[0]
        rates, gaps, decay, made = first.cases_spatial_errors(systems, t, y)
        loop = Resolvable.cases_spatial_errors(first, systems, t, y)
        assert np.array_equal(made, loop[3])
        tolerances = _estimate_tolerances(systems, y, *loop[:3])
        for batched, looped, tolerance in zip((rates, gaps, decay), loop[:3], tolerances):
            assert np.all(np.abs(batched[made] - looped[made]) <= tolerance[made])
            assert np.all(np.isnan(batched[~made]))


def test_the_layout_groups_what_shares_every_fixed_map(layouts):
    """Cases of one degree, support and kinds of geometry and wetting law share a layout
    whatever their nu, drop and plugin parameters; a different degree, support or kind of
    plugin is another layout."""
    keys = {name: [g[0][0].batch_layout() for g in groups] for name, groups in layouts.items()}
    assert len(keys["paper-map"]) >= 2  # error control chose several degrees
    assert set(keys["taper-opening"]) & set(keys["taper-closing"])  # two slopes, one layout at a degree both reach
    every = [k for name, ks in keys.items() if name != "taper-closing" for k in ks]
    assert len(set(every)) == len(every)
    assert len({s.model.bendability for s in layouts["paper-map"][0][0]}) >= 2  # nu varies inside a layout


def _system(scene) -> SpectralPressureSystem:
    return build_system(scene, build_model(scene))


class _OneNuAtATime(EqualAngles):
    """The paper's law as a law whose pressures take one nu for all rows (not batched)."""

    name = "one-nu-at-a-time"
    batched = False

    def pressures(self, side, t, x, h, h_x, bendability, mode=None):
        assert isinstance(bendability, float)  # one float, as the law declares
        return super().pressures(side, t, x, h, h_x, bendability, mode)


def test_a_law_that_takes_one_nu_is_called_case_by_case(rng):
    """Such a law has no layout, and the vectorised evaluations still call it with each
    case's own nu (the law refuses an array)."""
    systems = []
    for nu in (5.0, -1.0, 20.0):
        base = _system(_scene(nu, 0.3, 0.7))
        systems.append(SpectralPressureSystem(dataclasses.replace(base.model, wetting=_OneNuAtATime()), base.N))
    assert systems[0].batch_layout() is None
    t = np.zeros(3)
    y = np.array([s.y0 for s in systems]) * (1.0 + 1e-3 * rng.standard_normal((3, systems[0].N + 3)))
    ys, ts = _stages(y, rng), np.zeros((3, STAGES))
    first = systems[0]
    for batched, looped in zip(first.cases_balances(systems, ts, ys), BalanceSystem.cases_balances(first, systems, ts, ys)):
        _close(batched, looped, first.N)
    for batched, looped in zip(first.cases_jacobians(systems, t, y), BalanceSystem.cases_jacobians(first, systems, t, y)):
        _close(batched, looped, first.N)


class _OneRowAtATime(LineForce):
    """The line force as an effect that does not declare ``batched``."""

    name = "one-row-at-a-time"
    batched = False


def _unbatched_effect(nu: float) -> SpectralPressureSystem:
    base = _system(_scene(nu, 0.3, 0.7, physics={"effects": [{"name": "line-force", "ratio": 0.01}]}))
    effects = (_OneRowAtATime(base.model.effects[0].params),)
    return SpectralPressureSystem(dataclasses.replace(base.model, effects=effects), base.N)


def _pinning(nu: float) -> SpectralPressureSystem:
    return _system(_scene(nu, 0.3, 0.7, physics={"wetting": {
        "name": "hysteresis", "theta_advancing": 40.0, "theta_receding": 30.0, "theta_ref": 35.0}}))


@pytest.mark.parametrize("make", [_unbatched_effect, _pinning], ids=["effect", "pinning"])
def test_unbatched_effects_and_pinning_laws_are_evaluated_alone(make, rng):
    """An effect that does not declare ``batched`` and a pinning law: no layout, and the
    ``cases_*`` methods are the loops over the single-case ones."""
    systems = [make(nu) for nu in (5.0, 2.0)]
    first = systems[0]
    assert first.batch_layout() is None
    y = np.array([s.y0 for s in systems])
    ys, ts = _stages(y, rng), np.zeros((2, STAGES))
    for batched, looped in zip(first.cases_balances(systems, ts, ys), [np.array(p) for p in zip(*(
            s.balances(tk, yk) for s, tk, yk in zip(systems, ts, ys)))]):
        np.testing.assert_array_equal(batched, looped)
    gaps = first.cases_min_gaps(systems, y)
    np.testing.assert_array_equal(np.stack(gaps, axis=1), [s.min_gap(yk) for s, yk in zip(systems, y)])


@given(nu=st.floats(1.0, 20.0).flatmap(lambda m: st.sampled_from([m, -m])), volume=st.floats(0.05, 0.5),
       stretch=st.floats(0.0, 0.3), degree=st.sampled_from([8, 12, 16, 24]), seed=st.integers(0, 2**16))
def test_any_physical_state_agrees(nu, volume, stretch, degree, seed):
    """Initial states of random drops, pressures perturbed by a smooth random polynomial and
    the menisci moved, with two other cases of other nu: every evaluation equals the loop."""
    rng = np.random.default_rng(seed)
    x_plus = min(1.0, volume + 0.1 + stretch)
    systems = []
    for k, scale in enumerate((1.0, -0.5, 3.0)):
        data = {"drop": {"volume": volume, "x_plus": x_plus}, "physics": {"bendability": nu * scale},
                "numerics": {"discretiser": {"name": "spectral-pressure", "degree": degree}}}
        systems.append(_system(bf.validate(data)))
    first, N = systems[0], degree
    y = np.array([s.y0 for s in systems])
    z = (1.0 - np.cos(np.pi * np.arange(N + 1) / N)) / 2.0
    y[:, : N + 1] += np.abs(nu) * rng.standard_normal((3, 3)) @ np.vstack([z**0, z, z**2]) * 0.1
    y[:, N + 1] += 0.01 * rng.standard_normal(3)  # x_-(0) >= 0.1: the drop stays off the clamp
    t = np.zeros(3)
    ys, ts = _stages(y, rng), np.zeros((3, STAGES))
    for batched, looped in zip(first.cases_balances(systems, ts, ys), BalanceSystem.cases_balances(first, systems, ts, ys)):
        _close(batched, looped, first.N)
    for batched, looped in zip(first.cases_jacobians(systems, t, y), BalanceSystem.cases_jacobians(first, systems, t, y)):
        _close(batched, looped, first.N)
    _close(first.cases_masses(systems, t, y), BalanceSystem.cases_masses(first, systems, t, y), N)
    _speeds_close(systems, t, y)
    _gaps_close(systems, y)



#: Three cases of one layout, each with its own parameters of the geometry, the law or the
#: effects: the first and the third alike, so their rows form one group (not contiguous) and
#: the second's another. All wetting, as line-force's lambda must share the sign of nu.
OWN_PARAMETERS = {
    "angles": [{"wetting": {"name": "unequal-angles", "theta_minus": a, "theta_plus": b, "theta_ref": 35.0}}
               for a, b in ((30.0, 40.0), (45.0, 25.0), (30.0, 40.0))],
    "tilt": [{"effects": [{"name": "inclination", "bond": bond, "angle": 10.0}]} for bond in (0.2, 0.6, 0.2)],
    "taper": [{"channel": {"geometry": {"name": "linear-taper", "alpha": alpha}}} for alpha in (0.1, -0.2, 0.1)],
    "loss-and-line-force": [{"effects": [{"name": "evaporation", "rate": rate}, {"name": "line-force", "ratio": lam}]}
                            for rate, lam in ((0.1, 0.01), (0.3, 0.03), (0.1, 0.01))],
}


@pytest.mark.parametrize("name", list(OWN_PARAMETERS))
def test_cases_with_their_own_plugin_parameters_share_a_layout_and_equal_the_loop(name):
    """The layout holds the law's and the effects' classes, not their parameters, and each
    row evaluates its own case's plugins: every ``cases_*`` method equals the loop over the
    cases' single-case ones (the kit's check, to 1e-10 of each array's largest entry)."""
    cases = ((5.0, 0.3, 0.7), (8.0, 0.2, 0.6), (3.0, 0.4, 0.75))
    systems = [_system(_scene(nu, volume, x_plus, **({"physics": own} if "channel" not in own else own)))
               for (nu, volume, x_plus), own in zip(cases, OWN_PARAMETERS[name])]
    assert systems[0].batch_layout() is not None
    assert len({s.batch_layout() for s in systems}) == 1
    assert len(RowCases.of(systems).groups) == 2
    check_systems_agree(systems)
