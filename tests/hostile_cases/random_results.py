"""Seeded random families of the files the commands load: result files with arrays of
random shapes, dtypes and values for plot and animate, random tracks for fit, random
edits of a sweep's parts. Each may be refused or used, never a traceback or a hang."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from hostile_cases import mutate
from hostile_cases.case import Case
from hostile_cases.fixtures import Fixtures
from hostile_cases.scenes import CHEAP_TOML, SWEEP_TOML

SEED = 424242
DTYPES = (np.float64, np.float32, np.int64, np.int8, np.complex128, np.bool_, "U4", np.uint8)


def _random_array(rng: np.random.Generator, like: np.ndarray) -> np.ndarray:
    shape = list(like.shape)
    choice = rng.integers(5)
    if choice == 0 and shape:
        shape[0] = max(0, shape[0] + int(rng.integers(-3, 3)))
    elif choice == 1:
        shape = shape + [1]
    elif choice == 2:
        shape = shape[1:]
    values = rng.normal(0.5, 1.0, size=shape) * 10.0 ** rng.integers(-3, 4)
    if rng.random() < 0.3 and values.size:
        values.flat[rng.integers(values.size)] = [np.nan, np.inf, -np.inf][rng.integers(3)]
    dtype = DTYPES[rng.integers(len(DTYPES))]
    with np.errstate(invalid="ignore", over="ignore"):
        return values.astype(dtype)


def _results(fx: Fixtures, rng: np.random.Generator, n_plot: int, n_animate: int) -> list[Case]:
    base = mutate.arrays(fx.result)
    keys = [k for k in base if k != "meta"]
    out = []
    for i in range(n_plot + n_animate):
        edits = {k: _random_array(rng, base[k]) for k in rng.choice(keys, size=int(rng.integers(1, 4)), replace=False)}
        data = mutate.changed(fx.result, **edits)
        which = "plot" if i < n_plot else "animate"
        argv = ["plot", "r.npz", "-o", "p.png"] if which == "plot" else [
            "animate", "r.npz", "-o", "a.gif", "--duration", "0.5", "--fps", "2"]
        out.append(Case(f"random-result/{which}-{i}", "random-result", which, argv, ("ok", "refused"),
                        files={"r.npz": data}, outputs=["p.png" if which == "plot" else "a.gif"],
                        shown=f"{' '.join(argv)}  # r.npz with {', '.join(f'{k}: {v.dtype}{v.shape}' for k, v in edits.items())}"))
    return out


def _tracks(fx: Fixtures, rng: np.random.Generator, n: int) -> list[Case]:
    rows = [line.split(",") for line in fx.track.strip().splitlines()[1:]]
    tokens = ["nan", "inf", "-1", "", "x", "1e400", "0", "2.0", "  0.5  ", "1,2", '"0.7"', "0x1"]
    out = []
    for i in range(n):
        header = ["t", "x_plus"] + (["x_minus"] if rng.random() < 0.3 else []) + (["sigma"] if rng.random() < 0.3 else [])
        lines = []
        for t, x in rows[: int(rng.integers(0, len(rows) + 1))]:
            cells = [t, x] + ["0.4"] * (len(header) - 2)
            if rng.random() < 0.2:
                cells[rng.integers(len(cells))] = tokens[rng.integers(len(tokens))]
            lines.append(",".join(cells))
        text = ",".join(header) + "\n" + "\n".join(lines) + "\n"
        out.append(Case(f"random-track/{i}", "random-track", "fit",
                        ["fit", "s.toml", "track.csv", "--free", "physics.bendability=1:20", "--no-profile", "-j", "1"],
                        ("ok", "refused", "failed-status"), files={"s.toml": CHEAP_TOML, "track.csv": text}))
    return out


def _parts(fx: Fixtures, rng: np.random.Generator, n: int) -> list[Case]:
    values = ["abc", None, [], {}, -1, 1e308, True, "", "nan", 0]
    out = []
    for i in range(n):
        picks = [int(rng.integers(60)) for _ in range(int(rng.integers(1, 4)))]
        choice = [values[int(rng.integers(len(values)))] for _ in picks]

        def edit(w: Path, picks=picks, choice=choice) -> None:
            fx.copy_sweep(w)
            part = sorted((w / "sw" / "parts").glob("*.json"))[picks[0] % 2]
            record = json.loads(part.read_text())
            keys = sorted(record)
            for p, v in zip(picks, choice):
                record[keys[p % len(keys)]] = v
            part.write_text(json.dumps(record))
        out.append(Case(f"random-part/{i}", "random-part", "sweep", ["sweep", "sw.toml", "-o", "sw", "-j", "1",
                                                                    "--no-progress"], ("ok",),
                        files={"s.toml": CHEAP_TOML, "sw.toml": SWEEP_TOML}, setup=edit,
                        outputs=["sw/results.parquet"]))
    return out


def cases(fx: Fixtures) -> list[Case]:
    rng = np.random.default_rng(SEED)
    return _results(fx, rng, 40, 15) + _tracks(fx, rng, 40) + _parts(fx, rng, 25)
