"""The trains page shows figures made by its script, and the script still makes them
(tests/docs/test_docs.py runs the page's code)."""

from __future__ import annotations

import importlib.util
import re

import numpy as np
import pytest
from paths import DOCS

PIL = pytest.importorskip("PIL.Image")
PAGE = DOCS / "trains.md"
SCRIPT = DOCS / "figures" / "trains.py"


def test_the_page_shows_the_scripts_figures_and_links_the_model():
    text = PAGE.read_text()
    shown = re.findall(r"\(figures/(trains[a-z_]*)\.png\)", text)
    assert shown == ["trains", "trains_frame"]
    script = SCRIPT.read_text()
    for name in shown:
        assert (DOCS / "figures" / f"{name}.png").is_file() and f"{name}.png" in script
    assert "`python docs/figures/trains.py`" in text
    assert "[the model of a train](trains-model.md)" in text


def test_the_script_draws_both_figures(tmp_path, monkeypatch):
    spec = importlib.util.spec_from_file_location("trains_figures", SCRIPT)
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    monkeypatch.setattr(script, "HERE", tmp_path)  # not over the page's own images
    script.main()
    for name in ("trains.png", "trains_frame.png"):
        pixels = np.asarray(PIL.open(tmp_path / name).convert("RGB"), dtype=float)
        drawn = np.any(np.abs(pixels - pixels[0, 0]) > 30, axis=-1)
        assert drawn.mean() > 0.02, name  # a drawn figure, not an empty canvas
