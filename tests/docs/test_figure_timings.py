"""docs/figures.md's timings and what the runs show are the figures' own files, not typed."""

from __future__ import annotations

import importlib.util
import json
import re

from paths import DOCS


def test_the_figures_page_says_what_the_figures_notes_and_tables_do():
    spec = importlib.util.spec_from_file_location("figure_timings", DOCS / "figures" / "figure_timings.py")
    timings = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(timings)
    assert timings.write(check=True) == 0, "run python docs/figures/figure_timings.py to rewrite the page"


def test_the_trapping_page_counts_what_the_figure_recorded():
    statuses = json.loads((DOCS / "figures" / "trapping.json").read_text())["statuses"]
    said = re.search(r"(\d+) runs trapped, (\d+) escaped, none\s+left moving", (DOCS / "trapping.md").read_text())
    assert said and (int(said[1]), int(said[2])) == (statuses["pinned"], statuses["reached_x1"])
    assert set(statuses) == {"pinned", "reached_x1"}  # none left moving
