"""The built-in observers, against what the run itself records and against symmetry.

An observer sees every accepted step, so what it reports must be what the run's own record
says at those steps: the largest deflection is read from the same wall the result keeps, and
the centre of mass of a drop that cannot move (rigid walls) or that a mirror-symmetric
channel holds in place (clamped at both ends, centred) stays where it started.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

import bendoframe as bf

FAST = {"discretiser": {"name": "spectral-pressure", "degree": 8}, "rtol": 1e-6, "atol": 1e-9}


def run(observers, nu=5.0, volume=0.3, x_plus=0.7, support="clamped-free", t_end=100.0):
    return bf.run({
        "channel": {"support": support}, "drop": {"volume": volume, "x_plus": x_plus},
        "physics": {"bendability": nu}, "numerics": FAST,
        "run": {"t_end": t_end, "observers": observers, "profiles": 8},
    })


def test_the_largest_deflection_is_the_free_ends_at_the_end_for_a_wetting_drop():
    """A wetting drop closes the channel most at the free end, and most at the end of the run
    (the drop is longest and nearest the end then): the observer's value is the kept final
    profile's deflection at x = 1, the same evaluation."""
    result = run(["max-deflection"])
    found = result.observers["max-deflection"]
    assert found["x"] == 1.0 and found["t"] == result.t[-1]
    assert found["deflection"] == pytest.approx(result.profile_h[-1][-1] - 1.0, abs=1e-14)
    assert found["deflection"] < 0.0  # wetting: the walls close


def test_a_non_wetting_drop_opens_the_channel():
    result = run([{"name": "max-deflection", "points": 101}], nu=-5.0, volume=0.2, x_plus=0.6)
    assert result.observers["max-deflection"]["deflection"] > 0.0


def test_the_centre_of_mass_of_a_drop_between_rigid_walls_is_its_midpoint():
    """nu = 0: no pressure, h = 1 on the drop, so x_c = (x_- + x_+) / 2 = 0.55 exactly (to the
    quadrature's round-off)."""
    result = run(["centre-of-mass"], nu=0.0)
    path = result.observers["centre-of-mass"]
    assert np.allclose(path["x_c"], 0.55, rtol=0.0, atol=1e-15)
    assert len(path["t"]) == len(result.t)  # every recorded state: the start and each step


def test_a_centred_drop_on_a_doubly_clamped_strip_keeps_its_centre_of_mass():
    """Mirror symmetry about x = 1/2 holds the centred drop in place: its centre of mass stays
    at 1/2 to the integrator's round-off, while a drop off centre drifts toward it."""
    centred = run(["centre-of-mass"], volume=0.2, x_plus=0.6, support="clamped-clamped", t_end=10.0)
    assert np.allclose(centred.observers["centre-of-mass"]["x_c"], 0.5, rtol=0.0, atol=1e-9)
    off = run(["centre-of-mass"], volume=0.2, x_plus=0.8, support="clamped-clamped", t_end=10.0)
    drift = off.observers["centre-of-mass"]
    assert drift["x_c"][0] > drift["x_c"][-1] > 0.5  # toward the centre, not past it


def test_observers_do_not_change_the_run_and_their_values_are_saved(tmp_path):
    plain = run([])
    watched = run(["max-deflection", "centre-of-mass"])
    np.testing.assert_array_equal(plain.t, watched.t)
    np.testing.assert_array_equal(plain.x_plus, watched.x_plus)
    saved = bf.Result.load(watched.save(tmp_path / "r.npz"))
    assert saved.observers == json.loads(json.dumps(watched.observers))
    assert set(watched.summary()["observers"]) == {"max-deflection", "centre-of-mass"}


def test_an_observer_named_twice_or_unknown_is_a_scene_error():
    with pytest.raises(bf.SceneError, match="run.observers"):
        run(["max-deflection", "max-deflection"])
    with pytest.raises(bf.SceneError, match="run.observers"):
        run(["no-such-observer"])
