"""Sphinx configuration: MyST Markdown pages, the API from numpydoc docstrings.

Build with warnings as errors, as CI does::

    python -m sphinx -W -b html docs docs/_build/html
"""

from __future__ import annotations

import fnmatch
import importlib.metadata
import re
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS.parent))  # autodoc imports bendoframe and the built-in plugins

project = "bendoframe"
author = "the bendoframe authors"
copyright = "2026, the bendoframe authors"
try:
    release = importlib.metadata.version("bendoframe")
except importlib.metadata.PackageNotFoundError:  # a source tree that was never installed
    release = "0+unknown"

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",  # MathJax copied into the site: equations render offline
]
source_suffix = {".md": "markdown"}
root_doc = "index"
# figures/*.md are fragments that pages include (a generated table), not pages
exclude_patterns = ["_build", "**/_build", "README.md", "figures/*.md"]

# MyST: $...$ and $$...$$ math, \begin{align} blocks, ::: fences, definition lists, and
# anchors on headings down to ### so pages can link to a hook's section.
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
myst_dmath_double_inline = True

# numpydoc-style docstrings (Parameters / Returns / Notes / References).
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_rtype = False
autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_default_options = {"members": True, "show-inheritance": True}

html_theme = "alabaster"
html_title = f"bendoframe {release}"

# -- the table of contents ------------------------------------------------------------------
# Pages are found on disk, so a new page joins the site without editing index.md; these
# patterns give the reading order, pages matching none follow alphabetically, and the
# API reference comes last.
PAGE_ORDER = [
    "tutorial",
    "looking-at-a-run",
    "model",
    "scenes",
    "trains",
    "trains-model",
    "observers",
    "trains",
    "sweep*",
    "plugin_guide",
    "plugin_hooks",
    "architecture",
    "plugins/index",
    "plugins/*",
    "effects/index",
    "effects/*",
    "trapping",
    "experiments",
    "fitting",
    "accuracy",
    "stability",
    "integrator",
    "performance",
    "reliability",
    "figures*",
]
LAST = ["api"]
_PLACEHOLDER = "% pages: filled in by docs/conf.py (PAGE_ORDER)"


def on_disk(docs: Path = DOCS) -> list[str]:
    """Every page's docname (``effects/index``) under ``docs`` (not the fragments in figures/)."""
    return sorted(
        p.relative_to(docs).with_suffix("").as_posix()
        for p in docs.rglob("*.md")
        if "_build" not in p.parts and p.name != "README.md" and p.parent != docs / "figures"
    )


def ordered_pages(found: list[str] | set[str] | None = None) -> list[str]:
    """The pages other than the index, in :data:`PAGE_ORDER` (default: those on disk)."""
    found = sorted(set(on_disk() if found is None else found) - {"index"})
    ordered = []
    for pattern in PAGE_ORDER:
        for name in found:
            if (
                name not in ordered
                and fnmatch.fnmatchcase(name, pattern)
                and ("/" in pattern or "/" not in name)
            ):
                ordered.append(name)
    last = [name for name in LAST if name in found]
    return ordered + [name for name in found if name not in ordered and name not in last] + last


def _fill_toctree(app, docname: str, source: list[str]) -> None:
    if docname == "index":  # the pages Sphinx found, not the disk now: others may be writing
        source[0] = source[0].replace(_PLACEHOLDER, "\n".join(ordered_pages(app.env.found_docs)))


# -- plain-text docstrings ------------------------------------------------------------------
# The code's docstrings are written to be read in a terminal: "x_-", "|nu|". In
# reStructuredText "x_" followed by "-" is a link and "|...|" a substitution, so escape
# them everywhere outside ``literals``, :roles:`...` and math.
_LITERAL = re.compile(r"(``.*?``|:[a-z:]+:`[^`]*`|`[^`]*`_?)")
_LINK_LIKE = re.compile(r"(\w)_(?=[-+\s,.;:)\]]|$)")


def _escape(text: str) -> str:
    parts = _LITERAL.split(text)
    for i in range(0, len(parts), 2):  # even entries lie outside literals
        parts[i] = _LINK_LIKE.sub(r"\1\\_", parts[i].replace("|", r"\|"))
    return "".join(parts)


def _escape_docstring(app, what, name, obj, options, lines: list[str]) -> None:
    in_literal_block = False
    for i, line in enumerate(lines):
        stripped = line.strip()
        if in_literal_block and stripped and not line.startswith((" ", "\t")):
            in_literal_block = False
        if not in_literal_block:
            lines[i] = _escape(line)
        if stripped.endswith("::"):
            in_literal_block = True


def setup(app) -> None:
    app.connect("source-read", _fill_toctree)
    app.connect("autodoc-process-docstring", _escape_docstring)
