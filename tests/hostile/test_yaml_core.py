"""YAML scenes are read by YAML 1.2's core schema, not PyYAML's 1.1 resolver.

Under 1.1, ``cells: 010`` is 8, ``rtol: 1e-5`` a string, ``yes``/``on`` booleans and ``1:30``
the number 90: each would change a scene silently. Under the core schema they are 10, 1e-05,
and strings (which the scene's validation then refuses by field).
"""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import bendoframe as bf
from bendoframe.scenes import yaml_text
from bendoframe.scenes.scene_io import read_mapping

MANY = settings(max_examples=max(100, 4 * settings.default.max_examples))


@pytest.mark.parametrize(("text", "value"), [
    ("010", 10), ("-007", -7), ("0o17", 15), ("0x1f", 31), ("1e-5", 1e-5), ("1E3", 1000.0), ("-.5", -0.5),
    ("1.", 1.0), (".inf", math.inf), ("-.Inf", -math.inf), ("true", True), ("False", False),
    ("yes", "yes"), ("no", "no"), ("on", "on"), ("off", "off"), ("y", "y"), ("1:30", "1:30"),
    ("2024-01-01", "2024-01-01"), ("0b101", "0b101"), ("1_000", "1_000"), ("~", None), ("null", None),
    ("", None), ("0x", "0x"), ("+1", 1), ("'010'", "010"),
])
def test_plain_scalars_resolve_by_the_core_schema(text, value):
    assert yaml_text.load(f"a: {text}") == {"a": value}


def test_nan_is_a_float():
    assert math.isnan(yaml_text.load("a: .nan")["a"])


def test_a_scene_reads_its_numbers_as_written(tmp_path):
    (tmp_path / "s.yaml").write_text(
        "drop:\n  volume: 0.3\n  x_plus: 0.7\nphysics:\n  bendability: 5\n"
        "numerics:\n  discretiser: {name: finite-volume, cells: 040}\n  rtol: 1e-5\n")
    scene = bf.validate(read_mapping(tmp_path / "s.yaml"))
    assert scene.numerics.rtol == 1e-5 and scene.numerics.discretiser.params["cells"] == 40


def test_a_1_1_boolean_is_no_boolean(tmp_path):
    (tmp_path / "s.yaml").write_text("drop:\n  volume: 0.3\n  x_plus: 0.7\nnumerics:\n  richardson: yes\n")
    with pytest.raises(bf.SceneError, match="numerics.richardson"):
        bf.validate(read_mapping(tmp_path / "s.yaml"))


@MANY
@given(number=st.one_of(st.integers(-10**30, 10**30), st.floats(allow_nan=False)), zeros=st.integers(0, 3))
def test_every_number_reads_as_python_writes_it(number, zeros):
    text = repr(number)
    if isinstance(number, int) and zeros:  # leading zeros are decimal, never octal
        text = ("-" if number < 0 else "") + "0" * zeros + str(abs(number))
    if text in ("inf", "-inf"):
        text = text.replace("inf", ".inf")
    assert yaml_text.load(f"a: {text}") == {"a": number}
