"""The page on looking at a run shows the figures its script makes, the script still makes
them, and the rules it states are the ones the figures use (tests/docs/test_docs.py runs the
page's code)."""

from __future__ import annotations

import importlib.util
import re

import numpy as np
import pytest
from paths import DOCS

from bendoframe.results.plots import speed_scale, wall_view

PIL = pytest.importorskip("PIL.Image")
PAGE = DOCS / "looking-at-a-run.md"
SCRIPT = DOCS / "figures" / "looking_at_a_run.py"
SHOWN = ["looking_at_a_run", "looking_at_a_run_clamped", "looking_at_a_run_frame", "looking_at_a_run_laboratory"]


def test_the_page_shows_the_scripts_figures():
    text = PAGE.read_text()
    shown = re.findall(r"\(figures/(looking_at_a_run[a-z_]*)\.png\)", text)
    assert sorted(shown) == SHOWN
    script = SCRIPT.read_text()
    for name in shown:
        assert (DOCS / "figures" / f"{name}.png").is_file() and f"{name}.png" in script
    assert "`python docs/figures/looking_at_a_run.py`" in text


def test_the_page_states_the_rules_the_figures_use():
    text = " ".join(PAGE.read_text().split())
    low, high = speed_scale.BULK
    assert f"the band between the {low:.0f}th and {high:.0f}th percentiles" in text
    assert speed_scale.WIDEN == 1.0 and "widened by its own width on either side" in text
    assert f"below {wall_view.SMALL:.0%} of h₀".replace("%", " %") in text


def test_the_script_draws_its_figures(tmp_path, monkeypatch):
    spec = importlib.util.spec_from_file_location("looking_figures", SCRIPT)
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    monkeypatch.setattr(script, "HERE", tmp_path)  # not over the page's own images
    script.main()
    for name in SHOWN:
        pixels = np.asarray(PIL.open(tmp_path / f"{name}.png").convert("RGB"), dtype=float)
        drawn = np.any(np.abs(pixels - pixels[0, 0]) > 30, axis=-1)
        assert drawn.mean() > 0.02, name  # a drawn figure, not an empty canvas
