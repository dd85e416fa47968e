"""The docs are part of the product: the hook reference is complete and the examples run.

* Every hook in :mod:`bendoframe.interfaces.hookspecs`, and every one of its arguments, is on
  ``docs/plugin_hooks.md`` under a heading of its own (as datasette checks its hooks).
* Every ``python`` code block of every page runs, page by page in one namespace (later
  blocks use what earlier ones defined), in a temporary directory. A MyST comment on the
  line before a block changes that: ``% test: skip (reason)`` leaves it out and
  ``% test: slow`` runs it only with ``-m slow``. The effects pages are run by
  ``tests/test_effects_docs.py``.
"""

from __future__ import annotations

import inspect
import re
from pathlib import Path

import pytest

from bendoframe.interfaces import hookspecs

DOCS = Path(__file__).resolve().parents[1] / "docs"
HOOKS_PAGE = DOCS / "plugin_hooks.md"
#: Pages whose code another test runs.
ELSEWHERE = {"effects"}

_FENCE = re.compile(
    r"^(?:% test: (?P<marker>skip|slow)[^\n]*\n)?```python\n(?P<code>.*?)^```",
    re.MULTILINE | re.DOTALL,
)


def hook_specs() -> dict[str, list[str]]:
    """Every hookspec's name and argument names."""
    return {
        name: list(inspect.signature(fn).parameters)
        for name, fn in vars(hookspecs).items()
        if callable(fn) and hasattr(fn, "bendoframe_spec")
    }


def hook_sections() -> dict[str, str]:
    """The text under each ``## hook(...)`` heading of the hook reference."""
    text = HOOKS_PAGE.read_text()
    parts = re.split(r"^## ", text, flags=re.MULTILINE)[1:]
    return {part.split("(", 1)[0].strip(): part for part in parts}


def test_there_are_hooks_to_document() -> None:
    assert len(hook_specs()) >= 5  # one per kind: supports, wetting laws, geometries, ...


@pytest.mark.parametrize("hook", sorted(hook_specs()))
def test_hook_is_documented_with_every_argument(hook: str) -> None:
    sections = hook_sections()
    assert hook in sections, f"{hook} has no '## {hook}(...)' heading on {HOOKS_PAGE.name}"
    heading = sections[hook].splitlines()[0]
    for argument in hook_specs()[hook]:
        assert argument in heading, f"the heading of {hook} does not name its argument {argument!r}"
        assert f"`{argument}`" in sections[hook], f"{hook}: argument {argument!r} is not described"


@pytest.mark.parametrize("hook", sorted(hook_specs()))
def test_hookspec_has_a_one_line_docstring(hook: str) -> None:
    doc = inspect.getdoc(getattr(hookspecs, hook)) or ""
    assert doc and "\n" not in doc.strip(), f"{hook}: one line saying what the hook adds"


def test_every_documented_hook_exists() -> None:
    """No heading for a hook that was renamed or removed."""
    assert set(hook_sections()) <= set(hook_specs())


def pages() -> list[Path]:
    return sorted(
        p
        for p in DOCS.rglob("*.md")
        if "_build" not in p.parts and not ELSEWHERE & set(p.relative_to(DOCS).parts)
    )


def page_params():
    """One test per page with code; a page with slow blocks gets a second, slow, test."""
    for page in pages():
        markers = [b["marker"] for b in _FENCE.finditer(page.read_text())]
        name = page.relative_to(DOCS).as_posix()
        if any(m != "skip" for m in markers):
            yield pytest.param(page, False, id=name)
        if "slow" in markers:
            yield pytest.param(page, True, id=f"{name}-with-slow-blocks", marks=pytest.mark.slow)


@pytest.mark.parametrize(("page", "with_slow"), list(page_params()))
def test_code_blocks_run(page: Path, with_slow: bool, tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)  # a page may write files
    monkeypatch.setenv("MPLBACKEND", "Agg")
    namespace: dict = {"__name__": f"docs.{page.stem}"}
    text = page.read_text()
    for block in _FENCE.finditer(text):
        if block["marker"] == "skip" or (block["marker"] == "slow" and not with_slow):
            continue
        line = text[: block.start("code")].count("\n") + 1
        # Blank lines keep the traceback's line numbers those of the page.
        code = "\n" * (line - 1) + block["code"]
        exec(compile(code, str(page), "exec"), namespace)  # noqa: S102 -- our own pages


def test_marker_syntax_is_understood() -> None:
    text = "% test: skip (needs data)\n```python\nraise SystemExit\n```\n```python\nx = 1\n```\n"
    blocks = list(_FENCE.finditer(text))
    assert [b["marker"] for b in blocks] == ["skip", None]
    assert blocks[1]["code"] == "x = 1\n"
