"""A key named twice is refused in every scene format, naming the key and its table.

TOML's parser refuses it; JSON (:mod:`bendoframe.results.strict_json`) and YAML
(:mod:`bendoframe.scenes.yaml_text`) are read so that they do too, instead of keeping the
last value silently. Random documents with a repeated key at a random depth are refused
naming it; the same documents without the repeat read as ``json.loads`` reads them.
"""

from __future__ import annotations

import json
import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import bendoframe as bf
from bendoframe.results import strict_json
from bendoframe.results.strict_json import table_name
from bendoframe.scenes import yaml_text
from bendoframe.scenes.scene_io import read_mapping

MANY = settings(max_examples=max(100, 4 * settings.default.max_examples))

SCENES = {
    ".toml": ("[drop]\nvolume = 0.1\nvolume = 0.3\nx_plus = 0.7\n", "duplicate key 'volume' in [drop] (line 3)"),
    ".json": ('{"drop": {"volume": 0.1, "x_plus": 0.7, "volume": 0.3}}', "duplicate key 'volume' in [drop]"),
    ".yaml": ("drop:\n  volume: 0.1\n  x_plus: 0.7\n  volume: 0.3\n", "duplicate key 'volume' in [drop] (line 4"),
}


class TestEveryFormat:
    @pytest.mark.parametrize("suffix", sorted(SCENES))
    def test_a_repeated_key_is_refused_naming_it(self, tmp_path, suffix):
        text, words = SCENES[suffix]
        (tmp_path / f"s{suffix}").write_text(text)
        with pytest.raises(bf.SceneError, match=r"^s\.\w+") as error:
            read_mapping(tmp_path / f"s{suffix}")
        assert words in str(error.value) and "\n" not in str(error.value)

    def test_in_a_train_the_drop_is_named(self, tmp_path):
        (tmp_path / "s.json").write_text('{"drops": [{"volume": 0.1}, {"volume": 0.2, "volume": 0.3}]}')
        with pytest.raises(bf.SceneError, match=r"duplicate key 'volume' in \[drops\.1\]"):
            read_mapping(tmp_path / "s.json")

    def test_at_the_top_level(self, tmp_path):
        (tmp_path / "s.yaml").write_text("drop: {}\ndrop: {}\n")
        with pytest.raises(bf.SceneError, match="duplicate key 'drop' in the top level"):
            read_mapping(tmp_path / "s.yaml")


KEYS = st.text(st.characters(codec="ascii", categories=["L", "N"]), min_size=1, max_size=3)
VALUES = st.recursive(st.integers(-3, 3) | st.text(st.characters(codec="ascii", categories=["L"]), max_size=3),
                      lambda inner: st.dictionaries(KEYS, inner, max_size=3) | st.lists(inner, max_size=2),
                      max_leaves=8)


def tables(value, path=()):
    """Every table in ``value`` with its path."""
    if isinstance(value, dict):
        yield path, value
        for k, v in value.items():
            yield from tables(v, (*path, k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from tables(v, (*path, str(i)))


def repeat_in(text: str, table: dict) -> str | None:
    """``text`` (JSON, which is also YAML's flow style) with the first key of ``table`` given
    twice; ``None`` when the table's text occurs more than once (which one is ambiguous)."""
    body = json.dumps(table)
    doubled = "{" + json.dumps(next(iter(table))) + ": 0, " + body[1:]
    return text.replace(body, doubled, 1) if text.count(body) == 1 else None


@MANY
@given(document=st.dictionaries(KEYS, VALUES, min_size=1, max_size=4), fmt=st.sampled_from(["json", "yaml"]),
       pick=st.integers(0, 100))
def test_a_repeated_key_anywhere_is_named_with_its_table(document, fmt, pick):
    load = strict_json.loads if fmt == "json" else yaml_text.load
    text = json.dumps(document)  # JSON is YAML's flow style: one text serves both parsers
    assert load(text) == document
    found = [(p, t) for p, t in tables(document) if t]
    path, table = found[pick % len(found)]
    doubled = repeat_in(text, table)
    if doubled is None:
        return
    error = strict_json.DuplicateKeyError if fmt == "json" else yaml_text.YAMLError
    said = f"duplicate key {next(iter(table))!r} in {table_name(list(path))}"
    with pytest.raises(error, match=re.escape(said)):
        load(doubled)
