"""Trains of drops in the full model (the spectral-pressure scheme), against what is known
independently of it: the K-drop small-drop asymptote (docs/trains-model.md, integrated on its
own in :mod:`trains`), the mirror symmetry of a doubly clamped strip, and the direction a
clamped/free strip sends every drop."""

from __future__ import annotations

import json

import numpy as np
import pytest
from bendoframe_plugins.clamped_clamped import ClampedClamped
from bendoframe_plugins.clamped_free import ClampedFree
from bendoframe_plugins.spectral_pressure import SpectralPressure
from hypothesis import given, note
from hypothesis import strategies as st
from strategies import SIMULATIONS
from trains import asymptote, events, run_train, train_model

from bendoframe.interfaces import Status

SUPPORTS = {"clamped-free": ClampedFree(), "clamped-clamped": ClampedClamped()}


def _full(support, drops, nu, degree=12, rtol=1e-8, **settings):
    system = SpectralPressure(SpectralPressure.Params(degree=degree)).build(train_model(support, drops, nu))
    return run_train(system, rtol=rtol, **settings)


def _times(traj) -> np.ndarray:
    """The run's merges and departures, and its end (the last drop leaving, or the merge it
    rests after)."""
    return np.array([t for *_, t in events(traj)] + ([traj.t[-1]] if traj.status is Status.REACHED_X1 else []))


# -- the small-drop asymptote --------------------------------------------------------------

#: (support, the drops' fronts, their volumes in units of V, the window the orders must fall in):
#: two drops that leave a free strip one after the other, three that do, two that meet between
#: clamps. Measured orders at the scales below, V = 0.02 -> 0.01 and 0.01 -> 0.005: free strip
#: 0.93-1.09 and 0.97-1.05, both signs of nu, so 1 +- 0.2 and, for the finer pair, 1 +- 0.1.
#: Between clamps the drops approach the centre exponentially, with the decay time 48/(|nu| V),
#: so the merge time grows like ln(1/V) / V and its O(V) difference carries a slowly varying
#: logarithm: e / V drifts by ~0.03 per halving (measured e / V = -0.32, -0.30, -0.27, -0.24
#: at V = 0.02 .. 0.0025 for nu = -5) and the orders are 0.98-1.16 (measured down to V =
#: 0.0025): 0.9 to 1.25.
TRAINS = [("clamped-free", (0.4, 0.7), (1.0, 1.0), (0.9, 1.1)),
          ("clamped-free", (0.3, 0.55, 0.8), (1.0, 0.5, 1.0), (0.9, 1.1)),
          ("clamped-clamped", (0.3, 0.85), (1.0, 1.0), (0.9, 1.25))]
#: The drops' scale V, halved twice: small enough that the first-order term dominates (for
#: nu > 0 on the free strip the O(V) term is small and the O(V^2) one still shows at V = 0.05).
SCALES = (0.02, 0.01, 0.005)


@pytest.mark.parametrize("nu", [5.0, -5.0])
@pytest.mark.parametrize(("support", "fronts", "sizes", "window"), TRAINS,
                         ids=[f"{s}-{len(f)}" for s, f, *_ in TRAINS])
def test_the_full_model_tends_to_the_asymptote_at_first_order(support, fronts, sizes, window, nu):
    """Every event time's relative difference from the asymptote halves as every V_j halves.

    The asymptote neglects O(V) (a drop's load at its front rather than spread over it, its
    pressure -nu/h taken as -nu): the differences are first order in V, and their ratio over a
    halving tends to 2 (the orders' windows are at :data:`TRAINS`). The full model's own error
    (degree 12, rtol 1e-8: ~1e-8 relative) is far below the differences (1e-3 to 9e-2)."""
    errors = []
    for scale in SCALES:
        drops = [(scale * s, x) for s, x in zip(sizes, fronts)]
        traj = _full(SUPPORTS[support], drops, nu)
        small = asymptote(SUPPORTS[support].conditions(), drops, nu, t_end=1.5 * traj.t[-1], rtol=1e-10)
        full, law = _times(traj), np.array([t for *_, t in small.events])[: len(_times(traj))]
        assert [k for k, *_ in events(traj)] == [k for k, *_ in small.events][: len(events(traj))]
        assert full.size >= len(fronts) - 1  # every merge or departure the asymptote has but the last
        errors.append(np.abs(full / law - 1.0))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    seen = f"relative differences {np.array(errors).tolist()}, orders {orders.tolist()}"
    assert np.all((orders > 0.8) & (orders < 1.25)), seen
    assert np.all((orders[-1] > window[0]) & (orders[-1] < window[1])), seen


# -- a doubly clamped strip: mirror symmetry -------------------------------------------------

#: The mirror image of the drops' path about x = 1/2 differs from it by this much at most. The
#: discrete problem is mirror-symmetric (Gauss-Lobatto nodes and Gauss points symmetric on each
#: drop), but its state is not ordered symmetrically: drop 1's nodes run from its rear, those of
#: its mirror image, drop 2, from its front, and the strip is carried from x = 0 to x = 1, so
#: the same sums are taken in other orders and round-off breaks the symmetry. The flattest
#: start is a least-squares fit whose nearly-null pressure modes (which move no liquid) are
#: fixed by that round-off: they differ between the drops by up to 6e-6 (measured), but the
#: menisci, which only the masses move, stay mirrored to 6e-13 .. 1.5e-12 (measured over
#: nu = +-5, degree 12 and 16 and the default): eps = 2.2e-16 amplified by the Newton matrices'
#: conditioning and summed over the run's 40-450 steps. 1e-10 is that level with a margin of 60.
MIRROR = 1e-10


@pytest.mark.parametrize("nu", [5.0, -5.0])
@pytest.mark.parametrize("degree", [12, None], ids=["degree-12", "default"])
def test_mirrored_drops_between_clamps_stay_mirrored_and_merge_at_the_centre(nu, degree):
    drops = [(0.15, 0.3), (0.15, 0.85)]  # [0.15, 0.3] and its mirror image [0.7, 0.85]
    traj = _full(ClampedClamped(), drops, nu, degree=degree, rtol=1e-8 if degree else 1e-5,
                 accuracy=None if degree else 1e-6)
    rear, front = traj.drop_x_minus, traj.drop_x_plus
    both = np.isfinite(front[:, 1])
    assert np.max(np.abs(rear[both, 0] + front[both, 1] - 1.0)) < MIRROR
    assert np.max(np.abs(front[both, 0] + rear[both, 1] - 1.0)) < MIRROR
    ((kind, merged, _),) = events(traj)
    assert (kind, merged) == ("merged", (0, 1))
    # where they meet: the rear drop's front, which the mirror keeps at 1 - (the front drop's rear)
    assert abs(front[both, 0][-1] - 0.5) < MIRROR
    # the merged drop is its own mirror image, so it does not move: it rests at the centre
    assert traj.status is Status.EQUILIBRIUM
    one = ~both
    assert np.max(np.abs(0.5 * (rear[one, 0] + front[one, 0]) - 0.5)) < MIRROR


# -- a clamped/free strip sends every drop to its free end ----------------------------------

#: Where the order of the menisci is checked: at a merge the two menisci meet, located to
#: 1e-14 in time at an O(1) closing speed; 1e-12 leaves a margin of 100.
TOUCHING = 1e-12


@st.composite
def free_strip_trains(draw):
    """2-4 drops on the paper's clamped/free strip: sizes, dry gaps between them (some that
    close) and the bendability drawn, the train within 0.05 < x < 0.95."""
    k = draw(st.integers(2, 4))
    sizes = draw(st.lists(st.floats(0.03, 0.15), min_size=k, max_size=k))
    gaps = draw(st.lists(st.floats(0.01, 0.2), min_size=k, max_size=k))
    nu = draw(st.floats(1.0, 10.0)) * draw(st.sampled_from([1.0, -1.0]))
    drops, x = [], 0.05 + gaps[0]
    for j, size in enumerate(sizes):
        x += size
        drops.append((size, x))
        x += gaps[j + 1] if j + 1 < k else 0.0
    return drops, nu


@SIMULATIONS
@given(free_strip_trains())
def test_every_drop_moves_toward_the_free_end_and_none_overtakes_another(train):
    """On a clamped/free strip every drop climbs toward the free end, for both signs of nu (the
    small-drop drift does not depend on the sign, docs/trains-model.md): over its life each
    drop's centre moves toward x = 1. (Not at every step: in the layer after the flat start,
    and after a drop leaves and the strip springs back, a rear meniscus steps back by up to
    4e-3, measured.) Drops may meet and merge, but none passes another: the menisci never
    change their order along the strip."""
    drops, nu = train
    if drops[-1][1] > 0.95:
        return
    note(f"drops {json.dumps(drops)}, nu {nu}")
    traj = _full(ClampedFree(), drops, nu, rtol=1e-6)
    note(f"ended {traj.status.value}, events {events(traj)}")
    assert traj.status in (Status.REACHED_X1, Status.WALLS_TOUCH)
    rear, front = traj.drop_x_minus, traj.drop_x_plus
    for i in range(traj.t.size):
        alive = np.isfinite(front[i])
        menisci = np.column_stack([rear[i, alive], front[i, alive]]).ravel()
        assert np.all(np.diff(menisci) > -TOUCHING), f"the menisci out of order at t = {traj.t[i]}: {menisci}"
    centre = 0.5 * (rear + front)
    for j in range(len(drops)):
        life = centre[np.isfinite(centre[:, j]), j]
        assert life[-1] > life[0], f"drop {j} moved toward the clamp: from {life[0]} to {life[-1]}"
