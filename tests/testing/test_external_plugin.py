"""The worked external plugin (``docs/examples/spring_support``), installed as a user would
(:mod:`plugin_packages`: pip into a temporary target, seen through ``PYTHONPATH``)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
from paths import SPRING_SUPPORT
from plugin_packages import install, run

import bendoframe as bf


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> dict[str, str]:
    """The environment of a process that has the plugin installed."""
    return install(SPRING_SUPPORT, tmp_path_factory.mktemp("spring"))


def test_pip_wrote_the_entry_point(installed) -> None:
    """The installed metadata, in the temporary target, holds the entry point."""
    site = Path(installed["PYTHONPATH"].split(os.pathsep)[0])
    entry_points = (
        site / "bendoframe_spring_support-0.1.0.dist-info" / "entry_points.txt"
    ).read_text()
    assert (
        "[bendoframe]" in entry_points
        and "spring-support = bendoframe_spring_support" in entry_points
    )


def test_cli_lists_it_with_its_parameters(installed, tmp_path) -> None:
    out = run(["-m", "bendoframe.cli", "plugins", "spring-support"], installed, tmp_path)
    assert out.returncode == 0, out.stderr
    assert "bendoframe-spring-support 0.1.0" in out.stdout
    assert "k_translation" in out.stdout and "K_t = k_t L^3 / B" in out.stdout


def test_its_scene_runs_from_the_cli(installed, tmp_path) -> None:
    scene = Path(installed["BENDOFRAME_EXAMPLE"]) / "scene.toml"
    out = run(
        ["-m", "bendoframe.cli", "run", str(scene), "--json", "-o", "sprung.npz"],
        installed,
        tmp_path,
    )
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout)
    assert summary["status"] == "reached_x1"
    # Springs resist the bending that drives the drop: slower than the free end's
    # t_0.7 = 0.97 (the reference case, example:reference).
    assert summary["t_07"] > 1.0
    # The result file names the plugin's distribution; reading it needs no plugin.
    result = bf.Result.load(tmp_path / "sprung.npz")
    assert (
        result.provenance["plugins"]["support:spring-support"]["distribution"]
        == "bendoframe-spring-support"
    )


@pytest.mark.parametrize("marks", ["not slow", pytest.param("slow", marks=pytest.mark.slow)])
def test_its_own_tests_pass(installed, tmp_path, marks: str) -> None:
    """The package's quick tests always; its full-model comparison with ``-m slow``."""
    tests = Path(installed["BENDOFRAME_EXAMPLE"]) / "tests"
    out = run(
        ["-m", "pytest", "-q", "-p", "no:cacheprovider", "-m", marks, str(tests)],
        installed,
        tmp_path,
    )
    assert out.returncode == 0, out.stdout + out.stderr
