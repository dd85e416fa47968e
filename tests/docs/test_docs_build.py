"""The documentation site builds with warnings as errors (as CI builds it)."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest
from paths import DOCS

pytest.importorskip("sphinx", reason="the docs extra is not installed: pip install -e '.[docs]'")
pytest.importorskip(
    "myst_parser", reason="the docs extra is not installed: pip install -e '.[docs]'"
)



def test_sphinx_builds_without_warnings(tmp_path: Path) -> None:
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "sphinx",
            "-W",
            "--keep-going",
            "-q",
            "-b",
            "html",
            "-d",
            str(tmp_path / "doctrees"),
            str(DOCS),
            str(tmp_path / "html"),
        ],
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert out.returncode == 0, out.stderr
    html = (tmp_path / "html" / "plugin_hooks.html").read_text()
    assert "bendoframe_register_supports" in html
    api = (tmp_path / "html" / "api.html").read_text()
    assert "check_plugin" in api  # autodoc imported the modules and rendered their docstrings
    # MathJax is bundled (sphinx-mathjax-offline): equations render without a network
    model = (tmp_path / "html" / "model.html").read_text()
    assert 'src="_static/mathjax/tex-chtml.js"' in model and "cdn.jsdelivr" not in model
    assert (tmp_path / "html" / "_static" / "mathjax" / "tex-chtml.js").is_file()


def test_every_page_is_in_the_table_of_contents() -> None:
    """The toctree is built from the pages on disk, so none is left out (Sphinx would warn)."""
    spec = importlib.util.spec_from_file_location("bendoframe_docs_conf", DOCS / "conf.py")
    conf = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(conf)
    listed = conf.ordered_pages()
    assert set(listed) == set(conf.on_disk()) - {"index"} and len(listed) == len(set(listed))
    assert listed[0] == "tutorial" and listed[-1] == "api"
