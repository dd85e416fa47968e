"""Convergence studies: Richardson extrapolation, the observed order of the finite-volume
scheme, the ``bendoframe convergence`` command, and the record of failed settings."""

from __future__ import annotations

import csv
import importlib.util
import json
import math

import numpy as np
import pytest
from bendoframe_plugins.finite_volume import FiniteVolume
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from paths import DOCS, EXAMPLES

import bendoframe as bf
from bendoframe import cli
from bendoframe.host.manager import collect, new_manager
from bendoframe.interfaces.hookspecs import hookimpl
from bendoframe.studies.convergence import (
    observed_order,
    parse_quantity,
    richardson,
    significant_digits,
    study,
)
from bendoframe.studies.convergence.reference import choose_reference
from bendoframe.studies.convergence.settings import Setting, discretiser_label, parse_discretiser
from bendoframe.studies.convergence.table import Row

REFERENCE = EXAMPLES / "reference_finite_volume.toml"  # an algebraic scheme
DOCS_FIGURES = DOCS / "figures"

# The supplement's scheme is second order in dz = 1/n: centred second-order stencils for
# every face derivative and a second-order one-sided U in the kinematic condition
# (section "Numerical solution"). That is the order every refinement below must show.
FORMAL_ORDER = 2.0
CONTINUUM_T07 = 0.9720733  # the reference's t_0.7: spectral-pressure, converged in degree and tolerance


# -- Richardson extrapolation: exact on sequences of known order --------------------------

spacing_ratios = st.floats(1.3, 4.0)


@settings(deadline=None, max_examples=200)
@given(
    exact=st.floats(-10.0, 10.0),
    C=st.floats(0.01, 10.0) | st.floats(-10.0, -0.01),
    p=st.floats(0.5, 6.0),
    h1=st.floats(0.01, 0.5),
    r1=spacing_ratios,
    r2=spacing_ratios,
)
def test_richardson_recovers_order_and_limit_of_an_exact_power_law(exact, C, p, h1, r1, r2):
    # q(h) = q* + C h^p exactly, on spacings that need not be geometric
    h = [h1, h1 / r1, h1 / (r1 * r2)]
    q = [exact + C * hk**p for hk in h]
    # the finest difference must stand well above the round-off of q* (1e-16 |q*|) for
    # the order to be determined at all; 1e-7 leaves round-off a 1e-9 effect on p
    assume(abs(q[1] - q[2]) > 1e-7 * max(1.0, abs(exact)))
    est = richardson(h, q)
    # round-off in the differences, ~1e-16 / 1e-7, is amplified by 1/log(r) <= 4: 1e-8 is safe
    assert est.order == pytest.approx(p, rel=1e-7)
    assert est.limit == pytest.approx(exact, abs=1e-8 * max(1.0, abs(exact)))
    assert est.monotone


def test_richardson_is_exact_for_vectors_and_with_an_assumed_order():
    x = np.linspace(0.0, 1.0, 7)
    exact, shape = np.cos(x), 1.0 + x**2
    h = [0.2, 0.1, 0.05, 0.025]
    q = [exact + 0.3 * hk**2.5 * shape for hk in h]
    est = richardson(h, q)
    assert est.order == pytest.approx(2.5, rel=1e-10)  # the shape is common: norms scale exactly
    np.testing.assert_allclose(est.limit, exact, atol=1e-13)
    # with four levels the uncertainty compares two extrapolations: both exact here
    assert est.uncertainty < 1e-12
    assumed = richardson(h[-2:], q[-2:], order=2.5)
    np.testing.assert_allclose(assumed.limit, exact, atol=1e-13)
    assert assumed.observed is None  # two levels cannot show an order


def test_an_assumed_order_still_reports_the_observed_one():
    h = [0.1, 0.05, 0.025]
    q = [1.0 + 0.4 * hk**2 + 3.0 * hk**3 for hk in h]  # order 2 with a cubic term
    est = richardson(h, q, order=2.0)
    assert est.order == 2.0
    # the cubic term lifts the observed order above 2 on these coarse levels
    assert 2.0 < est.observed < 2.5
    # order-2 extrapolation from h2 = 2 h3 removes 0.4 h^2 exactly and leaves, of 3 h^3,
    # 3 (h3^3 + (h3^3 - h2^3) / 3) = -4 h3^3
    assert est.limit == pytest.approx(1.0 - 4.0 * 0.025**3, abs=1e-14)
    # its uncertainty (the change when the finest level is dropped) bounds the true error
    assert est.uncertainty > abs(est.limit - 1.0)


def test_a_sequence_that_does_not_converge_has_no_order():
    diverging = richardson([0.1, 0.05, 0.025], [1.0, 1.1, 1.4])
    assert diverging.order is None and diverging.limit is None
    assert "not converging" in diverging.reason
    flat = richardson([0.1, 0.05, 0.025], [2.0, 2.0, 2.0])
    assert flat.order is None and "same value" in flat.reason
    assert richardson([0.1, 0.05], [1.0, 1.1]).reason == "needs 3 levels, got 2"
    with pytest.raises(ValueError, match="decrease"):
        observed_order([0.1, 0.1, 0.05], [1.0, 1.1, 1.2])


def test_significant_digits_counts_half_a_unit_in_the_last_place():
    assert significant_digits(0.5e-4, 0.9722) == pytest.approx(4.0)  # 0.9722 +- 0.00005
    assert significant_digits(0.5e-6, 972.2) == pytest.approx(9.0)
    assert significant_digits(0.0, 1.0) == math.inf


# -- the reference scene ----------------------------------------------------------------


@pytest.fixture(scope="module")
def reference_study():
    # rtol = 1e-6 keeps the integrator's error out of the spatial one: at 20 cells it moves
    # t_0.7 by ~3e-5 (checked below against rtol = 1e-8), against a change of ~6e-4 from
    # 40 to 80 cells. Tighter tolerances at 80 cells cost minutes (see docs/accuracy.md).
    return study(bf.load_scene(REFERENCE), resolutions=[20, 40, 80], rtols=[1e-6], progress=False)


def test_observed_spatial_order_of_t07_is_two(reference_study):
    table = reference_study
    assert [r.status for r in table.rows] == ["ok"] * 3
    # The scheme's formal order is 2 (centred stencils): the observed order of t_0.7 is close.
    # The integrator's error (<= ~3e-5 per run, below) perturbs the finest difference
    # (~6e-4) by up to ~10 %, i.e. the order by up to log2(1.1) ~ 0.14: hence 0.15.
    assert table.observed_order == pytest.approx(FORMAL_ORDER, abs=0.15)
    # the errors fall with the order: each doubling divides the error by about 2^p
    errors = [r.error for r in table.rows]
    assert errors[0] > errors[1] > errors[2]
    # the extrapolated t_0.7 is below every computed value (they converge from above) and
    # within the 100-cell run's distance of it (t_0.7 = 0.9722 at 100 cells)
    values = [r.value for r in table.rows]
    assert table.reference.limit < min(values)
    assert table.reference.limit == pytest.approx(0.9722, abs=5e-4)


def test_rtol_1e6_does_not_pollute_the_spatial_error(reference_study):
    coarse = reference_study.rows[0]
    tight = bf.run_scene(bf.load_scene(REFERENCE, ["numerics.discretiser.cells=20", "numerics.rtol=1e-8",
                                                   "numerics.atol=1e-11"]))
    temporal = abs(coarse.value - tight.t_X(0.7))
    finest_difference = abs(reference_study.rows[1].value - reference_study.rows[2].value)
    # the budget used in the order test above: under 10 % of the finest spatial difference
    assert temporal < 0.1 * finest_difference


@pytest.mark.slow
def test_the_error_at_finer_cells_falls_at_the_formal_order():
    # with q = q* + C h^2 the error at 100 cells is (80/100)^2 of the error at 80 cells, both
    # against the continuum limit (spectral-pressure, independent of this scheme): the
    # three-level limit of 20/40/80 cells is itself ~1e-4 low, pulled by the n^-3 and n^-4
    # terms those coarse levels still carry (docs/accuracy.md), so it cannot serve here.
    # (Not much finer: from ~140 cells round-off spoils t_0.7, see docs/accuracy.md.)
    finer = study(bf.load_scene(REFERENCE), resolutions=[80, 100], rtols=[1e-6], progress=False,
                  reference=CONTINUUM_T07)
    at_80, at_100 = (row.error for row in finer.rows)
    # each run carries a temporal error of up to ~3e-5 (see the rtol test above); the n^-3
    # term moves the ratio by ~1e-5 (measured 1.10e-4 against the predicted 0.99e-4)
    assert at_100 == pytest.approx(at_80 * (80 / 100) ** FORMAL_ORDER, abs=4e-5)


def test_roundoff_in_the_front_speed_grows_like_a_high_power_of_the_cells():
    # docs/accuracy.md: rounding the state at machine precision changes dx_+/dt by an
    # amount that grows like n^5, the fifth difference's response to the cells' own
    # rounding, the ceiling on the useful cell count
    spec = importlib.util.spec_from_file_location("roundoff_noise", DOCS_FIGURES / "roundoff_noise.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    rng = np.random.default_rng(7)
    noise = [script.front_speed_noise(n, rng)["noise"] for n in (20, 40, 80)]
    growth = np.log2(np.array(noise[1:]) / np.array(noise[:-1]))
    # the fifth power (the flux's fifth difference); the spread of a 20-sample noise
    # estimate moves each exponent by ~0.3 (measured 4.8 and 5.3). An evaluation that adds
    # rounding of its own grows faster: the weighted-sum fifth difference measured 6.0-6.3.
    assert np.all((growth > 4.4) & (growth < 5.7)), growth


@pytest.mark.parametrize(
    ("quantity", "overrides"),
    [
        ("wall_shape:0.2", []),  # the whole profile, in the max norm
        ("x_plus_final", ["run.t_end=0.3"]),  # the run ends at t_end, mid-channel
        ("touch_time", ["run.touch_gap=0.95"]),  # the gap first closes to 95 % (t ~ 6e-4)
    ],
)
def test_every_quantity_converges_at_second_order(quantity, overrides):
    table = study(bf.load_scene(REFERENCE, overrides), resolutions=[10, 20, 40], rtols=[1e-6],
                  quantity=quantity, progress=False)
    assert [r.status for r in table.rows] == ["ok"] * 3
    # 10 cells are not far into the asymptotic range; measured orders are 2.00-2.32 (the
    # wall shape's 2.32: the one-sided meniscus values' n^-3 term is still large at 10 cells)
    assert table.observed_order == pytest.approx(FORMAL_ORDER, abs=0.4)


def test_wall_shape_is_a_profile_and_its_table_shows_the_narrowest_gap():
    table = study(bf.load_scene(REFERENCE), resolutions=[10, 20, 40], rtols=[1e-5], progress=False,
                  quantity="wall_shape:0.1")
    row = table.rows[-1]
    assert row.value.shape == (201,)  # run.profile_points
    assert row.summary == pytest.approx(row.value.min())
    # the clamp holds h = 1 at x = 0: imposed through the ghost points, it holds to the
    # round-off of their solve (~1e-11 at 40 cells), far below the discretisation error
    assert row.value[0] == pytest.approx(1.0, abs=1e-9)


def test_quantities_parse_and_refuse_bad_specs():
    assert parse_quantity("t_X:0.7").label == "t_0.7"
    assert parse_quantity("wall_shape:2").T == 2.0
    for bad, message in [("t_X:1.5", "0 < X < 1"), ("wall_shape:-1", "T > 0"),
                         ("t_X:abc", "not a number"), ("speed", "unknown quantity"),
                         ("touch_time:3", "unknown quantity")]:
        with pytest.raises(ValueError, match=message):
            parse_quantity(bad)


def test_quantity_undefined_is_recorded_not_raised():
    # the run stops at t_end = 0.05, long before x_+ reaches 1: t_0.7 has no value
    table = study(bf.load_scene(REFERENCE, ["run.t_end=0.05"]), resolutions=[10], rtols=[1e-6], progress=False)
    (row,) = table.rows
    assert row.status == "undefined"
    assert "t_0.7 is undefined" in row.message and "t_end" in row.message
    assert table.reference.limit is None


# -- failures are recorded ---------------------------------------------------------------


class _FailsWhenFine(FiniteVolume):
    """The finite-volume scheme, broken on purpose from 20 cells: NaN rates after t = 0.01."""

    name = "fails-when-fine"

    def build(self, model):
        system = super().build(model)
        if self.params.cells >= 20:
            clean = system.rhs
            system.rhs = lambda t, y: clean(t, y) * (np.nan if np.real(t) > 0.01 else 1.0)
        return system


class _TestPlugin:
    @hookimpl
    def bendoframe_register_discretisers(self, registry):
        registry.add(_FailsWhenFine)


@pytest.fixture(scope="module")
def plugins_with_a_broken_discretiser():
    return collect(new_manager([_TestPlugin()]))


def test_failed_and_invalid_settings_are_recorded_with_why(plugins_with_a_broken_discretiser, tmp_path):
    table = study(
        bf.load_scene(REFERENCE, plugins=plugins_with_a_broken_discretiser), resolutions=[4, 10, 20],
        rtols=[1e-5], discretisers=["fails-when-fine"], plugins=plugins_with_a_broken_discretiser,
        progress=False,
    )
    assert [r.status for r in table.rows] == ["invalid", "ok", "failed"]
    invalid, _, failed = table.rows
    # the scheme's own resolution parameter refuses it, by its name in the scene
    assert "numerics.discretiser.cells" in invalid.message and "greater than or equal to 8" in invalid.message
    assert failed.message  # the integrator's own words
    assert table.omissions == [invalid, failed]
    assert table.reference.limit is None and "got 1" in table.reference.reason
    text = table.format()
    assert "omitted (2 of 3 settings)" in text and "fails-when-fine" in text
    with open(table.to_csv(tmp_path / "c.csv"), newline="") as fh:
        statuses = [rec["status"] for rec in csv.DictReader(fh)]
    assert statuses == ["invalid", "ok", "failed"]
    doc = json.loads((table.to_json(tmp_path / "c.json")).read_text())
    assert [o["status"] for o in doc["omissions"]] == ["invalid", "failed"]


def test_a_run_over_budget_times_out_and_harder_settings_are_skipped():
    table = study(bf.load_scene(REFERENCE), resolutions=[10, 20], rtols=[1e-4, 1e-5], budget_s=1e-9,
                  progress=False)
    assert [r.status for r in table.rows] == ["timeout", "skipped", "skipped", "skipped"]
    assert "budget" in table.rows[0].message and "not run: cells=10" in table.rows[1].message


def test_the_reference_falls_back_to_a_looser_tolerance_whose_fine_runs_succeeded():
    def row(rtol, cells, value=None):
        setting = Setting("fv", "BDF", rtol, 1e-3 * rtol, cells, "cells")
        return Row(setting, "ok", value=value) if value is not None else Row(setting, "failed", "gave up")

    exact, C = 1.0, 0.5
    rows = [row(1e-6, 10, exact + C / 100), row(1e-6, 20, exact + C / 400), row(1e-6, 40),
            *(row(1e-5, n, exact + C / n**2) for n in (10, 20, 40))]
    series, estimate = choose_reference(rows, None, [{"name": "fv"}], ["BDF"], [1e-5, 1e-6])
    assert series == ("fv", "BDF", 1e-5)  # 1e-6 has only two values
    assert estimate.limit == pytest.approx(exact, abs=1e-12)
    assert estimate.order == pytest.approx(2.0, abs=1e-9)


def test_discretiser_specs_with_parameters():
    spec = parse_discretiser("finite-volume:boundary_flux=paper")
    assert spec == {"name": "finite-volume", "boundary_flux": "paper"}
    assert discretiser_label(spec) == "finite-volume[boundary_flux=paper]"
    with pytest.raises(ValueError, match="key=value"):
        parse_discretiser("finite-volume:paper")


def test_bad_study_arguments_name_the_field():
    scene = bf.load_scene(REFERENCE)
    for kwargs, field in [({"rtols": [0.0]}, "rtols"), ({"resolutions": []}, "resolutions"),
                          ({"budget_s": -1.0}, "budget_s"), ({"repeat": 0}, "repeat")]:
        with pytest.raises(ValueError, match=field):
            study(scene, progress=False, **kwargs)


# -- the command line --------------------------------------------------------------------


def test_cli_writes_table_csv_json_and_png(tmp_path, capsys):
    out = tmp_path / "study"
    rc = cli.main(["convergence", str(REFERENCE), "--resolutions", "10,20,40", "--rtol", "1e-5",
                   "--discretisers", "finite-volume,finite-volume:boundary_flux=conservative",
                   "--out", str(out), "--no-progress"])
    printed = capsys.readouterr().out
    assert rc == 0
    assert "observed order" in printed and "work_precision.png" in printed
    with open(out / "convergence.csv", newline="") as fh:
        records = list(csv.DictReader(fh))
    assert len(records) == 6 and {r["status"] for r in records} == {"ok"}
    assert {"resolution", "resolution_name", "rtol", "value", "error", "digits", "wall_s", "steps"} <= set(records[0])
    assert [int(r["resolution"]) for r in records[:3]] == [10, 20, 40]
    assert {r["resolution_name"] for r in records} == {"cells"}  # the scheme's own name
    assert " cells " in printed.splitlines()[1]  # and the table's column is headed by it
    doc = json.loads((out / "convergence.json").read_text())
    assert doc["format"] == "bendoframe-convergence/1"
    # both boundary fluxes are second order (the paper's, the default, leaks volume at O(dz^2) only);
    # rtol = 1e-5 and 10 cells give orders within ~0.35 of 2 (measured 2.33)
    assert [s["discretiser"] for s in doc["series"]] == ["finite-volume", "finite-volume[boundary_flux=conservative]"]
    for s in doc["series"]:
        assert s["order"] == pytest.approx(FORMAL_ORDER, abs=0.45)
    assert [s["resolutions"] for s in doc["series"]] == [[10, 20, 40]] * 2
    assert doc["provenance"]["plugins"]  # which plugins made the numbers
    assert (out / "work_precision.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--resolutions", "10,x"], "comma-separated list of integers"),
        (["--rtol", "2"], "out of range"),
        (["--quantity", "speed"], "unknown quantity"),
        (["--budget", "0"], "must be > 0"),
    ],
)
def test_cli_refuses_bad_arguments(argv, message, capsys):
    with pytest.raises(SystemExit) as exit_:
        cli.main(["convergence", str(REFERENCE), *argv])
    assert exit_.value.code == 2
    assert message in capsys.readouterr().err


def test_a_scheme_without_a_resolution_is_refused_in_one_line(capsys):
    with pytest.raises(ValueError, match="'point-force' has no resolution to refine"):
        study(bf.load_scene(REFERENCE), discretisers=["point-force"], progress=False)
    # the study sets the resolution: a discretiser spec that gives one is refused, not overridden
    with pytest.raises(ValueError, match="sets its cells itself"):
        study(bf.load_scene(REFERENCE), discretisers=["finite-volume:cells=40"], progress=False)
    assert cli.main(["convergence", str(REFERENCE), "--discretisers", "point-force", "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "point-force" in err and len(err.strip().splitlines()) == 1


def test_each_setting_sets_the_schemes_own_resolution_parameter():
    # the scene's own cells (100) are replaced by the setting's, under the scheme's name
    table = study(bf.load_scene(REFERENCE, ["run.t_end=0.05"]), resolutions=[12], rtols=[1e-5],
                  quantity="x_plus_final", progress=False)
    (row,) = table.rows
    assert row.setting.resolution_label == "cells=12" and row.setting.discretiser == "finite-volume"
    assert row.ok and table.scene["numerics"]["discretiser"]["cells"] == 100
    direct = bf.run_scene(bf.load_scene(REFERENCE, ["run.t_end=0.05", "numerics.discretiser.cells=12",
                                                    "numerics.rtol=1e-5", "numerics.atol=1e-7"]))
    assert row.value == direct.x_plus[-1]  # the same run: the same number, to the last bit


def test_the_table_shows_the_reference_row_as_the_reference_not_as_an_error_of_zero():
    """A geometric scheme's reference is its finest row: that row reads "ref", not
    ``0.00e+00`` and infinite digits; the others keep their errors, the JSON its numbers."""
    from bendoframe.studies.convergence.geometric import finest_estimate
    from bendoframe.studies.convergence.reference import measure
    from bendoframe.studies.convergence.table import ConvergenceTable

    series = ("spectral-pressure", "Radau", 1e-10)
    rows = [Row(Setting(*series, 1e-13, n, "degree"), "ok", value=v, summary=v, wall_s=0.1, stats={"steps": 9})
            for n, v in ((8, 0.9720727394), (12, 0.9720732797))]
    ref = finest_estimate(rows)
    measure(rows, ref)
    table = ConvergenceTable("t_X:0.7", "t_0.7", rows, ref, series, [], {}, {})
    coarse, finest = table.format().splitlines()[3:5]
    assert coarse.split()[6:8] == ["5.40e-07", "6.0"]
    assert finest.split()[6:8] == ["ref", "-"] and "inf" not in finest
    assert table.to_dict()["rows"][1]["error"] == 0.0  # the numbers themselves are unchanged
