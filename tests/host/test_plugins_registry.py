"""Registries, entry points and a support defined only in the test tree."""


import numpy as np
import pytest
from paths import SUPPORT_PLUGINS

import bendoframe as bf
from bendoframe.host.manager import collect, default_plugins, load_plugins, new_manager
from bendoframe.host.registry import DuplicatePluginError, Registry, UnknownPluginError
from bendoframe.interfaces import DEFLECTION, SLOPE, BeamSupport, EndConditions, SupportConditions

TEST_PLUGIN = str(SUPPORT_PLUGINS / "pinned_free.py")


def test_builtins_come_through_entry_points():
    versions = default_plugins().versions()
    for key in ("support:clamped-free", "geometry:parallel", "wetting:equal-angles", "discretiser:finite-volume"):
        assert versions[key]["distribution"] == "bendoframe"
        assert versions[key]["module"].startswith("bendoframe_plugins.")


def test_duplicate_names_report_both_providers():
    class Impostor(BeamSupport):
        """Same name as the built-in."""

        name = "clamped-free"

        def conditions(self):
            both = EndConditions(np.array([DEFLECTION, SLOPE]))
            return SupportConditions(both, both)

    registry = Registry("support", BeamSupport)
    registry.add(default_plugins()["support"].get("clamped-free"))
    with pytest.raises(DuplicatePluginError) as err:
        registry.add(Impostor)
    message = str(err.value)
    assert "bendoframe_plugins.clamped_free (bendoframe" in message and "test_plugins_registry" in message


def test_unknown_plugin_lists_the_registered_ones():
    with pytest.raises(UnknownPluginError, match="registered: .*clamped-free"):
        default_plugins()["support"].get("nope")


def test_a_non_plugin_class_is_refused():
    with pytest.raises(TypeError, match="must subclass"):
        Registry("support", BeamSupport).add(int)


def test_test_tree_support_runs_from_a_scene_file(tmp_path):
    plugins = load_plugins((TEST_PLUGIN,))
    assert "pinned-clamped" in plugins["support"]
    scene = tmp_path / "pinned.toml"
    scene.write_text(
        '[channel]\nsupport = "pinned-clamped"\n[drop]\nvolume = 0.2\nx_plus = 0.45\n'
        "[physics]\nbendability = 5.0\n[numerics]\ndiscretiser = { degree = 24 }\nrtol = 1e-5\natol = 1e-8\n"
        "[run]\nt_end = 2.0\n"
    )
    result = bf.run_file(scene, plugins=plugins)
    assert result.status in (bf.Status.T_END, bf.Status.EQUILIBRIUM)
    # the scene and provenance name the test-tree plugin
    assert result.scene["channel"]["support"]["name"] == "pinned-clamped"
    assert result.provenance["plugins"]["support:pinned-clamped"]["distribution"] is None
    # the drop moved (a pinned/clamped strip is not symmetric about the drop) and kept its volume
    assert abs(result.x_plus[-1] - result.x_plus[0]) > 1e-3
    assert result.volume_drift < 1e-8  # conservative boundary flux: round-off and Newton tolerance


def test_ill_posed_support_is_a_scene_error():
    plugins = load_plugins((TEST_PLUGIN,))
    scene = bf.validate(
        {"channel": {"support": "pinned-free"}, "drop": {"volume": 0.2, "x_plus": 0.6}, "physics": {"bendability": 5}},
        plugins,
    )
    with pytest.raises(bf.SceneError, match="rigid body"):
        bf.build_model(scene)


def test_extra_plugin_object_registers_without_entry_points():
    from bendoframe.host.manager import import_plugin_module

    pinned_free = import_plugin_module(TEST_PLUGIN)
    plugins = collect(new_manager([pinned_free], entry_points=False))
    assert plugins["support"].names() == ["pinned-clamped", "pinned-free"]
    assert plugins["geometry"].names() == []
