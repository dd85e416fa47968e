"""Wrong answers with exit 0: a run must end physically (x_- < x_+, a positive gap, the
volume kept) or say it failed; tiny drops and huge tolerances are where it did not."""

from __future__ import annotations

from hostile_cases.case import Case
from hostile_cases.fixtures import Fixtures
from hostile_cases.scenes import CHEAP_TOML

ANY = ("ok", "refused", "failed-status")  # the result file then decides


def _run(name: str, sets: list[str], expect: tuple[str, ...] = ANY) -> Case:
    argv = ["run", "s.toml", "-o", "r.npz"] + [a for s in sets for a in ("--set", s)]
    return Case(f"wrong-answer/{name}", "wrong-answer", "run", argv, expect,
                files={"s.toml": CHEAP_TOML}, result="r.npz")


def cases(fx: Fixtures) -> list[Case]:
    out = []
    for v in ("1e-12", "1e-10", "1e-9", "1e-8", "1e-7", "1e-6", "1e-5", "1e-4"):
        out.append(_run(f"volume-{v}", [f"drop.volume={v}"]))
        out.append(_run(f"volume-{v}-long", [f"drop.volume={v}", "run.t_end=2.0"]))
    for v in ("1e-12", "1e-9"):  # to the reference scene's own t_end = 1000
        out.append(_run(f"volume-{v}-to-rest", [f"drop.volume={v}", "run.t_end=1000.0"]))
    for atol in ("0.1", "0.5", "0.9", "0.99"):
        out.append(_run(f"atol-{atol}", [f"numerics.atol={atol}"]))
        out.append(_run(f"atol-{atol}-long", [f"numerics.atol={atol}", "run.t_end=5.0"]))
    for rtol in ("0.1", "0.5", "0.9"):
        out.append(_run(f"rtol-{rtol}-long", [f"numerics.rtol={rtol}", "run.t_end=5.0"]))
    out.append(_run("tolerances-loose-drift", ["numerics.rtol=0.9", "numerics.atol=0.9",
                                                "numerics.max_volume_drift=1.0", "run.t_end=5.0"]))
    for nu in ("1e-6", "1e6", "1e12"):
        out.append(_run(f"bendability-{nu}", [f"physics.bendability={nu}"]))
    out.append(_run("drop-at-free-end", ["drop.x_plus=1.0"]))
    out.append(_run("drop-fills-channel", ["drop.x_plus=1.0", "drop.volume=1.0"]))
    out.append(_run("touch-gap-near-one", ["run.touch_gap=0.999"], ("ok",)))
    out.append(_run("max-steps-1", ["numerics.max_steps=1"], ("failed-status",)))
    out.append(_run("max-wall-tiny", ["run.max_wall_s=1e-9"], ("failed-status",)))
    for cells in ("8", "12"):
        out.append(_run(f"finite-volume-{cells}-small-drop",
                        ["numerics.discretiser.name=\"finite-volume\"",
                         f"numerics.discretiser.cells={cells}", "drop.volume=1e-6"]))
    return out
