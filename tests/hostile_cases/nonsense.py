"""Nonsense that must be refused, and YAML 1.1 readings that must not happen: duplicate
keys, implicit octal, strings for numbers, laboratory lengths in the wrong unit, sweep axes
that name no field, a figure whose every case failed, out-of-range command options."""

from __future__ import annotations

import json

from hostile_cases.case import Case
from hostile_cases.fixtures import Fixtures
from hostile_cases.scenes import CHEAP_TOML, SWEEP_TOML

LAB_TOML = """\
[laboratory]
youngs_modulus = 63e9
strip_thickness = 180e-6
wall_separation = 430e-6
length = 27e-3
width = 5e-3
viscosity = 0.048
surface_tension = 0.022
contact_angle = 0.0
drop_volume = 15.0

[drop]
x_plus = 0.7

[run]
t_end = 0.05
"""
WRONG_UNITS = {"length": "27.0", "strip_thickness": "180.0", "wall_separation": "430.0", "width": "5.0",
               "drop_volume": "15e-9", "viscosity": "48.0", "surface_tension": "22.0",
               "youngs_modulus": "63.0", "strip_thickness-mm": "0.18"}
YAML_BASE = ("channel: {support: clamped-free, geometry: parallel}\ndrop: {volume: 0.3, x_plus: 0.7}\n"
             "physics: {bendability: 5.0}\nrun: {t_end: 0.05}\n")


def _case(name: str, command: str, argv: list[str], expect: tuple[str, ...], files: dict, **kw) -> Case:
    return Case(f"nonsense/{name}", "nonsense", command, argv, expect, files=files, **kw)


def _duplicates() -> list[Case]:
    dup_json = {
        "json-dup-volume": '{"drop": {"volume": 0.3, "x_plus": 0.7, "volume": 0.5}, "run": {"t_end": 0.05}}',
        "json-dup-table": '{"drop": {"volume": 0.3, "x_plus": 0.7}, "drop": {"volume": 0.2, "x_plus": 0.7}}',
        "json-dup-top": '{"run": {"t_end": 0.05}, "run": {"t_end": 1.0}, "drop": {"volume": 0.3, "x_plus": 0.7}}',
    }
    out = [_case(k, "run", ["run", "s.json", "--no-save"], ("refused",), {"s.json": v}) for k, v in dup_json.items()]
    dup_yaml = {
        "yaml-dup-volume": YAML_BASE.replace("volume: 0.3", "volume: 0.3, volume: 0.5"),
        "yaml-dup-table": YAML_BASE + "drop: {volume: 0.2, x_plus: 0.7}\n",
        "yaml-dup-block": "drop:\n  volume: 0.3\n  x_plus: 0.7\n  volume: 0.1\nrun:\n  t_end: 0.05\n",
    }
    out += [_case(k, "run", ["run", "s.yaml", "--no-save"], ("refused",), {"s.yaml": v}) for k, v in dup_yaml.items()]
    out.append(_case("sweep-json-dup-axis", "sweep", ["sweep", "sw.json", "-j", "1", "--no-progress"], ("refused",),
                     {"s.toml": CHEAP_TOML, "sw.json": '{"sweep": {"base": "s.toml"}, "axes": '
                      '{"physics.bendability": [1.0], "physics.bendability": [2.0]}}'}))
    return out


def _yaml_11() -> list[Case]:
    fv = "numerics: {discretiser: {name: finite-volume, cells: %s}}\n"
    readings = {  # text -> (dotted key, the value YAML 1.2 gives, or None: a string to refuse)
        "octal-cells": (fv % "010", "numerics.discretiser.cells", 10),
        "octal-0o-cells": (fv % "0o20", "numerics.discretiser.cells", 16),
        "rtol-1e-5": ("numerics: {rtol: 1e-5}\n", "numerics.rtol", 1e-5),
        "volume-3e-1": (None, "drop.volume", 0.3),
        "hex-bendability": ("physics: {bendability: 0x10}\n", "physics.bendability", 16.0),
        "sexagesimal-t-end": ("run: {t_end: 1:30}\n", None, None),
        "underscore-t-end": ("run: {t_end: 1_000}\n", None, None),
        "yes-richardson": ("numerics: {richardson: yes}\n", None, None),
        "on-richardson": ("numerics: {richardson: on}\n", None, None),
    }
    out = []
    for name, (extra, key, value) in readings.items():
        text = YAML_BASE.replace("volume: 0.3", "volume: 3e-1") if extra is None else _merge_yaml(extra)
        expect = ("ok",) if key else ("refused",)
        out.append(_case(f"yaml11-{name}", "run", ["run", "s.yaml", "-o", "r.npz"], expect, {"s.yaml": text},
                         result="r.npz", scene_values={key: value} if key else {}))
    return out


def _merge_yaml(extra: str) -> str:
    table = extra.split(":", 1)[0]
    lines = [line for line in YAML_BASE.splitlines() if not line.startswith(table + ":")]
    return "\n".join(lines) + "\n" + extra


def _lab() -> list[Case]:
    out = [_case("lab-plausible", "run", ["run", "s.toml", "-o", "r.npz"], ("ok",), {"s.toml": LAB_TOML},
                 result="r.npz")]
    for field, value in WRONG_UNITS.items():
        name = field.split("-")[0]
        text = "\n".join(f"{name} = {value}" if line.startswith(name + " ") else line
                         for line in LAB_TOML.splitlines()) + "\n"
        out.append(_case(f"lab-{field}-wrong-unit", "run", ["run", "s.toml", "--no-save"],
                         ("refused",), {"s.toml": text}))
    return out


def _axes() -> list[Case]:
    out = []
    for key in ("physics.bendabilty", "drop.nope", "nope", "numerics.discretiser.nope", "run.t_end.x",
                "physics.wetting.nope", ""):
        sw = SWEEP_TOML.replace("physics.bendability", key)
        out.append(_case(f"sweep-axis-{key or 'empty'}", "sweep", ["sweep", "sw.toml", "-o", "out", "-j", "1",
                                                                   "--no-progress"],
                         ("refused",), {"s.toml": CHEAP_TOML, "sw.toml": sw}))
    # every case refused by its scene: exit 1 or a refusal; one of two: that case fails alone (docs/sweeps.md)
    for values, expect in (('["a", "b"]', ("refused", "failed-status")), ("[]", ("refused",)),
                           ("[-1.0, 2.0]", ("ok", "refused")), ("5.0", ("refused",)),
                           ('[{x = 1}]', ("refused", "failed-status"))):
        sw = SWEEP_TOML.replace("[2.0, 5.0]", values)
        out.append(_case(f"sweep-values-{json.dumps(values)[1:-1][:12]}", "sweep",
                         ["sweep", "sw.toml", "-o", "out", "-j", "1", "--no-progress"], expect,
                         {"s.toml": CHEAP_TOML, "sw.toml": sw}))
    return out


def _figures() -> list[Case]:
    out = []
    for name, extra in (("max-wall-tiny", ["--max-wall", "1e-6"]), ("max-steps", ["--rtol", "1e-14"])):
        out.append(_case(f"figure-all-failed-{name}", "figure", ["figure", "fig3", "--quick", "-o", "f", "-j", "1",
                                                                 "--no-progress", *extra],
                         ("failed-status", "refused", "ok"), {}, forbid=[] if name == "max-steps" else ["f/fig3.png"],
                         timeout=120))
    return out


def _options() -> list[Case]:
    s = {"s.toml": CHEAP_TOML}
    fit = ["fit", "s.toml", "track.csv", "--free", "physics.bendability=1:20", "--no-profile", "-j", "1"]
    post = [*fit, "--posterior"]
    table = {
        "fit": [(post, ["--walkers", w]) for w in ("1", "0", "-3", "2.5")]
        + [(post, ["--burn", b]) for b in ("-5", "6000", "nan")] + [(post, ["--steps", "400", "--burn", "600"])]
        + [(post, ["--steps", s_]) for s_ in ("0", "-1", "1e9")]
        + [(fit, ["--starts", v]) for v in ("0", "-1")] + [(fit, ["--f-scale", v]) for v in ("-1", "0", "nan")]
        + [(fit, ["-j", v]) for v in ("0", "-2")],
        "animate": [(["animate", "r.npz", "-o", "a.gif"], [o, v]) for o in ("--fps", "--duration")
                    for v in ("0", "-1", "nan", "inf", "1e9")],
        "plot": [(["plot", "r.npz", "-o", "p.png"], ["--snapshots", v]) for v in ("0", "-1", "1000000", "x")],
        "convergence": [(["convergence", "s.toml", "--out", "c"], [o, v]) for o, v in (
            ("--resolutions", "a,b"), ("--resolutions", "0"), ("--resolutions", "-4"), ("--resolutions", ""),
            ("--rtol", "2"), ("--rtol", "0"), ("--rtol", "nan"), ("--quantity", "t_X:2"), ("--quantity", "bogus"),
            ("--quantity", "wall_shape:-1"), ("--atol-ratio", "-1"), ("--budget", "-1"), ("--budget", "nan"),
            ("--repeat", "0"), ("--order", "-1"), ("--order", "nan"), ("--run-budget", "0"),
            ("--methods", "Euler"), ("--discretisers", "nope"))],
        "figure": [(["figure", "fig3", "--quick", "-o", "f"], [o, v]) for o, v in (
            ("--resolution", "0"), ("--resolution", "-1"), ("--rtol", "5"), ("--max-wall", "-1"), ("--max-wall", "0"),
            ("-j", "0"), ("--discretiser", "nope"), ("--lab", "missing.csv"))],
        "sweep": [(["sweep", "sw.toml", "-o", "out", "--no-progress"], ["-j", v]) for v in ("0", "-1", "x")],
    }
    out = []
    for command, rows in table.items():
        for i, (head, extra) in enumerate(rows):
            files = {**s, "sw.toml": SWEEP_TOML} if command == "sweep" else dict(s)
            out.append(_case(f"option-{command}-{i}-{extra[0].lstrip('-')}-{extra[1][:8]}", command, head + extra,
                             ("refused",), files, setup=None))
    return out


def cases(fx: Fixtures) -> list[Case]:
    out = _duplicates() + _yaml_11() + _lab() + _axes() + _figures()
    for case in _options():
        if case.command in ("fit",):
            case.files["track.csv"] = fx.track
        if case.command in ("animate", "plot"):
            case.files["r.npz"] = fx.result
        out.append(case)
    return out
