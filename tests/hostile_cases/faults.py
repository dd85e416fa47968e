"""Signals, kill -9 and full disks: Ctrl-C or SIGTERM at a time into a command keeps what
was finished and writes nothing half; kill -9 during a save leaves the old file whole and
the next run clean; a full disk (a 64 KiB tmpfs) or a file-size limit is one line."""

from __future__ import annotations

import signal

from hostile_cases.case import Case
from hostile_cases.fixtures import Fixtures
from hostile_cases.scenes import CHEAP_TOML, LONG_TOML, SWEEP_TOML

#: Seconds from the start to the signal: after the imports and the checks (about one
#: second here), well inside the several minutes LONG_TOML takes.
INTO = 3.0
LONG_SWEEP = SWEEP_TOML


def _signals(fx: Fixtures) -> list[Case]:
    files = {"s.toml": LONG_TOML, "sw.toml": LONG_SWEEP, "track.csv": fx.track}
    commands = {
        "run": (["run", "s.toml", "-o", "r.npz"], {"result": "r.npz"}),
        "plot": (["plot", "s.toml", "-o", "p.png"], {"forbid": ["p.png"]}),
        "animate": (["animate", "s.toml", "-o", "a.gif"], {"forbid": ["a.gif"]}),
        # a coarse row (under a second) then a fine one (about 30 s): the signal lands in the
        # study, not after it (the default ladder can finish in under INTO on a quiet machine)
        "convergence": (["convergence", "s.toml", "--out", "c", "--no-progress", "--resolutions", "25,200",
                         "--rtol", "1e-8"], {}),
        "sweep": (["sweep", "sw.toml", "-o", "out", "-j", "2", "--no-progress"], {}),
        "fit": (["fit", "s.toml", "track.csv", "--free", "physics.bendability=1:20", "--no-profile", "-j", "1"], {}),
        "figure": (["figure", "fig3", "-o", "f", "-j", "1", "--no-progress", "--resolution", "300",
                    "--discretiser", "finite-volume", "--rtol", "1e-10"], {}),
    }
    out = []
    for name, (argv, extra) in commands.items():
        for sig in (signal.SIGINT, signal.SIGTERM):
            out.append(Case(f"faults/{sig.name.lower()}-{name}", "signal", name, argv, ("interrupted",),
                            files=dict(files), signal=(sig, INTO), timeout=60, **extra))
    out.append(Case("faults/sigint-run-at-start", "signal", "run", ["run", "s.toml", "-o", "r.npz"],
                    ("interrupted",), files={"s.toml": LONG_TOML}, signal=(signal.SIGINT, 0.15), timeout=60))
    out.append(Case("faults/sigint-sweep-then-resume", "signal", "sweep",
                    ["sweep", "sw.toml", "-o", "out", "-j", "1", "--no-progress"], ("ok",),
                    files={"s.toml": CHEAP_TOML, "sw.toml": SWEEP_TOML.replace("[2.0, 5.0]", str(
                        [1.0 + i / 4 for i in range(40)]))},
                    signal=(signal.SIGINT, 1.5), then=["sweep", "sw.toml", "-o", "out", "-j", "1", "--no-progress"],
                    outputs=["out/results.parquet"], timeout=120))
    return out


def _kills(fx: Fixtures) -> list[Case]:
    out = []
    for i, when in enumerate((0.4, 0.6, 0.8, 1.0, 1.2, 1.5)):
        out.append(Case(f"faults/kill9-run-{i}", "kill", "run", ["run", "s.toml", "-o", "r.npz"], ("ok",),
                        files={"s.toml": CHEAP_TOML, "r.npz": fx.result}, signal=(signal.SIGKILL, when),
                        then=["run", "s.toml", "-o", "r.npz"], result="r.npz", outputs=["r.npz"]))
    many = SWEEP_TOML.replace("[2.0, 5.0]", str([1.0 + i / 4 for i in range(40)]))
    for i, when in enumerate((1.0, 2.0)):
        out.append(Case(f"faults/kill9-sweep-{i}", "kill", "sweep", ["sweep", "sw.toml", "-o", "out", "-j", "2",
                                                                    "--no-progress"], ("ok",),
                        files={"s.toml": CHEAP_TOML, "sw.toml": many}, signal=(signal.SIGKILL, when),
                        then=["sweep", "sw.toml", "-o", "out", "-j", "1", "--no-progress"],
                        outputs=["out/results.parquet"], timeout=120))
    return out


def _disks(fx: Fixtures) -> list[Case]:
    files = {"s.toml": CHEAP_TOML, "r.npz": fx.result, "track.csv": fx.track, "sw.toml": SWEEP_TOML}
    argvs = {
        "run": ["run", "s.toml", "-o", "full/r.npz"],
        "plot": ["plot", "r.npz", "-o", "full/p.png"],
        "animate": ["animate", "r.npz", "-o", "full/a.gif", "--duration", "0.5", "--fps", "2"],
        "convergence": ["convergence", "s.toml", "--quick", "--out", "full/c", "--no-progress"],
        "sweep": ["sweep", "sw.toml", "-o", "full/sw", "-j", "1", "--no-progress"],
        "figure": ["figure", "fig3", "--quick", "-o", "full/f", "-j", "1", "--no-progress"],
        "fit": ["fit", "s.toml", "track.csv", "--free", "physics.bendability=1:20", "--no-profile", "-j", "1",
                "--plot", "full/p.png"],
        "new-plugin": ["new-plugin", "effect", "my-effect", "--dir", "full"],
    }
    out = [Case(f"faults/full-disk-{name}", "disk", name, argv, ("failed-status", "refused"), files=files,
                tmpfs="full") for name, argv in argvs.items()]
    for name in ("run", "plot", "animate", "sweep", "convergence"):
        argv = [a.replace("full/", "") for a in argvs[name]]
        out.append(Case(f"faults/file-size-limit-{name}", "disk", name, argv, ("failed-status", "refused"),
                        files=files, fsize=16_000))
    return out


def cases(fx: Fixtures) -> list[Case]:
    return _signals(fx) + _kills(fx) + _disks(fx)
