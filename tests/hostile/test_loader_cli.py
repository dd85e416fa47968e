"""Bad result files and tracks through the real command line: exit 2 and one line on stderr.

Each case runs ``bendoframe.cli.main`` in a forked child (:mod:`cli_process`), bounded in time
and memory: ``plot`` and ``animate`` of a file that is not a result, ``fit`` of a track that is
a FIFO, ``/dev/zero``, UTF-16 or binary. None may hang, read without bound, or print a traceback.
"""

from __future__ import annotations

import io
import json
import os
import struct
import zipfile
from pathlib import Path

import numpy as np
import pytest
from cli_process import fork_cli

import bendoframe as bf
import bendoframe.cli  # imported before the children fork, so each starts warm
from bendoframe.host.manager import default_plugins

default_plugins()  # the plugin scan, done once here rather than in every child
#: A bad-input case takes well under a second; 30 s only absorbs a loaded machine.
TIMEOUT = 30.0
SCENE = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0},
         "numerics": {"discretiser": {"name": "spectral-pressure", "degree": 8}},
         "run": {"t_end": 1e-3, "profiles": 4, "profile_points": 11}}


def refused(argv: list[str], cwd: Path, *names: str) -> str:
    out = fork_cli(argv, cwd, timeout=TIMEOUT)
    assert not out.timed_out, f"{argv} still running after {TIMEOUT} s"
    assert out.status == 2, (out.status, out.stderr[-2000:])
    assert len(out.lines) == 1 and "Traceback" not in out.stderr, out.stderr[-2000:]
    for name in names:
        assert name in out.stderr, (name, out.stderr)
    return out.lines[0]


@pytest.fixture(scope="module")
def members(tmp_path_factory) -> dict[str, np.ndarray]:
    path = bf.run(SCENE).save(tmp_path_factory.mktemp("result") / "r.npz")
    with np.load(path) as data:
        return {name: data[name] for name in data.files}


def _meta(members, change) -> dict[str, np.ndarray]:
    meta = json.loads(str(members["meta"]))
    change(meta)
    return {**members, "meta": np.array(json.dumps(meta))}


def _forged_header(members) -> bytes:
    header = io.BytesIO()
    np.lib.format.write_array_header_1_0(header, {"descr": "<f8", "fortran_order": False, "shape": (10**11,)})
    buffer = io.BytesIO()
    np.savez(buffer, **{k: v for k, v in members.items() if k != "t"})
    with zipfile.ZipFile(buffer, "a") as archive:
        archive.writestr("t.npy", header.getvalue())
    return buffer.getvalue()


def _declared_4_gib(members) -> bytes:
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **members)
    data = bytearray(buffer.getvalue())
    at = data.find(b"PK\x01\x02")
    data[at + 24:at + 28] = struct.pack("<I", 0xFFFF_FFF0)
    return bytes(data)


BAD_RESULTS = {
    "garbage": (lambda m: b"\x00\x01garbage" * 50, "not a zip archive"),
    "no_meta": (lambda m: _saved({k: v for k, v in m.items() if k != "meta"}), "no member 'meta'"),
    "no_t": (lambda m: _saved({k: v for k, v in m.items() if k != "t"}), "no array 't'"),
    "t_as_text": (lambda m: _saved({**m, "t": np.array(["0"] * m["t"].size)}), "t holds <U1"),
    "wrong_shape": (lambda m: _saved({**m, "x_plus": m["x_plus"][:2]}), "x_plus has shape (2,)"),
    "scene_a_list": (lambda m: _saved(_meta(m, lambda d: d.update(scene=[]))), "meta.scene"),
    "status_unknown": (lambda m: _saved(_meta(m, lambda d: d.update(status="gone"))), "meta.status"),
    "forged_header": (_forged_header, "declares 800000000000 bytes"),
    "declared_4_gib": (_declared_4_gib, "inflate to"),
}


def _saved(members) -> bytes:
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **members)
    return buffer.getvalue()


@pytest.mark.parametrize("command", ["plot", "animate"])
@pytest.mark.parametrize("case", sorted(BAD_RESULTS))
def test_a_bad_result_file_exits_2_in_one_line(members, tmp_path, command, case):
    make, words = BAD_RESULTS[case]
    (tmp_path / "bad.npz").write_bytes(make(members))
    refused([command, "bad.npz"], tmp_path, "bad.npz", words)


@pytest.mark.parametrize("special", ["fifo", "dev_zero"])
def test_plot_of_a_fifo_or_a_device_does_not_block(tmp_path, special):
    path = tmp_path / "p.npz"
    os.mkfifo(path) if special == "fifo" else path.symlink_to("/dev/zero")
    refused(["plot", "p.npz"], tmp_path, "p.npz", "not a regular file")


TRACK_SCENE = """[drop]
volume = 0.3
x_plus = 0.7
[physics]
bendability = 5.0
[numerics]
discretiser = { name = "spectral-pressure", degree = 8 }
"""


@pytest.mark.parametrize(("make", "words"), [
    (lambda p: os.mkfifo(p), "not a regular file"),
    (lambda p: p.symlink_to("/dev/zero"), "not a regular file"),
    (lambda p: p.write_text("t,x_plus\n0,0.7\n0.1,0.75\n", encoding="utf-16"), "UTF-16"),
    (lambda p: p.write_bytes(b"t,x_plus\n0,0.7\x00\x00\n"), "binary data"),
    (lambda p: p.write_bytes(b"t,x_plus\n0,\xff0.7\n"), "not UTF-8"),
    (lambda p: p.write_text('t,x_plus\n0,"' + "7" * 200_000 + '"\n'), "not a CSV table"),
], ids=["fifo", "dev_zero", "utf16", "binary", "latin1", "huge_field"])
def test_a_bad_track_exits_2_in_one_line(tmp_path, make, words):
    (tmp_path / "s.toml").write_text(TRACK_SCENE)
    make(tmp_path / "track.csv")
    refused(["fit", "s.toml", "track.csv", "--free", "physics.bendability"], tmp_path, "track.csv", words)
