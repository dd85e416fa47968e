"""``-p`` modules that misbehave: exit, interrupt, raise, register nonsense or break down
in a run. A module's own bug is reported as the plugin's (its traceback, a last line
naming the module, exit 1); a module ending the program (sys.exit) must not pass for a
finished command."""

from __future__ import annotations

from hostile_cases.case import Case
from hostile_cases.fixtures import Fixtures
from hostile_cases.scenes import CHEAP_TOML

HOOK = "from bendoframe.interfaces import MeniscusState, WettingLaw\n" \
       "from bendoframe.interfaces.hookspecs import hookimpl\n"
LAW = HOOK + """
class Law(WettingLaw):
    name = "{name}"

    def pressure(self, state: MeniscusState):
        {body}


@hookimpl
def bendoframe_register_wetting_laws(registry):
    registry.add(Law)
"""
MODULES = {  # name -> (module text, outcomes, use the law in the scene)
    "sys-exit-0": ("import sys\nsys.exit(0)\n", ("refused", "reported-bug"), False),
    "sys-exit-1": ("import sys\nsys.exit(1)\n", ("refused", "reported-bug"), False),
    "sys-exit-2": ("import sys\nsys.exit(2)\n", ("refused", "reported-bug"), False),
    "sys-exit-message": ("import sys\nsys.exit('goodbye')\n", ("refused", "reported-bug"), False),
    "raise-system-exit": ("raise SystemExit\n", ("refused", "reported-bug"), False),
    "raise-keyboard-interrupt": ("raise KeyboardInterrupt\n", ("refused", "reported-bug", "interrupted"), False),
    "raise-runtime-error": ("raise RuntimeError('boom')\n", ("reported-bug",), False),
    "raise-recursion": ("def f():\n    return f()\nf()\n", ("reported-bug",), False),
    "raise-memory-error": ("raise MemoryError\n", ("reported-bug",), False),
    "syntax-error": ("def (:\n", ("refused",), False),
    "prints": ("print('hello from a plugin')\n", ("ok",), False),
    "no-hooks": ("X = 1\n", ("ok",), False),
    "nan-pressure": (LAW.format(name="nan-law", body="return float('nan')"), ("failed-status",), True),
    "raises-in-run": (LAW.format(name="bad-law", body="raise ZeroDivisionError('x')"), ("reported-bug",), True),
    "exits-in-run": (LAW.format(name="exit-law", body="raise SystemExit(0)"), ("reported-bug", "failed-status"),
                     True),
    "returns-string": (LAW.format(name="str-law", body="return 'x'"), ("reported-bug", "failed-status"), True),
    "duplicate-name": (LAW.format(name="equal-angles", body="return -1.0"), ("refused",), False),
    "registers-non-class": (HOOK + "@hookimpl\ndef bendoframe_register_wetting_laws(registry):\n"
                            "    registry.add(5)\n", ("refused", "reported-bug"), False),
    "hook-raises": (HOOK + "@hookimpl\ndef bendoframe_register_wetting_laws(registry):\n"
                    "    raise RuntimeError('in the hook')\n", ("reported-bug",), False),
    "unknown-hook": (HOOK + "@hookimpl\ndef bendoframe_register_nothing(registry):\n    pass\n",
                     ("refused", "reported-bug"), False),
}


def cases(fx: Fixtures) -> list[Case]:
    out = []
    for name, (text, expect, use) in MODULES.items():
        law = text.split('name = "', 1)[1].split('"', 1)[0] if use else None
        sets = ["--set", f'physics.wetting="{law}"'] if law else []
        out.append(Case(f"plugin-module/{name}", "plugin-module", "run",
                        ["-p", "m.py", "run", "s.toml", "-o", "r.npz", *sets], expect,
                        files={"s.toml": CHEAP_TOML, "m.py": text}, result="r.npz",
                        outputs=["r.npz"] if expect == ("ok",) else []))
    for name, arg, expect in (("missing-file", "nope.py", ("refused",)), ("directory", "d", ("refused", "ok")),
                              ("not-python", "m.txt", ("refused",)), ("empty-name", "", ("refused",)),
                              ("long-name", "x" * 300, ("refused",)), ("stdlib-module", "json", ("ok",)),
                              ("dotted-missing", "a.b.c", ("refused",)), ("nul-in-file", "n.py", ("refused",))):
        out.append(Case(f"plugin-module/{name}", "plugin-module", "plugins", ["-p", arg, "plugins"], expect,
                        files={"m.txt": "X = 1\n", "n.py": "X = 1\0\n", "d/__init__.txt": ""}))
    return out
