"""The default scene runs the best scheme; settings a scheme cannot meet are refused by name;
the paper's (nu, V_hat) map has no failed run at the default setting."""

import math

import pytest
from paths import EXAMPLES
from pydantic import Field

import bendoframe as bf
from bendoframe.host.manager import default_plugins
from bendoframe.interfaces import Discretiser, Ladder, PluginParams, SchemeSettings

#: t_0.7 of the reference scene in the continuum: spectral-pressure at N = 12 and 16, rtol
#: 1e-10, agreeing to 3e-10, and the finite-volume values extrapolated in 1/n (docs/accuracy.md).
CONTINUUM_T07 = 0.9720733


def test_a_scene_without_numerics_runs_spectral_pressure_at_its_own_defaults():
    scene = bf.load_scene(EXAMPLES / "reference.toml")
    scheme = default_plugins()["discretiser"].get("spectral-pressure")
    assert scene.numerics.discretiser.name == "spectral-pressure"
    declared = scheme.settings
    # the degree is left to the run, which chooses it by error control to six digits
    assert scene.numerics.discretiser.create().resolution is None and declared.accuracy == 1e-6
    assert (scene.numerics.method, scene.numerics.rtol, scene.numerics.atol) == \
        (declared.method, declared.rtol, declared.atol)
    assert scene.numerics.method == "Radau"


def test_the_default_gives_five_significant_digits_of_the_reference_t07():
    result = bf.run_scene(bf.load_scene(EXAMPLES / "reference.toml"))
    assert result.status is bf.Status.REACHED_X1
    # 5 digits: an error of at most half a unit in the fifth digit, 5e-6 of 0.97. The
    # default was chosen with a digit to spare (6.5 measured), so this holds across
    # platforms' round-off; the reference value is independent of the default setting.
    error = abs(result.t_X(0.7) - CONTINUUM_T07)
    assert error <= 5e-6, error
    assert -math.log10(error / CONTINUUM_T07) >= 5.0


def test_naming_finite_volume_gets_its_own_defaults():
    scene = bf.validate({"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0},
                         "numerics": {"discretiser": "finite-volume"}})
    assert scene.numerics.discretiser.create().resolution == 100  # the paper's cells
    assert scene.numerics.method == "BDF"  # the paper's integrator (ode15s) for the paper's scheme


def _scene(numerics=None, **drop_physics):
    data = {"drop": {"volume": drop_physics.get("volume", 0.3), "x_plus": 0.7},
            "physics": {"bendability": drop_physics.get("nu", 5.0)}, "numerics": numerics or {}}
    return bf.validate(data)


@pytest.mark.parametrize("numerics, drop_physics, field, remedy", [
    # (cells / V_hat)^5 round-off: 400 cells at V_hat = 0.3 (measured to collapse, docs/stability.md)
    ({"discretiser": {"name": "finite-volume", "cells": 400}}, {}, "numerics.discretiser.cells", "spectral-pressure"),
    # a short drop at the fewest cells the scheme allows (V_hat = 0.01 measured to drift)
    ({"discretiser": {"name": "finite-volume", "cells": 8}}, {"volume": 0.01}, "numerics.discretiser.cells", "spectral-pressure"),
    ({"discretiser": {"name": "finite-volume", "cells": 50}}, {"nu": -1e4}, "physics.bendability", "spectral-pressure"),
    ({"rtol": 1e-15, "atol": 1e-15}, {}, "numerics.rtol", "loosen"),
    ({"discretiser": "finite-volume", "rtol": 1e-15, "atol": 1e-15}, {}, "numerics.rtol", "loosen"),
    ({"rtol": 1e-8, "atol": 1e-20}, {}, "numerics.atol", "loosen"),
])
def test_a_refused_setting_names_its_field_and_the_remedy(numerics, drop_physics, field, remedy):
    with pytest.raises(bf.SceneError) as refused:
        bf.run_scene(_scene(numerics, **drop_physics))
    message = str(refused.value)
    assert message.startswith(field) and remedy in message and "\n" not in message


def test_the_paper_settings_are_not_refused():
    """The three cases the authors ran with ode15s at 100 cells and RelTol 1e-8 pass the check."""
    fv = default_plugins()["discretiser"].create("finite-volume", {"cells": 100})
    for nu, volume in ((5.0, 0.3), (1.0, 0.5), (-1.0, 0.2)):
        model = bf.build_model(_scene({"discretiser": "finite-volume"}, nu=nu, volume=volume))
        assert fv.check_settings(model, 1e-8, 1e-8) is None


def test_a_refusal_on_the_command_line_exits_2_naming_the_field(tmp_path, capsys):
    from bendoframe.cli.main import main

    code = main(["run", str(EXAMPLES / "reference.toml"), "--set", "numerics.rtol=1e-15",
                 "--no-save"])
    assert code == 2 and "numerics.rtol" in capsys.readouterr().err


def test_a_third_party_discretiser_declares_its_own_refusal():
    class PickyParams(PluginParams):
        cells: int = Field(10, ge=1, le=1000)

    class Picky(Discretiser):
        name = "picky"
        Params = PickyParams
        settings = SchemeSettings(resolution="cells", ladder=Ladder(resolutions=(5, 10), rtols=(1e-6,), quick=(5,)))

        def check_settings(self, model, rtol, atol):
            cells = self.params.cells
            return None if cells <= 10 else f"numerics.discretiser.cells = {cells}: picky takes at most 10"

        def build(self, model):  # pragma: no cover - never reached when refused
            raise AssertionError("built despite the refusal")

    model = bf.build_model(_scene())
    assert "numerics.discretiser.cells" in Picky().at(20).check_settings(model, 1e-6, 1e-9)
    assert Picky().at(10).check_settings(model, 1e-6, 1e-9) is None


#: A coarse version of the paper's map: both signs of nu up to |nu| = 10, the shortest and
#: longest drops, both starting points, and the two settings found to fail before (nu = 8,
#: V_hat = 0.23333 at degree 8; nu = 10, V_hat = 0.45 at degree 12, both from x_+(0) = 0.7).
MAP = [(nu, volume, x_plus) for nu in (-10.0, -1.0, 0.2, 1.0, 8.0, 10.0) for volume in (0.05, 0.5)
       for x_plus in (0.6, 0.7)] + [(8.0, 0.23333, 0.7), (10.0, 0.45, 0.7)]


def test_the_paper_map_has_no_failed_run_at_the_default_setting():
    statuses = {}
    for nu, volume, x_plus in MAP:
        scene = bf.validate({"drop": {"volume": volume, "x_plus": x_plus}, "physics": {"bendability": nu},
                             "run": {"t_end": 1e6}})
        result = bf.run_scene(scene)
        statuses[(nu, volume, x_plus)] = (result.status, result.message)
    failed = {case: why for case, why in statuses.items() if why[0] is bf.Status.FAILED}
    assert not failed
    # wetting drops with |nu| >= 8 may close the channel first; the rest leave the strips
    assert all(s in (bf.Status.REACHED_X1, bf.Status.WALLS_TOUCH) for s, _ in statuses.values())
