"""The harness's counts: per verdict, per class and per command; the failing cases'
command lines; and the Markdown tables docs/reliability.md includes, written from them."""

from __future__ import annotations

import platform
import time
from collections import Counter, defaultdict

from hostile_cases.checks import FAILURES

VERDICTS = ("handled", *FAILURES, "skipped")


def summary(records: list[dict], wall_s: float, jobs: int, load: tuple[float, ...]) -> dict:
    """The report as a JSON-able dict, with its text under ``text``."""
    verdicts = Counter(r["verdict"] for r in records)
    by_family: dict[str, Counter] = defaultdict(Counter)
    by_command: dict[str, Counter] = defaultdict(Counter)
    for r in records:
        by_family[r["family"]][r["verdict"]] += 1
        by_command[r["command"]][r["verdict"]] += 1
    failing = [r for r in records if r["verdict"] in FAILURES]
    doc = {
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "machine": f"{platform.machine()}, {platform.python_version()}",
        "cases": len(records), "wall_s": round(wall_s, 1), "jobs": jobs,
        "load_average": [round(x, 2) for x in load],
        "verdicts": {v: verdicts.get(v, 0) for v in VERDICTS},
        "by_family": {k: dict(v) for k, v in sorted(by_family.items())},
        "by_command": {k: dict(v) for k, v in sorted(by_command.items())},
        "failing": failing, "records": records,
    }
    lines = [f"{len(records)} cases in {wall_s:.0f} s ({jobs} at once, load {load[0]:.1f}): "
             + ", ".join(f"{verdicts.get(v, 0)} {v}" for v in VERDICTS)]
    lines += _table(doc["by_family"], "class") + _table(doc["by_command"], "command")
    if failing:
        lines.append("\nfailing cases:")
        for r in failing:
            lines.append(f"  [{r['verdict']}] {r['name']}: {r['detail']}\n      $ {r['command_line'][:240]}")
    doc["text"] = "\n".join(lines)
    return doc


def _table(counts: dict[str, dict], head: str) -> list[str]:
    rows = [f"\n{head:22}" + "".join(f"{v:>17}" for v in VERDICTS)]
    for key, row in counts.items():
        rows.append(f"{key:22}" + "".join(f"{row.get(v, 0):>17}" for v in VERDICTS))
    return rows


def markdown(doc: dict) -> str:
    """Two tables (cases per class and command; verdicts per class) and the total line."""
    records = doc["records"]
    commands = sorted({r["command"] for r in records})
    families = sorted({r["family"] for r in records})
    grid: dict[tuple[str, str], int] = Counter((r["family"], r["command"]) for r in records)
    head = (f"Measured {doc['date']} ({doc['machine']}): {doc['cases']} cases in {doc['wall_s']:.0f} s, "
            f"{doc['jobs']} at once, load average {doc['load_average'][0]}.")
    out = [head, "",
           "| class | " + " | ".join(f"`{c}`" for c in commands) + " | all |",
           "|---|" + "---:|" * (len(commands) + 1)]
    for fam in families:
        cells = [str(grid.get((fam, c), "")) for c in commands]
        out.append(f"| {fam} | " + " | ".join(cells) + f" | {sum(grid.get((fam, c), 0) for c in commands)} |")
    out.append("| all | " + " | ".join(str(sum(grid.get((f, c), 0) for f in families)) for c in commands)
               + f" | {len(records)} |")
    used = [v for v in VERDICTS if doc["verdicts"].get(v) or v in ("handled", *FAILURES)]
    out += ["", "| class | " + " | ".join(used) + " |", "|---|" + "---:|" * len(used)]
    for fam in families:
        row = doc["by_family"][fam]
        out.append(f"| {fam} | " + " | ".join(str(row.get(v, 0)) for v in used) + " |")
    out.append("| all | " + " | ".join(str(doc["verdicts"].get(v, 0)) for v in used) + " |")
    return "\n".join(out) + "\n"
