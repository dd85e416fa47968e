"""Every command's own arguments: the lookup commands (examples, plugins), the skeleton
writer (new-plugin), usage errors, and the inputs each command names that do not exist or
are of the wrong kind."""

from __future__ import annotations

from pathlib import Path

from hostile_cases.case import Case
from hostile_cases.fixtures import Fixtures
from hostile_cases.scenes import CHEAP_TOML, SWEEP_TOML

KINDS = ("discretiser", "effect", "geometry", "observer", "support", "wetting")


def _c(name: str, command: str, argv: list[str], expect: tuple[str, ...], **kw) -> Case:
    return Case(f"commands/{name}", "commands", command, argv, expect, **kw)


def _lookups() -> list[Case]:
    out = [_c("examples-list", "examples", ["examples"], ("ok",)),
           _c("examples-reference", "examples", ["examples", "reference"], ("ok",)),
           _c("plugins-list", "plugins", ["plugins"], ("ok",)),
           _c("plugins-spectral", "plugins", ["plugins", "spectral-pressure"], ("ok",)),
           _c("version", "main", ["--version"], ("ok",)),
           _c("help", "main", ["--help"], ("ok",)),
           _c("no-command", "main", [], ("refused",)),
           _c("bogus-command", "main", ["bogus"], ("refused",)),
           _c("bogus-flag", "main", ["run", "--bogus", "s.toml"], ("refused",), files={"s.toml": CHEAP_TOML})]
    for arg in ("bogus", "example:bogus", "../../etc/passwd", "", "x" * 300, "/etc/passwd"):
        out.append(_c(f"examples-{arg[:20] or 'empty'}", "examples", ["examples", arg], ("refused",)))
    for arg in ("bogus", "", "x" * 300, "../x", "equal_angles"):
        out.append(_c(f"plugins-{arg[:20] or 'empty'}", "plugins", ["plugins", arg], ("refused",)))
    return out


def _skeletons() -> list[Case]:
    out = [_c(f"new-plugin-{kind}", "new-plugin", ["new-plugin", kind, f"my-{kind}"], ("ok",),
              outputs=[f"bendoframe-my-{kind}"]) for kind in KINDS]
    for name in ("Bad", "a b", "-x", "", "a" * 300, "../x", "x/y", "1abc", "a--b", "a-", "é"):
        out.append(_c(f"new-plugin-name-{name[:12] or 'empty'}", "new-plugin", ["new-plugin", "effect", name],
                      ("refused",)))
    out.append(_c("new-plugin-bogus-kind", "new-plugin", ["new-plugin", "bogus", "x"], ("refused",)))
    out.append(_c("new-plugin-existing", "new-plugin", ["new-plugin", "effect", "my-effect"], ("refused",),
                  files={"bendoframe-my-effect/keep.txt": "mine\n"}))
    out.append(_c("new-plugin-dir-missing", "new-plugin", ["new-plugin", "effect", "x", "--dir", "nope/deeper"],
                  ("refused", "ok")))
    return out


def _inputs() -> list[Case]:
    s = {"s.toml": CHEAP_TOML, "sw.toml": SWEEP_TOML, "notes.txt": "hello\n"}
    heads = {"run": ["run"], "plot": ["plot"], "animate": ["animate"], "convergence": ["convergence"],
             "sweep": ["sweep"], "fit": ["fit"]}
    out = []
    for command, head in heads.items():
        tail = ["track.csv", "--free", "physics.bendability"] if command == "fit" else []
        for name, arg in (("missing", "missing.toml"), ("directory", "d"), ("wrong-suffix", "notes.txt"),
                          ("example-bogus", "example:bogus"), ("empty", "")):
            out.append(_c(f"{command}-input-{name}", command, [*head, arg, *tail], ("refused",), files=dict(s),
                          setup=lambda w: (Path(w) / "d").mkdir()))
    for command, flags in {"run": ["--set"], "plot": ["--set"], "sweep": ["--set"], "convergence": ["--set"]}.items():
        for value in ("noequals", "=1", "a..b=1", "drop.volume=", "drop.volume=[", "drop.volume=1e400",
                      "drop=5", "drop.volume.x=1"):
            arg = "sw.toml" if command == "sweep" else "s.toml"
            out.append(_c(f"{command}-set-{value[:14]}", command, [command, arg, *flags, value, "-o",
                                                                  "out" if command == "sweep" else "o.npz" if
                                                                  command == "run" else "o.png"]
                          if command != "convergence" else [command, arg, "--set", value, "--out", "c"],
                          ("refused",), files=dict(s)))
    return out


def cases(fx: Fixtures) -> list[Case]:
    return _lookups() + _skeletons() + _inputs()
