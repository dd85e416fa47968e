"""Every effect plugin has a docs page with a figure made by a script (tests/docs/test_docs.py runs
the pages' code)."""

from __future__ import annotations

import re

import pytest
from paths import DOCS

from bendoframe.host.manager import default_plugins

PAGES = DOCS / "effects"


@pytest.mark.parametrize(
    "name", ["unequal-angles", "hysteresis", "inclination", "evaporation", "line-force"]
)
def test_each_effect_has_a_page_with_a_figure(name):
    plugins = default_plugins()
    assert name in plugins["effect"] or name in plugins["wetting"]
    page = (PAGES / f"{name}.md").read_text()
    figure = re.search(r"\(\.\./figures/(effects_[a-z_]+)\.png\)", page)
    assert figure, f"{name}.md shows no figure"
    assert (PAGES.parent / "figures" / f"{figure.group(1)}.py").is_file(), (
        "the figure has no script"
    )
