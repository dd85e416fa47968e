"""The scenes the cases start from: cheap (a short t_end of the paper's reference drop)
unless a case needs a run long enough to interrupt."""

from __future__ import annotations

import json
import math

#: The reference drop (nu = 5, V_hat = 0.3, x_+(0) = 0.7) to t = 0.05: about 30 steps.
CHEAP = {
    "channel": {"support": "clamped-free", "geometry": "parallel"},
    "drop": {"volume": 0.3, "x_plus": 0.7},
    "physics": {"bendability": 5.0, "wetting": "equal-angles"},
    "run": {"t_end": 0.05},
}

CHEAP_TOML = """\
[channel]
support = "clamped-free"
geometry = "parallel"

[drop]
volume = 0.3
x_plus = 0.7

[physics]
bendability = 5.0
wetting = "equal-angles"

[run]
t_end = 0.05
"""

#: The reference case run with the paper's finite-volume scheme at fine cells and tight
#: tolerances to its end: several seconds of integration, long enough to interrupt.
LONG_TOML = CHEAP_TOML.replace("t_end = 0.05", "t_end = 1000.0") + """
[numerics]
rtol = 1e-10
atol = 1e-12

[numerics.discretiser]
name = "finite-volume"
cells = 300
"""

#: A sweep of the cheap scene over two bendabilities (its base is s.toml beside it).
SWEEP_TOML = """\
[sweep]
base = "s.toml"

[axes]
"physics.bendability" = [2.0, 5.0]
"""


def toml_value(value: object) -> str:
    """``value`` written as a TOML value (floats as Python writes them, nan and inf bare)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if value in (float("inf"), float("-inf")):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{k} = {toml_value(v)}" for k, v in value.items()) + " }"
    raise TypeError(type(value))


def toml_scene(data: dict) -> str:
    """A scene mapping of tables (one level of sub-tables written inline) as TOML text."""
    lines = []
    for table, body in data.items():
        lines.append(f"[{table}]")
        lines += [f"{json.dumps(k)} = {toml_value(v)}" for k, v in body.items()]
        lines.append("")
    return "\n".join(lines)


def with_field(key: str, value: object, base: dict | None = None) -> dict:
    """A deep copy of ``base`` (default: the cheap scene) with dotted ``key`` set."""
    data = json.loads(json.dumps(base or CHEAP))
    *path, last = key.split(".")
    node = data
    for part in path:
        if not isinstance(node.get(part), dict):
            node[part] = {} if part not in node else {"name": node[part]}
        node = node[part]
    node[last] = value
    return data
