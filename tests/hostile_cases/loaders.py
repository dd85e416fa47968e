"""Loaders as strict as the scene reader: result files for ``plot``/``animate``, tracks for
``fit``, the parts and table of a sweep. Each bad file is refused in one line (or, for a
sweep part, set aside and its case run again), never a traceback or a hang."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from hostile_cases import mutate
from hostile_cases.case import Case
from hostile_cases.fixtures import Fixtures
from hostile_cases.scenes import CHEAP_TOML, SWEEP_TOML

FREE = ["--free", "physics.bendability=1:20", "--no-profile", "-j", "1"]


def _result_files(fx: Fixtures) -> dict[str, bytes]:
    r = fx.result
    a = mutate.arrays(r)
    n = len(a["t"])
    out = {f"no-{key}": mutate.changed(r, **{key: None}) for key in a}
    out |= {
        "t-short": mutate.changed(r, t=a["t"][:-1]),
        "t-empty": mutate.changed(r, t=a["t"][:0], x_plus=a["x_plus"][:0], x_minus=a["x_minus"][:0]),
        "t-scalar": mutate.changed(r, t=np.float64(1.0)),
        "t-2d": mutate.changed(r, t=a["t"][:, None]),
        "x-plus-2d": mutate.changed(r, x_plus=np.stack([a["x_plus"]] * 2)),
        "profile-h-transposed": mutate.changed(r, profile_h=a["profile_h"].T.copy()),
        "profile-h-1d": mutate.changed(r, profile_h=a["profile_h"][0]),
        "drop-x-plus-3d": mutate.changed(r, drop_x_plus=a["drop_x_plus"][..., None]),
        "t-strings": mutate.changed(r, t=a["t"].astype(str)),
        "t-complex": mutate.changed(r, t=a["t"].astype(complex)),
        "t-bool": mutate.changed(r, t=a["t"] > 0),
        "t-object": mutate.changed(r, t=np.array([object()] * n, dtype=object)),
        "x-plus-nan": mutate.changed(r, x_plus=np.full(n, np.nan)),
        "t-inf": mutate.changed(r, t=np.full(n, np.inf)),
        "t-backwards": mutate.changed(r, t=a["t"][::-1].copy()),
        "meta-not-json": mutate.changed(r, meta=np.array("{not json")),
        "meta-list": mutate.changed(r, meta=np.array("[1, 2]")),
        "meta-number": mutate.changed(r, meta=np.array("5")),
        "meta-2d": mutate.changed(r, meta=np.array([["a"]])),
        "meta-bytes": mutate.changed(r, meta=np.frombuffer(b"\xff" * 8, dtype=np.uint8)),
        "meta-no-status": mutate.with_meta(r, lambda m: {k: v for k, v in m.items() if k != "status"}),
        "meta-status-bogus": mutate.with_meta(r, lambda m: {**m, "status": "bogus"}),
        "meta-scene-list": mutate.with_meta(r, lambda m: {**m, "scene": [1]}),
        "meta-summary-list": mutate.with_meta(r, lambda m: {**m, "summary": []}),
        "meta-format-future": mutate.with_meta(r, lambda m: {**m, "format": "bendoframe-result/99"}),
        "meta-deep": mutate.changed(r, meta=np.array("[" * 5000 + "]" * 5000)),
        "empty-file": b"",
        "random-bytes": np.random.default_rng(0).bytes(4096),
        "text-file": b"t,x_plus\n0,0.7\n",
        "empty-zip": mutate.npz({}),
        "truncated": r[: len(r) // 2],
        "zip-bomb": mutate.zip_bomb(r),
    }
    return out


def _results(fx: Fixtures) -> list[Case]:
    out = []
    for name, data in _result_files(fx).items():
        out.append(Case(f"loaders/plot-{name}", "loader", "plot", ["plot", "r.npz", "-o", "p.png"],
                        ("refused", "ok"), files={"r.npz": data}, outputs=["p.png"], timeout=60))
    heavy = ("no-t", "no-meta", "no-profile_h", "no-profile_x", "no-drop_x_plus", "t-short", "profile-h-1d",
             "profile-h-transposed", "t-strings", "t-object", "meta-list", "meta-not-json", "empty-file",
             "truncated", "zip-bomb", "x-plus-nan", "t-backwards")
    files = _result_files(fx)
    for name in heavy:
        out.append(Case(f"loaders/animate-{name}", "loader", "animate",
                        ["animate", "r.npz", "-o", "a.gif", "--duration", "0.5", "--fps", "2"],
                        ("refused", "ok"), files={"r.npz": files[name]}, outputs=["a.gif"]))
    specials = {"dir": lambda w: (w / "r.npz").mkdir(), "fifo": lambda w: os.mkfifo(w / "r.npz"),
                "dev-zero": lambda w: os.symlink("/dev/zero", w / "r.npz"),
                "missing": lambda w: None}
    for name, setup in specials.items():
        for command in ("plot", "animate"):
            out.append(Case(f"loaders/{command}-{name}", "loader", command, [command, "r.npz", "-o", "x.gif"
                                                                             if command == "animate" else "x.png"],
                            ("refused",), setup=setup, timeout=30))
    return out


def _track_files(fx: Fixtures) -> dict[str, bytes]:
    good = fx.track
    body = good.split("\n", 1)[1]
    rows = [line.split(",") for line in body.strip().splitlines()]
    return {
        "binary": np.random.default_rng(1).bytes(2048),
        "utf16": good.encode("utf-16"),
        "utf8-bom": b"\xef\xbb\xbf" + good.encode(),
        "latin1": ("t,x_plus\n" + body).replace("t,", "t\xe9,", 1).encode("latin-1"),
        "empty": b"",
        "header-only": b"t,x_plus\n",
        "one-row": ("t,x_plus\n" + body.splitlines()[1] + "\n").encode(),
        "nan": ("t,x_plus\n" + body.replace(rows[3][1], "nan", 1)).encode(),
        "inf": ("t,x_plus\n" + body.replace(rows[3][1], "inf", 1)).encode(),
        "string-value": ("t,x_plus\n" + body.replace(rows[3][1], "abc", 1)).encode(),
        "huge-number": ("t,x_plus\n" + body.replace(rows[3][1], "1e400", 1)).encode(),
        "negative-time": ("t,x_plus\n-1.0,0.7\n" + body).encode(),
        "unsorted": ("t,x_plus\n" + "\n".join(reversed(body.strip().splitlines())) + "\n").encode(),
        "duplicate-t": ("t,x_plus\n" + body + body.splitlines()[2] + "\n").encode(),
        "sigma-zero": ("t,x_plus,sigma\n" + "".join(f"{t},{x},0\n" for t, x in rows)).encode(),
        "sigma-negative": ("t,x_plus,sigma\n" + "".join(f"{t},{x},-0.01\n" for t, x in rows)).encode(),
        "no-x-plus": ("t,y\n" + body).encode(),
        "duplicate-column": ("t,x_plus,x_plus\n" + "".join(f"{t},{x},{x}\n" for t, x in rows)).encode(),
        "unknown-column": ("t,x_plus,colour\n" + "".join(f"{t},{x},red\n" for t, x in rows)).encode(),
        "semicolons": ("t;x_plus\n" + body.replace(",", ";")).encode(),
        "x-in-mm": ("t,x_plus\n" + "".join(f"{t},{float(x) * 27:.6g}\n" for t, x in rows)).encode(),
        "ragged": ("t,x_plus\n" + body + "1.0\n").encode(),
        "crlf": good.replace("\n", "\r\n").encode(),
        "nul-bytes": good.encode().replace(b",", b"\0,", 1),
        "ten-megabytes": ("t,x_plus\n" + "0.0,0.7\n" * 1_400_000).encode(),
        "long-line": ("t,x_plus\n" + "1" * 2_000_000 + ",0.7\n").encode(),
    }


def _tracks(fx: Fixtures) -> list[Case]:
    out = []
    for name, data in _track_files(fx).items():
        out.append(Case(f"loaders/track-{name}", "loader", "fit", ["fit", "s.toml", "track.csv", *FREE],
                        ("refused", "ok", "failed-status"), files={"s.toml": CHEAP_TOML, "track.csv": data}))
    specials = {"fifo": lambda w: os.mkfifo(w / "track.csv"),
                "dev-zero": lambda w: os.symlink("/dev/zero", w / "track.csv"),
                "dev-urandom": lambda w: os.symlink("/dev/urandom", w / "track.csv"),
                "empty-folder": lambda w: (w / "track.csv").mkdir(),
                "folder-bad-file": lambda w: ((w / "track.csv").mkdir(), (w / "track.csv" / "a.csv").write_bytes(b"\xff\xfe")),
                "missing": lambda w: None}
    for name, setup in specials.items():
        out.append(Case(f"loaders/track-{name}", "loader", "fit", ["fit", "s.toml", "track.csv", *FREE],
                        ("refused",), files={"s.toml": CHEAP_TOML}, setup=setup, timeout=30))
    return out


def part_edits() -> dict[str, object]:
    """Edits of a sweep part: a JSON text, or a function of the record dict."""
    return {
        "string-t-final": lambda r: {**r, "t_final": "abc"},
        "string-x-plus": lambda r: {**r, "x_plus_final": "0.5"},
        "null-status": lambda r: {**r, "status": None},
        "number-status": lambda r: {**r, "status": 5},
        "list-min-gap": lambda r: {**r, "min_gap": [1, 2]},
        "dict-steps": lambda r: {**r, "steps": {"a": 1}},
        "bogus-status": lambda r: {**r, "status": "bogus"},
        "no-case-id": lambda r: {k: v for k, v in r.items() if k != "case_id"},
        "other-case-id": lambda r: {**r, "case_id": "0" * 16},
        "negative-steps": lambda r: {**r, "steps": -5},
        "bool-t07": lambda r: {**r, "t_0.7": True},
        "nan-token": '{"case_id": "x", "t_final": NaN}',
        "truncated": '{"case_id": "5261',
        "empty": "",
        "list": "[1, 2, 3]",
        "binary": "\udcff",
        "deep": "[" * 5000 + "]" * 5000,
    }


def _edit_part(workdir: Path, edit: object) -> None:
    part = min((workdir / "sw" / "parts").glob("*.json"))
    if callable(edit):
        part.write_text(json.dumps(edit(json.loads(part.read_text()))))
    else:
        part.write_bytes(str(edit).encode("utf-8", "surrogateescape"))


def _sweeps(fx: Fixtures) -> list[Case]:
    argv = ["sweep", "sw.toml", "-o", "sw", "-j", "1", "--no-progress"]
    files = {"s.toml": CHEAP_TOML, "sw.toml": SWEEP_TOML}
    out = []
    for name, edit in part_edits().items():
        out.append(Case(f"loaders/sweep-part-{name}", "loader", "sweep", argv, ("ok",), files=files,
                        setup=lambda w, e=edit: (fx.copy_sweep(w), _edit_part(w, e)),
                        outputs=["sw/results.parquet"]))
    for name, text in {"sweep-json-truncated": '{"format": ', "sweep-json-list": "[]",
                       "sweep-json-empty": "", "sweep-json-future": '{"format": "bendoframe-sweep/99"}'}.items():
        out.append(Case(f"loaders/{name}", "loader", "sweep", argv, ("refused", "ok"), files=files,
                        setup=lambda w, t=text: (fx.copy_sweep(w), (w / "sw" / "sweep.json").write_text(t)),
                        outputs=["sw/results.parquet"]))
    return out


def cases(fx: Fixtures) -> list[Case]:
    return _results(fx) + _tracks(fx) + _sweeps(fx)
