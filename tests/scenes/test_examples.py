"""The example scenes ship inside the package: ``example:NAME`` wherever a scene path goes."""

from __future__ import annotations

import subprocess
import sys

import pytest

import bendoframe as bf
from bendoframe.scenes import examples


def test_every_packaged_example_validates_and_says_what_it_runs():
    assert {"reference", "reference_4_digits", "reference_finite_volume", "slips_prewetting"} <= set(examples.names())
    for name in examples.names():
        assert examples.summary(name), name
        if name.startswith("sweep"):
            continue  # a sweep file, not a scene
        bf.load_scene(f"{examples.PREFIX}{name}")


def test_each_example_opens_with_a_one_line_summary():
    """``bendoframe examples`` shows each first comment line: a whole sentence, not a line cut
    mid-sentence."""
    for name in examples.names():
        summary = examples.summary(name)
        assert summary.endswith(".") and len(summary) <= 100, (name, summary)


def test_an_unknown_example_is_a_scene_error_listing_the_known_ones():
    with pytest.raises(bf.SceneError, match="example:reference"):
        bf.load_scene("example:nope")


def test_the_first_command_runs_from_any_directory(tmp_path):
    """README's first command, from a directory that holds nothing of the project."""
    out = subprocess.run([sys.executable, "-m", "bendoframe", "run", "example:reference_4_digits", "--json"],
                         cwd=tmp_path, capture_output=True, text=True, check=True)
    assert '"status": "reached_x1"' in out.stdout
    assert (tmp_path / "reference_4_digits.npz").is_file()  # the result lands here, not in the package


def test_bendoframe_examples_lists_them_and_prints_one(tmp_path):
    listed = subprocess.run([sys.executable, "-m", "bendoframe", "examples"], cwd=tmp_path,
                            capture_output=True, text=True, check=True).stdout
    assert "example:reference " in listed
    text = subprocess.run([sys.executable, "-m", "bendoframe", "examples", "reference"], cwd=tmp_path,
                          capture_output=True, text=True, check=True).stdout
    (tmp_path / "mine.toml").write_text(text)
    assert bf.load_scene(tmp_path / "mine.toml").drop.x_plus == 0.7
