"""The hostile-input harness: every command and the Python API fed bad input, signals,
full disks and misbehaving plugin modules, each case in a fresh interpreter.

    python tests/benchmarks/hostile.py --jobs 2 --json tests/benchmarks/results/hostile.json \
        --markdown docs/figures/hostile.md
    python tests/benchmarks/hostile.py --only loaders/ --jobs 2     # the cases whose name holds this
    python tests/benchmarks/hostile.py --list                      # the cases and their command lines
    python tests/benchmarks/hostile.py --from-json tests/benchmarks/results/hostile.json \
        --markdown docs/figures/hostile.md                         # the tables again, from a report

The cases live in ``tests/hostile_cases`` (one module per class); each states the outcomes
it may have (ok, refused, failed-status, interrupted, reported-bug; see
``hostile_cases.case``). A case gets one verdict: ``handled``, or ``traceback``, ``hang``
(no exit within its timeout), ``accepted-wrongly`` (exit 0 where a refusal was due, or a
physically impossible result), ``data-lost`` (an output asked for missing or half-written,
an input overwritten, a refusal after the work was done) or ``mismatch`` (any other
outcome than the expected ones, e.g. a two-line refusal). Prints the counts per verdict,
class and command and the failing cases' command lines; exits 1 when any case failed.
Cases on a full disk mount a 64 KiB tmpfs and need root (skipped otherwise).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hostile_cases import fixtures
from hostile_cases.catalogue import all_cases
from hostile_cases.checks import FAILURES
from hostile_cases.execute import run_case
from hostile_cases.report import markdown, summary


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--jobs", type=int, default=2, help="cases at once (default 2)")
    parser.add_argument("--json", type=Path, help="write every case's record and the counts here")
    parser.add_argument("--markdown", type=Path, help="write the tables for docs/reliability.md here")
    parser.add_argument("--only", action="append", default=[], help="run the cases whose name holds this")
    parser.add_argument("--every", type=int, default=1, help="of the random families, run every N-th case")
    parser.add_argument("--list", action="store_true", help="list the cases and stop")
    parser.add_argument("--python", default=sys.executable, help="interpreter with bendoframe installed")
    parser.add_argument("--from-json", type=Path, help="run nothing: write --markdown from this report")
    args = parser.parse_args(argv)
    if args.from_json:
        args.markdown.write_text(markdown(json.loads(args.from_json.read_text())))
        return 0
    with tempfile.TemporaryDirectory(prefix="bendoframe-hostile-") as scratch:
        root = Path(scratch)
        fx = fixtures.make(root / "fixtures", args.python)
        cases = [c for c in all_cases(fx) if not args.only or any(s in c.name for s in args.only)]
        cases = [c for i, c in enumerate(cases) if not c.family.startswith("random") or i % args.every == 0]
        if args.list:
            for case in cases:
                print(f"{case.name:55} {'/'.join(case.expect):22} {case.command_line()[:200]}")
            return 0
        start = time.perf_counter()
        with ThreadPoolExecutor(max(1, args.jobs)) as pool:
            records = list(pool.map(lambda c: run_case(c, root / "cases", args.python), cases))
        wall = time.perf_counter() - start
    doc = summary(records, wall, args.jobs, os.getloadavg())
    print(doc["text"])
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({k: v for k, v in doc.items() if k != "text"}, indent=1) + "\n")
    if args.markdown:
        args.markdown.write_text(markdown(doc))
    return 1 if any(r["verdict"] in FAILURES for r in records) else 0


if __name__ == "__main__":
    raise SystemExit(main())
