"""Every numeric field with every kind of wrong value (in TOML, JSON and YAML files and
through --set), and seeded random families: valid scenes that must run physically, random
--set strings and random bytes as scene files."""

from __future__ import annotations

import json

import numpy as np

from hostile_cases.case import Case
from hostile_cases.fixtures import Fixtures
from hostile_cases.scenes import CHEAP, toml_scene, with_field

FIELDS = ("drop.volume", "drop.x_plus", "physics.bendability", "run.t_end", "run.touch_gap", "run.profiles",
          "run.profile_points", "run.max_wall_s", "run.equilibrium_speed", "numerics.rtol", "numerics.atol",
          "numerics.max_steps", "numerics.max_volume_drift", "numerics.discretiser.degree",
          "channel.geometry.alpha")
BAD = {"negative": -1.0, "nan": float("nan"), "inf": float("inf"), "minus-inf": float("-inf"), "string": "0.1",
       "bool": True, "list": [0.1], "table": {"x": 1}, "huge": 1e300}
SET_BAD = {"negative": "-1", "nan": "nan", "string": '"0.1"', "list": "[0.1]", "huge-int": "9" * 400}
SEED = 20261224
ANY = ("refused", "ok", "failed-status")  # the result file then decides
#: Wrong kinds of value that are right for a field: a non-wetting drop has nu < 0 (docs/scenes.md).
ALLOWED = {("physics.bendability", "negative")}


def _base(key: str) -> dict:
    base = json.loads(json.dumps(CHEAP))
    if key.startswith("channel.geometry"):
        base["channel"]["geometry"] = {"name": "linear-taper", "alpha": 0.1}
    return base


def _fields() -> list[Case]:
    out = []
    for key in FIELDS:
        for name, value in BAD.items():
            if key == "run.max_wall_s" and name == "huge" or key == "numerics.max_steps" and name == "huge":
                continue  # within range (1e7 and 1e9 are the limits) only as written; 1e300 is refused anyway
            data = with_field(key, value, _base(key))
            finite = name not in ("nan", "inf", "minus-inf")
            fmt = "json" if finite and (FIELDS.index(key) + len(name)) % 2 else "toml"
            text = json.dumps(data) if fmt == "json" else toml_scene(data)
            expect = ANY if name == "huge" or (key, name) in ALLOWED else ("refused",)
            out.append(Case(f"field/{key}-{name}", "numeric-field", "run", ["run", f"s.{fmt}", "-o", "r.npz"],
                            expect, files={f"s.{fmt}": text}, result="r.npz"))
        for name, value in SET_BAD.items():
            out.append(Case(f"field/set-{key}-{name}", "numeric-field", "run",
                            ["run", "s.toml", "-o", "r.npz", "--set", f"{key}={value}"],
                            ANY if (key, name) in ALLOWED else ("refused",),
                            files={"s.toml": toml_scene(_base(key))}, result="r.npz"))
    return out


def _valid(rng: np.random.Generator, n: int) -> list[Case]:
    out = []
    for i in range(n):
        volume = float(rng.uniform(0.05, 0.5))
        data = json.loads(json.dumps(CHEAP))
        data["drop"] = {"volume": round(volume, 4), "x_plus": round(float(rng.uniform(volume + 0.05, 0.95)), 4)}
        data["physics"]["bendability"] = round(float(rng.uniform(0.5, 20.0)), 3)
        data["run"]["t_end"] = round(float(rng.uniform(0.01, 0.3)), 4)
        if rng.random() < 0.3:
            data["channel"]["geometry"] = {"name": "linear-taper", "alpha": round(float(rng.uniform(-0.2, 0.2)), 3)}
        if rng.random() < 0.3:
            data["numerics"] = {"discretiser": {"name": "finite-volume", "cells": int(rng.integers(16, 40))}}
        out.append(Case(f"random-scene/valid-{i}", "random-scene", "run", ["run", "s.toml", "-o", "r.npz"],
                        ("ok",), files={"s.toml": toml_scene(data)}, result="r.npz", outputs=["r.npz"]))
    return out


def _sets(rng: np.random.Generator, n: int) -> list[Case]:
    keys = [*FIELDS, "drop", "physics.wetting", "numerics.method", "numerics.discretiser", "run.output", "x.y.z"]
    values = ["0", "1", "-0.0", "1e-300", "0.5", '"a"', "[]", "{}", "true", "nan", "1_0", "0x10", "'x'", "[1, [2]]",
              "{a = 1}", "1e309", '"' + "é" * 50 + '"', "2024-01-01", "0.3.4", "--"]
    out = []
    for i in range(n):
        key, value = keys[rng.integers(len(keys))], values[rng.integers(len(values))]
        out.append(Case(f"random-scene/set-{i}", "random-set", "run",
                        ["run", "s.toml", "-o", "r.npz", "--set", f"{key}={value}"],
                        ("ok", "refused", "failed-status"), files={"s.toml": toml_scene(CHEAP)}, result="r.npz"))
    return out


def _bytes(rng: np.random.Generator, n: int) -> list[Case]:
    text = toml_scene(CHEAP).encode()
    out = []
    for i in range(n):
        junk = bytearray(text)
        for _ in range(int(rng.integers(1, 8))):
            junk[int(rng.integers(len(junk)))] = int(rng.integers(256))
        suffix = ("toml", "json", "yaml")[i % 3]
        out.append(Case(f"random-scene/bytes-{i}", "random-bytes", "run", ["run", f"s.{suffix}", "-o", "r.npz"],
                        ("ok", "refused", "failed-status"), files={f"s.{suffix}": bytes(junk)}, result="r.npz"))
    return out


def cases(fx: Fixtures) -> list[Case]:
    rng = np.random.default_rng(SEED)
    return _fields() + _valid(rng, 40) + _sets(rng, 40) + _bytes(rng, 30)
