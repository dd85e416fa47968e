"""Trapping by hysteresis: the authors' anchor case, and the quasi-static rest states
checked against the end states of full runs (bendoframe.studies.trapping.quasi_static)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

import bendoframe as bf
from bendoframe.scenes.runner import build_model
from bendoframe.studies.trapping import (
    authors_law,
    authors_scene,
    front_can_rest,
    front_edge_state,
    largest_resting_front,
    rest_state,
    trapped_intervals,
    unit_load_deflection,
)

NU, VOLUME = 2.0, 0.2


def scene(x_plus: float, lam: float = 0.02, t_end: float = 10.0) -> bf.Scene:
    """The authors' drop and law (p_a = -nu / h, p_r = -nu (1 + lambda) / h) at the anchor
    setting, spectral-pressure N = 12, rtol 1e-6."""
    return bf.validate(authors_scene(x_plus, NU, lam, t_end))


@pytest.fixture(scope="module")
def runs() -> dict[float, bf.Result]:
    return {x: bf.run_scene(scene(x)) for x in (0.7, 0.77, 0.85)}


@pytest.fixture(scope="module")
def model():
    return build_model(scene(0.7))


def test_the_authors_anchor_case_traps_where_their_code_does(runs):
    # Their code (under Octave, 50 cells, RelTol = AbsTol = 1e-8) stops at x_+ = 0.703551,
    # x_- = 0.497150 (docs/effects/hysteresis.md). The trapped position moves by
    # < 1e-7 with tolerance and scheme (docs/effects/hysteresis.md), so 1e-5 is the
    # six digits their output gives, with room for their 50-cell error.
    r = runs[0.7]
    assert r.status is bf.Status.PINNED
    assert r.x_plus[-1] == pytest.approx(0.703551, abs=1e-5)
    assert r.x_minus[-1] == pytest.approx(0.49715, abs=1e-5)


def test_the_unit_load_deflection_is_the_cantilevers_greens_function(model):
    # Clamped at 0, free at 1: the deflection under a unit point load at s is
    # x^2 (3 s - x) / 6 (x <= s); integrated over the wetted span it must be W.
    a, b = 0.3, 0.7
    W, w0 = unit_load_deflection(model.conditions, a, b)

    def green(x: float, s: float) -> float:
        return x * x * (3 * s - x) / 6 if x <= s else s * s * (3 * x - s) / 6

    for x in (0.1, 0.3, 0.5, 0.7, 0.9, 1.0):
        exact = quad(lambda s, x=x: green(x, s), a, b, points=[x] if a < x < b else None)[0]
        # quad on a polynomial piecewise: exact to round-off
        assert W(x)[0] == pytest.approx(exact, rel=1e-12, abs=1e-15)
        assert np.all(w0(x) == 0.0)  # homogeneous support: no deflection unloaded


def test_a_rest_state_holds_the_volume(model):
    s = rest_state(model.conditions, model.wetting, NU, VOLUME, 0.45, 0.66)
    W, _ = unit_load_deflection(model.conditions, 0.45, 0.66)
    area = quad(lambda x: 1.0 + s.pressure * W(x)[0], 0.45, 0.66)[0]
    assert area == pytest.approx(VOLUME, rel=1e-12)  # quadrature of a quartic: round-off


def test_the_drop_at_the_clamp_is_the_authors_closed_form(model):
    # With x_- = 0 (h_- = 1 at the clamp), the front at p_a and the rear at p_r give
    # nu = 8 lam / ((1 + lam)^2 V^4) ((3 lam + 5) / (5 lam + 5))^4 and
    # x_+ = 5 V (1 + lam) / (5 + 3 lam) (docs/trapping.md; the authors' Make_figure11 line).
    lam = 0.03
    nu = 8 * lam / ((1 + lam) ** 2 * VOLUME**4) * ((3 * lam + 5) / (5 * lam + 5)) ** 4
    b = 5 * VOLUME * (1 + lam) / (5 + 3 * lam)
    m = build_model(
        bf.validate(
            {
                "drop": {"volume": VOLUME, "x_plus": 0.7},
                "physics": {"bendability": nu, "wetting": authors_law(lam)},
            }
        )
    )
    s = rest_state(m.conditions, m.wetting, nu, VOLUME, 0.0, b)
    # a 4 x 4 solve and closed-form integrals: round-off only
    assert s.pressure == pytest.approx(-nu * (1 + lam), rel=1e-12)
    assert s.margins[2] == pytest.approx(0.0, abs=1e-12)  # the front on p_a
    assert s.margins[1] == pytest.approx(0.0, abs=1e-12)  # the rear on p_r


def test_a_run_that_stops_rests_inside_the_quasi_static_set(runs, model):
    # The run's end state, put through the beam equation alone: its rest pressure lies
    # in both windows, the front on its advancing edge (it stopped as p reached p_a).
    # Slack: the rest event fires at |p_+ - p_-| = 1e-4 |nu|, and N = 12 resolves the gap
    # at the menisci to ~1e-8 (measured margin -9e-9).
    r = runs[0.7]
    s = rest_state(model.conditions, model.wetting, NU, VOLUME, r.x_minus[-1], r.x_plus[-1])
    assert min(s.margins) >= -1e-4 * NU
    assert abs(s.margins[2]) <= 1e-4 * NU
    assert front_can_rest(model.conditions, model.wetting, NU, VOLUME, r.x_plus[-1])


def test_runs_that_escape_never_enter_the_quasi_static_set(runs, model):
    # lambda = 0.02: no rest state has its front beyond x_+* = 0.7501; the runs from
    # 0.77 (still moving at t = 10) and 0.85 (reaches the end) start beyond it, and no
    # configuration on their paths is a rest state.
    edge = largest_resting_front(model.conditions, model.wetting, NU, VOLUME, 0.7, xtol=1e-4)
    assert 0.74 < edge < 0.76
    for x0 in (0.77, 0.85):
        r = runs[x0]
        assert r.status in (bf.Status.REACHED_X1, bf.Status.T_END)
        assert min(r.x_plus) > edge
        for k in range(0, len(r.t), max(1, len(r.t) // 20)):
            s = rest_state(model.conditions, model.wetting, NU, VOLUME, r.x_minus[k], r.x_plus[k])
            assert not s.trapped
    assert runs[0.85].status is bf.Status.REACHED_X1


def test_the_trapped_set_at_a_front_position_is_a_thin_band(model):
    # At x_+ = 0.7 (lambda = 0.02) the rest states span the pressures between the rear's
    # receding edge and the front's advancing edge; the volume then fixes x_- within
    # 3e-5 (a pressure change dp moves x_- by about int W dp / h_-).
    bands = trapped_intervals(
        model.conditions, model.wetting, NU, VOLUME, 0.7, np.linspace(-2.2, -2.0, 41)
    )
    assert len(bands) == 1
    lo, hi = bands[0]
    edge = front_edge_state(model.conditions, model.wetting, NU, VOLUME, 0.7)
    assert hi.pressure == pytest.approx(edge.pressure, rel=1e-9)
    assert abs(lo.margins[1]) < 1e-9  # the low end: the rear on its receding edge
    assert 0.0 < hi.x_minus - lo.x_minus < 1e-4


@pytest.mark.slow
def test_the_quick_trapping_figure(tmp_path):
    # Two drops at lambda = 0.02, nu = 2: from 0.7 trapped below x_+*, from 0.85 escaped.
    from bendoframe.studies.figures import FIGURES, Settings

    made = FIGURES["trapping"](tmp_path, Settings(quick=True, jobs=1, progress=False))
    assert made.png.exists() and made.data.exists()
    table = made.table.set_index("x_plus0")
    assert table.loc[0.7, "status"] == "pinned" and table.loc[0.85, "status"] == "reached_x1"
    star = made.extra["escape"]["x_plus_star"].iloc[0]
    assert table.loc[0.7, "x_plus_final"] <= star < 0.85  # x_+* to xtol 1e-3 in quick
