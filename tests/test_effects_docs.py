"""The examples on the effects pages run, and every effect plugin has a page (issue 7)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from bendoframe.host.manager import default_plugins

PAGES = Path(__file__).resolve().parent.parent / "docs" / "effects"
_BLOCK = re.compile(r"```python\n(.*?)```", re.DOTALL)


def _examples():
    for page in sorted(PAGES.glob("*.md")):
        for i, code in enumerate(_BLOCK.findall(page.read_text())):
            yield pytest.param(code, id=f"{page.stem}-{i}")


@pytest.mark.parametrize("code", list(_examples()))
def test_the_example_runs(code):
    exec(compile(code, "<docs>", "exec"), {})  # noqa: S102 -- our own docs pages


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
