"""The docs are part of the product: the hook reference is complete and the examples run.

* Every hook in :mod:`bendoframe.interfaces.hookspecs`, and every one of its arguments, is on
  ``docs/plugin_hooks.md`` under a heading of its own (as datasette checks its hooks).
* Every page's ``python`` blocks, and the README's, run, and every value a comment says a
  line prints is checked to the digits shown (:mod:`docs_harness` has the rules and the
  markers), each page in a child process that has only the extras its text has named by
  then (:mod:`docs_extras`): a block that needs matplotlib without saying so fails.
"""

from __future__ import annotations

import inspect
import re
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import pytest
from docs_extras import importable, named_extras, run_hiding
from docs_harness import ClaimError, blocks, check_claim, run_page
from paths import DOCS, ROOT

from bendoframe.extras import EXTRAS
from bendoframe.interfaces import hookspecs
from bendoframe.studies.sweep.local import pool_context

HOOKS_PAGE = DOCS / "plugin_hooks.md"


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
    return [ROOT / "README.md", *sorted(p for p in DOCS.rglob("*.md") if "_build" not in p.parts)]


def page_params():
    """One test per page with code; a page with slow blocks gets a second, slow, test."""
    for page in pages():
        markers = [b["marker"] for b in blocks(page.read_text())]
        name = page.relative_to(DOCS if DOCS in page.parents else ROOT).as_posix()
        if any(m != "skip" for m in markers):
            yield pytest.param(page, False, id=name)
        if "slow" in markers:
            yield pytest.param(page, True, id=f"{name}-with-slow-blocks", marks=pytest.mark.slow)


@pytest.fixture(scope="module")
def page_process():
    """One child per page, forked from the sweep's fork server (bendoframe and its plugins
    imported, no optional package): a page costs a fork, not an interpreter's start."""
    with ProcessPoolExecutor(max_workers=1, mp_context=pool_context(), max_tasks_per_child=1) as pool:
        yield pool


@pytest.mark.parametrize(("page", "with_slow"), list(page_params()))
def test_code_blocks_run_and_print_what_they_claim(page: Path, with_slow: bool, tmp_path, page_process) -> None:
    # in tmp_path: a page may write files
    failure = page_process.submit(run_hiding, str(page), with_slow, str(tmp_path)).result()
    assert failure is None, failure


def test_an_extra_is_granted_once_the_text_names_it():
    assert named_extras("pip install -e '.[plots,sweep]'") == {"plots", "sweep"}
    assert named_extras("python -m pip install 'bendoframe[units]'") == {"units"}
    assert named_extras('pip install -e ".[test]" runs the suite') == set()  # a tool, not a feature
    assert named_extras("pip install 'bendoframe[all]'") == set(EXTRAS) - {"all"}
    # an extra brings what its packages need: convergence's matplotlib brings pillow
    assert {"matplotlib", "PIL", "tqdm"} <= importable(frozenset({"convergence"}))
    assert "pandas" not in importable(frozenset({"convergence"}))


def test_a_page_that_draws_without_naming_an_extra_fails(tmp_path: Path, page_process) -> None:
    page = tmp_path / "draws.md"
    page.write_text("```python\nimport bendoframe as bf\nprint(bf.__version__)  # ...\n```\n"
                    "Drawing:\n\n```python\nimport matplotlib\n```\n")
    failure = page_process.submit(run_hiding, str(page), False, str(tmp_path)).result()
    assert failure is not None and "ModuleNotFoundError" in failure and "matplotlib" in failure
    page.write_text(page.read_text().replace("Drawing:", "Drawing needs `pip install 'bendoframe[plots]'`:"))
    assert page_process.submit(run_hiding, str(page), False, str(tmp_path)).result() is None


def test_marker_syntax_is_understood() -> None:
    text = "% test: skip (needs data)\n```python\nraise SystemExit\n```\n```python\nx = 1\n```\n"
    found = blocks(text)
    assert [b["marker"] for b in found] == ["skip", None]
    assert found[1]["code"] == "x = 1\n"


@pytest.mark.parametrize(
    ("printed", "claim"),
    [
        ("0.97205", "0.97205"),
        ("0.9720549", "0.97205"),  # within half a unit of the last digit shown
        ("reached_x1 0.972", "reached_x1 0.972: prose may follow"),
        ("51.42857142857143", "51.4285..."),  # the leading digits
        ("1.3e-15", "< 1e-12: round-off"),
        ("failed volume would drift by 1.1e-06 at t=4.00046, beyond", "failed volume would drift by 1.1e-06 ..."),
        ("x_-(0) = -0.1 must be >= 0 (the drop)", "x_-(0) = -0.1 must be >= 0 ..."),  # >= is prose
    ],
)
def test_a_true_claim_passes(printed: str, claim: str) -> None:
    check_claim(printed, claim)


@pytest.mark.parametrize(
    ("printed", "claim"),
    [
        ("0.97211", "0.97205"),  # a digit shown is wrong
        ("0.9720551", "0.97205"),  # just past half a unit
        ("51.4286", "51.4285..."),
        ("pinned 0.72", "reached_x1 0.72"),
        ("2e-12", "< 1e-12"),
        ("reached_x1", "0.97"),  # a number claimed where a word is printed
    ],
)
def test_a_false_claim_fails(printed: str, claim: str) -> None:
    with pytest.raises(ClaimError):
        check_claim(printed, claim)


def test_a_page_whose_claim_is_wrong_fails(tmp_path: Path) -> None:
    page = tmp_path / "wrong.md"
    page.write_text("```python\nfor k in (1, 2):\n    print(k / 3)  # 0.333; 0.667\n```\n"
                    "```python\nprint(round(2 / 3, 3))  # 0.666\n```\n")
    with pytest.raises(ClaimError, match="line 6"):
        run_page(page)
