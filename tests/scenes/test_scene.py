"""Scene validation: every bad input is a SceneError naming its field."""

import json
import math

import pytest

import bendoframe as bf
from bendoframe import load_scene
from bendoframe.scenes.scene_io import apply_overrides, parse_value

GOOD = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}}


@pytest.mark.parametrize(
    ("field", "value", "named"),
    [
        ("channel.support", "no-such-support", "channel.support"),
        ("channel.geometry", "no-such-geometry", "channel.geometry"),
        ("physics.wetting", "no-such-law", "physics.wetting"),
        ("numerics.discretiser", "no-such-scheme", "numerics.discretiser"),
        ("drop.volume", 0.0, "drop.volume"),
        ("drop.volume", -0.1, "drop.volume"),
        ("drop.x_plus", 1.2, "drop.x_plus"),
        ("drop.x_plus", 0.2, "x_-(0)"),  # x_-(0) = 0.2 - 0.3 < 0
        ("numerics.cells", 3, "numerics.discretiser.degree"),  # the old spelling names the new one
        ("numerics.discretiser.degree", 3, "numerics.discretiser.degree"),
        ("numerics.rtol", 0.0, "numerics.rtol"),
        ("numerics.method", '"RK45"', "numerics.method"),
        ("numerics.method", '"LSODA"', "numerics.method"),  # untested, so not offered
        ("run.t_end", -1.0, "run.t_end"),
        ("physics.bendability", "nan", "physics.bendability"),
        ("physics.bendability", "inf", "physics.bendability"),
        ("drop.colour", '"red"', "drop.colour"),
        ("numerics.discretiser", '{ name = "finite-volume", boundary_flux = "leaky" }', "numerics.discretiser"),
    ],
)
def test_invalid_scenes_name_the_field(field, value, named):
    data = json.loads(json.dumps(GOOD))
    apply_overrides(data, [f"{field}={value}"])
    with pytest.raises(bf.SceneError) as err:
        bf.validate(data)
    assert named in str(err.value)


def test_missing_bendability_is_named():
    with pytest.raises(bf.SceneError, match="physics.bendability is required"):
        bf.validate({"drop": {"volume": 0.3, "x_plus": 0.7}})


def test_defaults_fill_the_example_scene():
    scene = bf.validate(GOOD)
    assert scene.channel.support.name == "clamped-free"
    assert scene.numerics.discretiser.name == "spectral-pressure"  # the default scheme
    assert scene.x_minus0 == pytest.approx(0.4)


def test_plugin_parameters_pass_through():
    data = apply_overrides(json.loads(json.dumps(GOOD)), ['numerics.discretiser={ name = "finite-volume", boundary_flux = "paper" }'])
    scene = bf.validate(data)
    assert scene.numerics.discretiser.params == {"boundary_flux": "paper"}


def test_parameters_are_validated_once_and_kept(monkeypatch):
    """The scene keeps each plugin's validated parameters; the run creates the plugins from
    them without validating again."""
    from bendoframe.host.registry import Registry
    from bendoframe.interfaces import PluginParams

    data = apply_overrides(json.loads(json.dumps(GOOD)), ['numerics.discretiser={ name = "finite-volume", boundary_flux = "paper" }'])
    scene = bf.validate(data)
    params = scene.numerics.discretiser.create().params
    assert isinstance(params, PluginParams) and params.boundary_flux == "paper"

    def no_second_validation(*args, **kwargs):
        raise AssertionError("the run validated a plugin's parameters again")

    monkeypatch.setattr(Registry, "create", no_second_validation)
    monkeypatch.setattr(type(params), "model_validate", no_second_validation)
    model = bf.build_model(scene)
    assert model.wetting.name == "equal-angles"


def test_a_scene_is_validated_against_a_plugin_set_given_explicitly():
    """No hidden default below the top-level conveniences: a missing plugin set is a bug."""
    from bendoframe.host.manager import default_plugins
    from bendoframe.scenes.scene import Scene
    from bendoframe.scenes.scene_io import validate

    with pytest.raises(TypeError, match="plugin set"):
        Scene.model_validate(GOOD)
    plugins = default_plugins()
    assert validate(GOOD, plugins).plugins is plugins
    with pytest.raises(TypeError):
        validate(GOOD)  # the scenes layer has no default


@pytest.mark.parametrize("suffix", [".toml", ".json", ".yaml"])
def test_three_file_formats_read_the_same(tmp_path, suffix):
    import yaml

    path = tmp_path / f"scene{suffix}"
    if suffix == ".toml":
        path.write_text("[drop]\nvolume = 0.3\nx_plus = 0.7\n[physics]\nbendability = 5.0\n")
    elif suffix == ".json":
        path.write_text(json.dumps(GOOD))
    else:
        path.write_text(yaml.safe_dump(GOOD))
    assert load_scene(path).model_dump() == bf.validate(GOOD).model_dump()


def test_unreadable_and_malformed_files(tmp_path):
    with pytest.raises(bf.SceneError, match="cannot read"):
        load_scene(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[drop\n")
    with pytest.raises(bf.SceneError, match="not valid TOML"):
        load_scene(bad)
    other = tmp_path / "scene.ini"
    other.write_text("")
    with pytest.raises(bf.SceneError, match=r"\.toml, \.json"):
        load_scene(other)


def test_override_values_parse_as_toml():
    assert parse_value("0.1") == 0.1
    assert parse_value("Radau") == "Radau"
    assert parse_value('"BDF"') == "BDF"
    assert parse_value("[1, 2]") == [1, 2]
    assert math.isnan(parse_value("nan"))
    with pytest.raises(bf.SceneError, match="KEY=VALUE"):
        apply_overrides({}, ["drop.volume"])


def test_laboratory_scene_derives_the_paper_groups():
    lab = {
        "youngs_modulus": 63e9, "strip_thickness": 180e-6, "wall_separation": 430e-6, "length": 27e-3,
        "width": 5e-3, "viscosity": 0.048, "surface_tension": 0.022, "contact_angle": 0.0, "drop_volume": 15.0,
    }
    scene = bf.validate({"laboratory": lab, "drop": {"x_plus": 0.7}})
    B = 63e9 * (180e-6) ** 3 / 12
    H0 = 215e-6
    assert scene.bendability == pytest.approx(27e-3**4 * 0.022 / (H0**2 * B), rel=1e-12)
    # V_hat: the 15 uL drop fills 15e-9 / (430e-6 * 5e-3) = 6.977 mm of the 27 mm channel
    assert scene.volume == pytest.approx(15e-9 / (430e-6 * 5e-3) / 27e-3, rel=1e-12)
    # the main text's dimensional small-drop law (eq. 7) equals tau_c times the dimensionless one
    X = 0.7
    tau_c = scene.laboratory.capillary_time
    t_dim = 6 * (1 - X) / X * B / (0.022 * 15e-9 / (430e-6 * 5e-3)) * H0**2 / 27e-3**3 * tau_c
    assert t_dim == pytest.approx(tau_c * 6 * (1 - X) / (abs(scene.bendability) * scene.volume * X), rel=1e-12)
    with pytest.raises(bf.SceneError, match="derived"):
        bf.validate({"laboratory": lab, "drop": {"x_plus": 0.7, "volume": 0.2}})
    with pytest.raises(bf.SceneError, match="laboratory.contact_angle"):
        bf.validate({"laboratory": {**lab, "contact_angle": 200.0}, "drop": {"x_plus": 0.7}})
