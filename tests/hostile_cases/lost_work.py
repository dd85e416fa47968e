"""Finished work thrown away, inputs overwritten: outputs must be checked before the
work (a refusal later than ``refuse_within`` seconds came after it), and no output may
name an input."""

from __future__ import annotations

import os
from pathlib import Path

from hostile_cases.case import Case
from hostile_cases.fixtures import Fixtures
from hostile_cases.scenes import CHEAP, CHEAP_TOML, SWEEP_TOML, toml_scene, with_field

#: The reference drop to its end: a convergence study or a fit of it takes many seconds.
FULL_TOML = toml_scene(with_field("run.t_end", 1000.0, CHEAP))
#: Startup and the checks take about a second; the work itself many (on a loaded machine).
SOON = 6.0
BAD_OUTPUTS = {"file": "f.txt/sub", "dev-null": "/dev/null", "dir": "d", "proc": "/proc/version",
               "long-name": "x" * 300}


def _setup(workdir: Path) -> None:
    (workdir / "f.txt").write_text("not a directory\n")
    (workdir / "d").mkdir()


def _case(name: str, command: str, argv: list[str], files: dict, **kw) -> Case:
    kw.setdefault("setup", _setup)
    if "refuse_within" in kw:
        kw.setdefault("timeout", 3 * SOON)
    return Case(f"lost-work/{name}", "lost-work", command, argv, kw.pop("expect", ("refused",)),
                files=files, **kw)


def _late_checks(fx: Fixtures) -> list[Case]:
    out = []
    full = {"s.toml": FULL_TOML, "track.csv": fx.track}
    for key, path in BAD_OUTPUTS.items():
        target = path
        if key != "dir":
            out.append(_case(f"convergence-out-{key}", "convergence",
                             ["convergence", "s.toml", "--out", target, "--budget", "30", "--no-progress"],
                             full, refuse_within=SOON))
        png = target if key != "dir" else "d"
        out.append(_case(f"fit-plot-{key}", "fit", ["fit", "s.toml", "track.csv", "--free",
                                                     "physics.bendability=1:20,t0", "--plot", png, "-j", "1"],
                         full, refuse_within=SOON))
        out.append(_case(f"fit-corner-{key}", "fit", ["fit", "s.toml", "track.csv", "--free",
                                                       "physics.bendability=1:20", "--posterior", "--steps",
                                                       "200", "--corner", png, "-j", "1", "--no-profile"],
                         full, refuse_within=SOON))
    out.append(_case("fit-plot-bad-suffix", "fit", ["fit", "s.toml", "track.csv", "--free",
                                                    "physics.bendability=1:20,t0", "--plot", "p.txt", "-j", "1"],
                     full, refuse_within=SOON))
    for profiles, points in ((100_000, 100_000), (50_000, 50_000), (20_000, 20_000), (100_000, 3000)):
        out.append(_case(f"profiles-{profiles}x{points}", "run",
                         ["run", "s.toml", "-o", "r.npz", "--set", f"run.profiles={profiles}",
                          "--set", f"run.profile_points={points}"], full, refuse_within=SOON,
                         result="r.npz", expect=("refused", "ok")))
    return out


def _overwrites(fx: Fixtures) -> list[Case]:
    s = {"s.toml": CHEAP_TOML}
    json_scene = {"s.json": __import__("json").dumps(CHEAP)}
    out = [
        _case("run-o-scene", "run", ["run", "s.toml", "-o", "s.toml"], s),
        _case("run-o-scene-dot", "run", ["run", "s.toml", "-o", "./s.toml"], s),
        _case("run-o-scene-json", "run", ["run", "s.json", "-o", "s.json"], json_scene),
        _case("run-o-default-is-dir", "run", ["run", "s.toml"], s,
              setup=lambda w: (w / "s.npz").mkdir()),
        _case("plot-o-result", "plot", ["plot", "r.npz", "-o", "r.npz"], {"r.npz": fx.result}),
        _case("plot-o-scene", "plot", ["plot", "s.toml", "-o", "s.toml"], s),
        _case("animate-o-result", "animate", ["animate", "r.npz", "-o", "r.npz"], {"r.npz": fx.result}),
        _case("sweep-o-scene", "sweep", ["sweep", "sw.toml", "-o", "s.toml", "-j", "1", "--no-progress"],
              {**s, "sw.toml": SWEEP_TOML}),
        _case("convergence-out-scene", "convergence", ["convergence", "s.toml", "--out", "s.toml"], s),
        _case("figure-o-scene", "figure", ["figure", "fig3", "--quick", "-o", "s.toml", "-j", "1"], s),
        _case("fit-plot-scene", "fit", ["fit", "s.toml", "track.csv", "--free", "physics.bendability=1:20",
                                        "--no-profile", "--plot", "s.toml", "-j", "1"],
              {**s, "track.csv": fx.track}),
        _case("fit-plot-track", "fit", ["fit", "s.toml", "track.csv", "--free", "physics.bendability=1:20",
                                        "--no-profile", "--plot", "track.csv", "-j", "1"],
              {**s, "track.csv": fx.track}),
        _case("new-plugin-dir-scene", "new-plugin", ["new-plugin", "effect", "x", "--dir", "s.toml"], s),
    ]
    for link in ("symlink", "hardlink"):
        make = os.symlink if link == "symlink" else os.link
        out.append(_case(f"run-o-{link}-to-scene", "run", ["run", "s.toml", "-o", "r.npz"], s,
                         setup=lambda w, make=make: make(w / "s.toml", w / "r.npz"),
                         protect=["s.toml"], expect=("ok", "refused"), result="r.npz"))
    out.append(_case("sweep-o-other-sweep", "sweep", ["sweep", "sw.toml", "-o", "sw", "-j", "1", "--no-progress"],
                     {**s, "sw.toml": SWEEP_TOML.replace("physics.bendability", "drop.volume").replace(
                         "[2.0, 5.0]", "[0.2, 0.3]")},
                     setup=lambda w: (_setup(w), fx.copy_sweep(w)),
                     protect=["sw/sweep.json", "sw/results.parquet"]))
    return out


def cases(fx: Fixtures) -> list[Case]:
    return _late_checks(fx) + _overwrites(fx)
