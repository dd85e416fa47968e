"""The hostile-input harness (tests/benchmarks/hostile.py) over every hand-written case
and every third case of its random families: no traceback, no hang, nothing accepted
wrongly, no data lost, and no other outcome than the one each case expects."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from paths import TESTS

HARNESS = TESTS / "benchmarks" / "hostile.py"


@pytest.mark.slow
@pytest.mark.timeout(1800)  # about 600 cases of about a second each, two at a time, on a loaded machine
def test_hostile_inputs_are_all_handled(tmp_path):
    report = tmp_path / "hostile.json"
    done = subprocess.run([sys.executable, str(HARNESS), "--jobs", "2", "--every", "3", "--json", str(report)],
                          capture_output=True, text=True, check=False)
    doc = json.loads(report.read_text())
    failing = "\n".join(f"[{r['verdict']}] {r['name']}: {r['detail']}\n  $ {r['command_line'][:200]}"
                        for r in doc["failing"])
    assert doc["cases"] > 500
    for verdict in ("traceback", "hang", "accepted-wrongly", "data-lost", "mismatch"):
        assert doc["verdicts"][verdict] == 0, f"{doc['verdicts']}\n{failing}"
    assert done.returncode == 0, done.stdout[-2000:]
