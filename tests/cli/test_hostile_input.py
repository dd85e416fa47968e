"""Hostile input through the real command line: exit 2 and one line, in bounded time and memory.

Each case is a file or a flag a careless or malicious user could give. Through a child
process running ``bendoframe.cli.main`` (:mod:`cli_process`) every case must: exit with
status 2 (bad input), print exactly one line on stderr, no traceback, name what was wrong,
leave no file behind, finish within its timeout and within its memory cap. The few cases
that are bugs by design (a plugin raising at import) exit 1 with the traceback and a last
line naming the plugin. docs/reliability.md lists every case and what it gets.
"""

from __future__ import annotations

import os
from pathlib import Path

import numerics
import pytest
from cli_process import exec_cli, fork_cli
from hypothesis import given, settings
from hypothesis import strategies as st
from paths import EXAMPLES

import bendoframe.cli  # imported before the children fork, so each starts warm
import bendoframe.studies.sweep.runner  # noqa: F401 - with pandas, pyarrow and tqdm, for the sweep cases
from bendoframe.host.manager import default_plugins

default_plugins()  # the plugin scan (seconds), done once here rather than in every child

SCENE = """[drop]
volume = 0.3
x_plus = 0.7
[physics]
bendability = 5.0
[numerics]
discretiser = { name = "spectral-pressure", degree = 8 }
[run]
t_end = 1e-4
"""
#: A bad-input case ends in well under a second of work; 30 s only absorbs a loaded machine.
TIMEOUT = 30.0


def tree(directory: Path) -> set[str]:
    return {str(p.relative_to(directory)) for p in directory.rglob("*")}


def refused(argv: list[str], cwd: Path, *names: str, timeout: float = TIMEOUT) -> str:
    """Run ``argv``; assert exit 2, one line naming ``names``, nothing written. The line."""
    before = tree(cwd)
    out = fork_cli(argv, cwd, timeout=timeout)
    assert not out.timed_out, f"{argv[:3]} still running after {timeout} s"
    assert out.status == 2, (out.status, out.stderr[-2000:])
    assert len(out.lines) == 1, out.stderr[-2000:]
    assert "Traceback" not in out.stderr
    assert len(out.stderr) < 1000, "a long value must not be echoed in full"
    for name in names:
        assert name in out.stderr, (name, out.stderr)
    assert tree(cwd) == before, "bad input left a file behind"
    return out.lines[0]


def scene_file(directory: Path, name: str = "s.toml", text: str = SCENE) -> Path:
    path = directory / name
    path.write_text(text)
    return path


# -- reading input ----------------------------------------------------------------------------


@pytest.mark.parametrize("suffix", [".toml", ".json", ".yaml"])
def test_a_scene_that_is_not_utf8(tmp_path, suffix):
    (tmp_path / f"s{suffix}").write_bytes(b"[drop]\nvolume = 0.3 \xff\xfe\n")
    refused(["run", f"s{suffix}"], tmp_path, f"s{suffix}", "UTF-8")


def test_a_sweep_whose_base_is_not_utf8(tmp_path):
    (tmp_path / "base.toml").write_bytes(b"\xc3\x28 = 1\n")
    (tmp_path / "w.toml").write_text('[sweep]\nbase = "base.toml"\n[axes]\n"drop.volume" = [0.2]\n')
    refused(["sweep", "w.toml"], tmp_path, "sweep.base", "UTF-8")


@pytest.mark.parametrize(
    "name, text",
    [("deep.toml", "a = " + "[" * 5000 + "]" * 5000),
     ("deep.json", "[" * 5000 + "]" * 5000),
     ("deep.yaml", "a: " + "[" * 2000 + "]" * 2000),
     ("wide.toml", "a = " + "[" * 40 + "]" * 40)],  # parses, but deeper than any scene needs
)
def test_nesting_deeper_than_a_scene_needs(tmp_path, name, text):
    (tmp_path / name).write_text(text)
    refused(["run", name], tmp_path, name, "nested")


def test_deep_nesting_in_set(tmp_path):
    scene_file(tmp_path)
    refused(["run", "s.toml", "--set", "drop.volume=" + "[" * 3000 + "]" * 3000], tmp_path, "--set", "nested")


def test_an_integer_beyond_4300_digits_in_a_file_and_in_set(tmp_path):
    scene_file(tmp_path, "big.toml", SCENE.replace("volume = 0.3", "volume = " + "7" * 5000))
    refused(["run", "big.toml"], tmp_path, "big.toml", "5000 digits")
    scene_file(tmp_path)
    refused(["run", "s.toml", "--set", "drop.volume=" + "7" * 5000], tmp_path, "--set", "5000 digits")


def test_a_yaml_alias_bomb_is_refused_at_once(tmp_path):
    # nine levels of nine aliases: 9^9 = 387 million strings if expanded
    lines = ['a0: &a0 ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
    lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 9)}]" for i in range(1, 9)]
    (tmp_path / "bomb.yaml").write_text("\n".join(lines) + "\n")
    line = refused(["run", "bomb.yaml"], tmp_path, "bomb.yaml", "aliases")
    assert "line 2" in line


def test_a_huge_file_is_refused_without_reading_it_all(tmp_path):
    (tmp_path / "huge.toml").write_text(SCENE + 'x = "' + "y" * (50 << 20) + '"\n')  # 50 MB
    refused(["run", "huge.toml"], tmp_path, "huge.toml", "MiB")


def test_a_long_value_is_echoed_cut_short(tmp_path):
    scene_file(tmp_path, "long.toml", SCENE.replace("[physics]", '[channel]\nsupport = "' + "x" * 200_000 + '"\n[physics]'))
    refused(["run", "long.toml"], tmp_path, "channel.support", "more characters")


def test_a_fifo_does_not_block(tmp_path):
    os.mkfifo(tmp_path / "p.toml")
    refused(["run", "p.toml"], tmp_path, "p.toml", "not a regular file", timeout=10.0)


def test_a_symlink_to_dev_zero_is_not_read(tmp_path):
    (tmp_path / "z.toml").symlink_to("/dev/zero")
    refused(["run", "z.toml"], tmp_path, "z.toml", "not a regular file", timeout=10.0)


def test_a_directory_named_like_a_scene(tmp_path):
    (tmp_path / "d.toml").mkdir()
    refused(["run", "d.toml"], tmp_path, "d.toml", "directory")


# -- plugin modules and new-plugin ------------------------------------------------------------


def test_a_plugin_module_with_a_syntax_error(tmp_path):
    (tmp_path / "broken.py").write_text("def f(:\n    pass\n")
    refused(["-p", "broken.py", "plugins"], tmp_path, "broken.py", "line 1")


def test_a_plugin_module_that_does_not_exist(tmp_path):
    refused(["-p", "no_such_plugin_module", "plugins"], tmp_path, "no_such_plugin_module")


@pytest.mark.parametrize("name", ["", "  ", ".relative", "..up"])
def test_a_plugin_module_name_that_names_no_module(tmp_path, name):
    refused(["-p", name, "plugins"], tmp_path, "not a module name")


def test_a_plugin_module_with_a_misspelt_hook_is_refused(tmp_path):
    """pluggy would register it and never call it: the plugin's registry stays empty."""
    (tmp_path / "misspelt.py").write_text("from bendoframe.interfaces.hookspecs import hookimpl\n\n\n"
                                         "@hookimpl\ndef bendoframe_register_wetting_law(registry):\n"
                                         "    pass\n")
    refused(["-p", "misspelt.py", "plugins"], tmp_path, "misspelt.py", "unknown hook 'bendoframe_register_wetting_law'")


def test_a_linear_taper_beyond_the_thin_gap_model_is_refused(tmp_path):
    """alpha = 1e300 overflowed inside the scheme (a traceback); h0(1) <= 101 is the range."""
    (tmp_path / "s.toml").write_text((EXAMPLES / "reference.toml").read_text())
    refused(["run", "s.toml", "--no-save", "--set", 'channel.geometry={name="linear-taper", alpha=1e300}'],
            tmp_path, "channel.geometry.alpha", "100")


def test_a_plugin_that_raises_at_import_is_a_bug_reported_with_its_traceback(tmp_path):
    (tmp_path / "raising.py").write_text("raise RuntimeError('configuration missing')\n")
    out = fork_cli(["-p", "raising.py", "plugins"], tmp_path, timeout=TIMEOUT)
    assert out.status == 1, out.stderr
    assert "Traceback" in out.stderr  # a bug: its author needs the traceback
    assert "raising.py" in out.lines[-1] and "configuration missing" in out.lines[-1]
    assert "internal error" in out.lines[-1]


def test_new_plugin_with_a_300_character_name(tmp_path):
    refused(["new-plugin", "effect", "a" * 300], tmp_path, "NAME", "64 characters")


def test_new_plugin_into_a_file(tmp_path):
    (tmp_path / "file").write_text("")
    refused(["new-plugin", "effect", "my-effect", "--dir", "file"], tmp_path, "--dir", "not a directory")


# -- sweeps -----------------------------------------------------------------------------------


def sweep_file(directory: Path, axes: str = '"drop.volume" = [0.2, 0.3]') -> Path:
    scene_file(directory, "base.toml")
    path = directory / "w.toml"
    path.write_text(f'[sweep]\nbase = "base.toml"\noutput = "out"\n[axes]\n{axes}\n')
    return path


@pytest.mark.parametrize("address", ["tcp://127.0.0.1:1", "not-an-address", "tcp://:8786"])
def test_an_unreachable_scheduler_fails_fast_and_writes_no_table(tmp_path, address):
    pytest.importorskip("dask.distributed")
    sweep_file(tmp_path)
    out_dir = tmp_path / "out"
    refused(["sweep", "w.toml", "--scheduler", address, "--no-progress"], tmp_path, "--scheduler", address)
    assert not out_dir.exists()


@pytest.mark.parametrize("text, words", [
    ("sweep = 5\n", "a table"),
    ('[sweep]\nbase = 5\n[axes]\nx = [1]\n', "sweep.base"),
    ('[sweep]\nbase = "base.toml"\n[axes]\nx = "s"\n', "axis 'x'"),
    ('[sweep]\nbase = "base.toml"\n[axes]\n"drop.volume" = {start = 0.1, stop = 0.2, num = 1e9}\n', "num"),
])
def test_a_malformed_sweep_file(tmp_path, text, words):
    scene_file(tmp_path, "base.toml")
    (tmp_path / "w.toml").write_text(text)
    refused(["sweep", "w.toml", "--no-progress"], tmp_path, "invalid sweep", words)


def test_a_sweep_of_a_billion_cases_is_counted_not_expanded(tmp_path):
    axes = "\n".join(f'"{k}" = {{ start = 0.1, stop = 0.2, num = 1000 }}'
                     for k in ("drop.volume", "drop.x_plus", "physics.bendability"))
    sweep_file(tmp_path, axes)
    refused(["sweep", "w.toml", "--no-progress"], tmp_path, "1000 x 1000 x 1000", "100000")


# -- plugin parameters, resolution ------------------------------------------------------------


@pytest.mark.parametrize(
    "effect, field",
    [('{name = "inclination", bond = "0.1", angle = 10.0}', "bond"),
     ('{name = "inclination", bond = true, angle = 10.0}', "bond"),
     ('{name = "inclination", bond = inf, angle = 10.0}', "bond"),
     ('{name = "evaporation", rate = inf}', "rate"),
     ('{name = "evaporation", rate = nan}', "rate"),
     ('{name = "evaporation", rate = "1e-3"}', "rate")],
)
def test_plugin_parameters_are_as_strict_as_the_core(tmp_path, effect, field):
    scene_file(tmp_path)
    refused(["run", "s.toml", "--set", f"physics.effects=[{effect}]"], tmp_path, field)


@pytest.mark.parametrize("discretiser, resolution", [("finite-volume", 100_000), ("spectral-pressure", 100_000),
                                                     ("spectral-pressure", 257)])
def test_each_discretiser_refuses_a_finer_resolution_than_it_can_use(tmp_path, discretiser, resolution):
    scene_file(tmp_path)
    name = numerics.RESOLUTION[discretiser]
    refused(["run", "s.toml", "--set", f"numerics.discretiser={{ name = '{discretiser}', {name} = {resolution} }}"],
            tmp_path, f"numerics.discretiser.{name}", "less than or equal")


# -- where results go -------------------------------------------------------------------------


@pytest.mark.parametrize(
    "output, words",
    [("d", "directory"), ("f/x.npz", "not a directory"), ("/", "directory"),
     ("n" * 300 + ".npz", "longer than"), ("/dev/null", "regular file")],
)
def test_an_output_that_cannot_be_written_is_refused_before_the_run(tmp_path, output, words):
    scene_file(tmp_path)
    (tmp_path / "d").mkdir()
    (tmp_path / "f").write_text("")
    refused(["run", "s.toml", "-o", output], tmp_path, "-o", words)
    assert Path("/dev/null").is_char_device()


@pytest.mark.parametrize(
    "output, words",
    [('""', "at least 1 character"), ('"a\\u0000b"', "NUL"), ('"../x.npz"', "leaves the scene's directory"),
     ('"/tmp/elsewhere.npz"', "leaves the scene's directory")],
)
def test_a_scene_file_output_is_checked_and_stays_in_its_directory(tmp_path, output, words):
    home = tmp_path / "scenes"
    home.mkdir()
    scene_file(home, "s.toml", SCENE + f"output = {output}\n")
    refused(["run", "scenes/s.toml"], tmp_path, "run.output", words)


# -- fuzzing ----------------------------------------------------------------------------------


@settings(max_examples=25)
@given(data=st.binary(max_size=400), suffix=st.sampled_from([".toml", ".json", ".yaml"]))
def test_random_bytes_as_a_scene(tmp_path_factory, data, suffix):
    cwd = tmp_path_factory.mktemp("fuzz")
    (cwd / f"s{suffix}").write_bytes(data)
    out = fork_cli(["run", f"s{suffix}", "--no-save"], cwd, timeout=TIMEOUT)
    assert out.status == 2 and len(out.lines) == 1 and "Traceback" not in out.stderr, out.stderr


@settings(max_examples=25)
@given(key=st.sampled_from(["drop.volume", "numerics.discretiser.degree", "physics.effects", "channel.support",
                            "run.output", "numerics.discretiser", "a.b.c"]),
       value=st.text(max_size=40))
def test_random_set_values(tmp_path_factory, key, value):
    cwd = tmp_path_factory.mktemp("fuzz")
    scene_file(cwd)
    out = fork_cli(["run", "s.toml", "--no-save", "--set", f"{key}={value}"], cwd, timeout=TIMEOUT)
    # a value that happens to be valid runs the tiny scene (t_end = 1e-4): exit 0
    assert out.status in (0, 2) and "Traceback" not in out.stderr, out.stderr
    if out.status == 2:
        assert len(out.lines) == 1, out.stderr


# -- through a fresh interpreter --------------------------------------------------------------


def test_the_installed_program_gives_the_same_one_line(tmp_path):
    (tmp_path / "bomb.yaml").write_text("a: &a [1]\nb: [*a, *a]\n")
    out = exec_cli(["run", "bomb.yaml"], tmp_path)
    assert out.status == 2 and len(out.lines) == 1 and "aliases" in out.stderr, out.stderr


# -- errors do not mix ------------------------------------------------------------------------

BUGGY_EFFECT = '''
from bendoframe.interfaces.hookspecs import hookimpl
from bendoframe.interfaces import Effect, PluginConfigError


class Refusing(Effect):
    """Refuses every scene, as a plugin should: PluginConfigError naming the field."""

    name = "refusing"

    def check(self, bendability):
        raise PluginConfigError("effect refusing: physics.bendability must be imaginary")


class Buggy(Effect):
    """A bug at set-up: a ValueError that is not a refusal of the scene."""

    name = "buggy"

    def check(self, bendability):
        return int("not a number")


@hookimpl
def bendoframe_register_effects(registry):
    registry.add(Refusing)
    registry.add(Buggy)
'''


def test_a_plugin_refusing_the_scene_is_bad_input(tmp_path):
    (tmp_path / "effects_here.py").write_text(BUGGY_EFFECT)
    scene_file(tmp_path)
    refused(["-p", "effects_here.py", "run", "s.toml", "--no-save", "--set", 'physics.effects=["refusing"]'],
            tmp_path, "physics.bendability must be imaginary")


def test_a_plugin_bug_is_an_internal_error_naming_the_plugin(tmp_path):
    (tmp_path / "effects_here.py").write_text(BUGGY_EFFECT)
    scene_file(tmp_path)
    out = fork_cli(["-p", "effects_here.py", "run", "s.toml", "--no-save", "--set", 'physics.effects=["buggy"]'],
                   tmp_path, timeout=TIMEOUT)
    assert out.status == 1, out.stderr
    assert "Traceback" in out.stderr and "int(\"not a number\")" in out.stderr
    assert out.lines[-1].startswith("bendoframe: internal error in effect plugin 'buggy'"), out.lines[-1]
