"""The speed panel on the scale of the motion: the bulk of the run sets it, and a spike that
runs off it (the start's relaxation, the drop's dash out of the channel) is marked with its peak."""

from __future__ import annotations

import numpy as np
import pytest

import bendoframe as bf
from bendoframe.results.plots.run_figure import draw
from bendoframe.results.plots.speed_scale import band, excursions

LAB = {"youngs_modulus": 63e9, "strip_thickness": 180e-6, "wall_separation": 430e-6, "length": 27e-3,
       "width": 5e-3, "viscosity": 0.048, "surface_tension": 0.022, "contact_angle": 0.0, "drop_volume": 5.0}


@pytest.fixture(scope="module")
def dash() -> bf.Result:
    """A 5 uL drop in the SLIPS channel: it creeps at 0.2-0.6 mm/s for 15 s, then leaves at 7 mm/s."""
    return bf.run({"laboratory": LAB, "drop": {"x_plus": 0.7}})


def marks(ax) -> dict[str, tuple[float, float]]:
    """Each off-scale mark's text and the point its arrow shows (time, axes fraction)."""
    return {a.get_text(): a.xy for a in ax.texts if a.arrow_patch is not None}


def test_the_bulk_of_the_run_sets_the_scale_however_many_steps_a_spike_takes():
    # 1 over the run; 1000 for its last 2 %, in as many steps as the rest of the run
    t = np.concatenate([np.linspace(0.0, 0.98, 100), np.linspace(0.98, 1.0, 101)[1:]])
    v = np.where(t > 0.98, 1000.0, 1.0 + 0.5 * t)
    low, high = band([(t, v)])
    assert low < 1.0 and 1.5 < high < 3.0  # 5th to 95th percentile in time, widened by its width
    ((t_peak, peak),) = excursions([(t, v)], low, high)
    assert peak == 1000.0 and t_peak > 0.98
    assert band([(t, np.zeros_like(t))]) is None  # nothing moves: no scale to take


def test_a_laboratory_run_shows_the_creep_and_marks_the_dash_and_the_start(dash):
    assert dash.status is bf.Status.REACHED_X1
    mm_s = 27.0 / dash.derived["capillary_time_s"]
    back, front = (v * mm_s for v in dash.speeds())
    speed = draw(dash).axes[1]
    assert speed.get_ylabel() == "speed (mm/s)"
    low, high = speed.get_ylim()
    bulk = (dash.t > 0.05 * dash.t[-1]) & (dash.t < 0.85 * dash.t[-1])
    assert low < min(back[bulk].min(), front[bulk].min()) and high > max(back[bulk].max(), front[bulk].max())
    assert high < 0.2 * front[-1]  # the dash to 7 mm/s does not flatten the creep
    shown = marks(speed)
    late = dash.t > 0.5 * dash.t[-1]
    k = int(np.argmax(front[late]))  # the dash's peak, 7.21 mm/s just before the end
    t_s = dash.t[late][k] * dash.derived["capillary_time_s"]
    assert shown[f"{front[late][k]:.3g} mm/s"] == (pytest.approx(t_s), 1.0)
    assert shown[f"{front[0]:.3g} mm/s"] == (0.0, 1.0)  # the start, 1.57e+03 mm/s, at the top
    assert shown[f"{back[0]:.3g} mm/s"] == (0.0, 0.0)  # and the rear's, at the bottom


def test_a_dimensionless_run_marks_its_start_in_its_own_units():
    run = bf.run({"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}})
    speed = draw(run).axes[1]
    back, front = run.speeds()
    assert speed.get_ylabel() == r"speed ($L/\tau_c$)"
    assert speed.get_ylim()[1] > front[-1]  # the drop's own speeding up to x = 1 stays on the axis
    assert marks(speed)[rf"{front[0]:.3g} $L/\tau_c$"] == (0.0, 1.0)
    assert marks(speed)[rf"{back[0]:.3g} $L/\tau_c$"] == (0.0, 0.0)
