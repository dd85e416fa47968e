"""Result files (``.npz``) read strictly: a correct load, or one line naming the file and the field.

Every case ends in a :class:`~bendoframe.Result` or a :class:`ResultFileError` whose message
is one line naming the file; never another exception, never a hang, never an allocation the
file's size does not allow (a forged ``.npy`` header, a zip directory declaring gigabytes).
The random cases mutate a real result file: members dropped or replaced by arrays of random
dtype and shape, ``meta`` fields dropped or replaced by random JSON, bytes flipped or cut.
"""

from __future__ import annotations

import io
import json
import struct
import zipfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import bendoframe as bf
from bendoframe.results.result_file import DROPS, PATH, PROFILES, ResultFileError

#: Loading is cheap (milliseconds): four times the profile's count of examples (100 in ci).
MANY = settings(max_examples=max(100, 4 * settings.default.max_examples))
SCENE = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0},
         "numerics": {"discretiser": {"name": "spectral-pressure", "degree": 8}},
         "run": {"t_end": 1e-3, "profiles": 4, "profile_points": 11}}


@pytest.fixture(scope="module")
def members(tmp_path_factory) -> dict[str, np.ndarray]:
    """The members of a real result file (a short run, with profiles), with the wall time and
    the date made fixed: the same bytes on every run, so the derandomised examples repeat."""
    path = bf.run(SCENE).save(tmp_path_factory.mktemp("result") / "r.npz")
    with np.load(path) as data:
        members = {name: data[name] for name in data.files}
    meta = json.loads(str(members["meta"]))
    meta["wall_s"] = meta["summary"]["wall_s"] = 0.01
    meta["provenance"]["created"] = "2026-01-01T00:00:00+00:00"
    return {**members, "meta": np.array(json.dumps(meta))}


def write(path: Path, members: dict[str, np.ndarray], compressed: bool = True) -> Path:
    (np.savez_compressed if compressed else np.savez)(path, **members)
    return path


def outcome(path: Path, **caps) -> bf.Result | ResultFileError:
    """The loaded result, or the one-line error (any other exception fails the test)."""
    try:
        return bf.Result.load(path, **caps)
    except ResultFileError as exc:
        message = str(exc)
        assert "\n" not in message and path.name in message and len(message) < 400, message
        return exc


def meta_of(members: dict[str, np.ndarray]) -> dict:
    return json.loads(str(members["meta"]))


def with_meta(members: dict[str, np.ndarray], meta: dict | str) -> dict[str, np.ndarray]:
    return {**members, "meta": np.array(meta if isinstance(meta, str) else json.dumps(meta))}


class TestDeclaredMembers:
    def test_a_real_file_loads(self, members, tmp_path):
        loaded = outcome(write(tmp_path / "r.npz", members))
        assert isinstance(loaded, bf.Result)
        np.testing.assert_array_equal(loaded.t, members["t"])

    @pytest.mark.parametrize("name", ["meta", "t", "x_plus", "profile_h"])
    def test_a_missing_member_is_named(self, members, tmp_path, name):
        kept = {k: v for k, v in members.items() if k != name}
        error = outcome(write(tmp_path / "r.npz", kept))
        assert isinstance(error, ResultFileError) and repr(name) in str(error)

    @pytest.mark.parametrize(("name", "value", "words"), [
        ("t", lambda m: np.zeros((3, 2)), "t has shape (3, 2)"),
        ("x_plus", lambda m: np.zeros(2), "x_plus has shape (2,)"),
        ("drop_volume", lambda m: np.zeros((1, 1)), "drop_volume has shape (1, 1)"),
        ("volume", lambda m: np.array(["a"] * m["t"].size), "volume holds <U1"),
        ("min_gap", lambda m: np.arange(m["t"].size), "min_gap holds int64"),
        ("profile_h", lambda m: np.zeros((2, 2)), "profile_h has shape (2, 2)"),
        ("t", lambda m: np.where(np.arange(m["t"].size) == 1, np.nan, m["t"]), "t[1] = nan"),
        ("t", lambda m: m["t"][::-1].copy(), "t decreases at index 1"),
        ("meta", lambda m: np.zeros(3), "meta holds float64"),
    ])
    def test_a_wrong_shape_or_dtype_is_named(self, members, tmp_path, name, value, words):
        error = outcome(write(tmp_path / "r.npz", {**members, name: value(members)}))
        assert isinstance(error, ResultFileError) and words in str(error), error

    @pytest.mark.parametrize(("change", "words"), [
        (lambda m: m.update(scene=[1, 2]), "meta.scene: Input should be a valid dictionary"),
        (lambda m: m["scene"].update(physics=[5.0]), "meta.scene.physics"),
        (lambda m: m.update(status="vanished"), "meta.status"),
        (lambda m: m.update(wall_s="1.0"), "meta.wall_s"),
        (lambda m: m.pop("derived"), "meta.derived: Field required"),
        (lambda m: m.update(ends=["clamped"]), "meta.ends"),
        (lambda m: m.update(format="other/1"), "not a bendoframe result file"),
        (lambda m: m.update(transitions=[{"kind": "left", "t": 0.0, "drops": [3], "end": 1}]),
         "meta.transitions.0.drops = [3]"),
    ])
    def test_a_wrong_meta_field_is_named(self, members, tmp_path, change, words):
        meta = meta_of(members)
        change(meta)
        error = outcome(write(tmp_path / "r.npz", with_meta(members, meta)))
        assert isinstance(error, ResultFileError) and words in str(error), error

    def test_a_key_named_twice_in_meta_is_refused(self, members, tmp_path):
        text = str(members["meta"]).replace('{"format"', '{"status": "t_end", "format"', 1)
        error = outcome(write(tmp_path / "r.npz", with_meta(members, text)))
        assert isinstance(error, ResultFileError) and "duplicate key 'status'" in str(error)

    def test_a_file_written_uncompressed_loads(self, members, tmp_path):
        assert isinstance(outcome(write(tmp_path / "r.npz", members, compressed=False)), bf.Result)


class TestBounds:
    def test_a_declared_inflated_size_past_the_cap_is_refused_before_inflating(self, members, tmp_path):
        path = write(tmp_path / "r.npz", members)
        data = bytearray(path.read_bytes())
        at = data.find(b"PK\x01\x02")  # the first central-directory entry: its size at +24
        data[at + 24:at + 28] = struct.pack("<I", 0xFFFF_FFF0)  # declares 4 GiB
        path.write_bytes(bytes(data))
        error = outcome(path)
        assert isinstance(error, ResultFileError) and "inflate to" in str(error)

    def test_the_inflated_cap_is_the_callers(self, members, tmp_path):
        path = write(tmp_path / "r.npz", {**members, "t_pad": np.zeros(1 << 17)})  # 1 MiB of zeros
        assert path.stat().st_size < 1 << 16  # deflated to almost nothing
        error = outcome(path, max_inflated=1 << 20)
        assert isinstance(error, ResultFileError) and "more than 1 MiB" in str(error)

    def test_a_file_past_the_size_cap_is_refused_unread(self, members, tmp_path):
        path = write(tmp_path / "r.npz", members)
        error = outcome(path, max_bytes=100)
        assert isinstance(error, ResultFileError) and "larger than 100 bytes" in str(error)

    def test_a_forged_npy_header_cannot_allocate(self, members, tmp_path):
        header = io.BytesIO()
        np.lib.format.write_array_header_1_0(header, {"descr": "<f8", "fortran_order": False,
                                                      "shape": (10**12,)})  # 8 TB declared
        path = write(tmp_path / "r.npz", {k: v for k, v in members.items() if k != "x_plus"})
        with zipfile.ZipFile(path, "a") as archive:
            archive.writestr("x_plus.npy", header.getvalue() + b"\0" * 64)
        error = outcome(path)
        assert isinstance(error, ResultFileError) and "declares 8000000000000 bytes" in str(error)

    @pytest.mark.parametrize("special", ["fifo", "directory", "dev_zero"])
    def test_no_fifo_directory_or_device_is_read(self, tmp_path, special):
        path = tmp_path / "r.npz"
        {"fifo": lambda: __import__("os").mkfifo(path), "directory": path.mkdir,
         "dev_zero": lambda: path.symlink_to("/dev/zero")}[special]()
        error = outcome(path)
        assert isinstance(error, ResultFileError)
        assert "not a regular file" in str(error) or "a directory" in str(error)


# -- random files ---------------------------------------------------------------------------

DTYPES = st.sampled_from(["<f8", "<f4", "<i8", "|b1", "<c16", "<U3", "|S2", ">f8", "<f2"])
SHAPES = st.lists(st.integers(0, 4), max_size=3).map(tuple)
NAMES = st.sampled_from(["meta", *PATH, *DROPS, *PROFILES])
JSON = st.recursive(st.none() | st.booleans() | st.integers(-5, 5) | st.floats(allow_nan=True) | st.text(max_size=5),
                    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=4), inner, max_size=3),
                    max_leaves=8)


@st.composite
def mutated(draw, members: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """``members`` with a few members dropped, replaced by random arrays or their meta changed."""
    out = dict(members)
    for _ in range(draw(st.integers(1, 3))):
        name, action = draw(NAMES), draw(st.sampled_from(["drop", "array", "meta", "cut"]))
        if action == "drop":
            out.pop(name, None)
        elif action == "array":
            shape, dtype = draw(SHAPES), np.dtype(draw(DTYPES))
            out[name] = np.zeros(shape, dtype) if dtype.kind in "US" else np.full(shape, draw(st.floats()), dtype=
                                                                                  dtype if dtype.kind in "fc" else "f8").astype(dtype)
        elif action == "cut" and name in out and out[name].ndim:
            out[name] = out[name][: draw(st.integers(0, 3))]
        else:
            try:  # the meta as this draw left it, else the real one
                meta = json.loads(str(out["meta"][()]))
            except (KeyError, ValueError, IndexError):
                meta = None
            meta = meta if isinstance(meta, dict) else meta_of(members)
            key = draw(st.sampled_from([*meta, "extra"]))
            if draw(st.booleans()):
                meta.pop(key, None)
            else:
                meta[key] = draw(JSON)
            out["meta"] = np.array(json.dumps(meta))
    return out


@pytest.fixture(scope="module")
def directory(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("random")


@MANY
@given(changed=st.data(), compressed=st.booleans())
def test_random_member_changes_load_or_say_what_is_wrong(members, directory, changed, compressed):
    with np.errstate(all="ignore"):  # the random arrays are cast with overflow (1e300 to float16)
        changed = changed.draw(mutated(members))
        loaded = outcome(write(directory / "r.npz", changed, compressed))
    if isinstance(loaded, bf.Result):
        assert loaded.t.ndim == 1 and loaded.t.size >= 1 and np.all(np.isfinite(loaded.t))
        assert loaded.drop_x_plus.shape[0] == loaded.t.size


def damaged(good: bytes) -> st.SearchStrategy[bytes]:
    """Random bytes, or ``good`` with a few bytes overwritten, or cut short."""
    return st.one_of(
        st.binary(max_size=2000),
        st.tuples(st.integers(0, len(good) - 1), st.binary(min_size=1, max_size=8)).map(
            lambda c: good[:c[0]] + c[1] + good[c[0] + len(c[1]):]),
        st.integers(0, len(good) - 1).map(lambda n: good[:n]),
    )


@MANY
@given(data=st.data())
def test_random_bytes_and_damaged_files_are_refused_in_one_line(members, directory, data):
    good = directory / "good.npz"
    if not good.exists():
        write(good, members)
    path = directory / "r.npz"
    path.write_bytes(data.draw(damaged(good.read_bytes())))
    with np.errstate(all="ignore"):
        outcome(path)


# -- a file that loads is one the figures can draw -------------------------------------------

VALUES = st.sampled_from([0.0, -1.0, np.nan, np.inf, 1e300, 1e-300, 2.0])
SCENE_VALUES = st.sampled_from([None, 0, -1, 1e308, "x", [1], {}])


@settings(max_examples=settings.default.max_examples)  # each example draws a figure (~0.2 s)
@given(data=st.data())
def test_a_file_with_odd_values_is_refused_or_summarised_and_drawn(members, directory, data):
    """Arrays of the right shapes with odd values (NaN, inf, 0, huge) and scene sections with
    odd values: the loader refuses them, or the summary and the figure come out."""
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    changed = dict(members)
    for _ in range(data.draw(st.integers(1, 3))):
        name = data.draw(st.sampled_from([k for k in members if k != "meta" and members[k].size]))
        array = changed[name].copy()
        array.flat[data.draw(st.integers(0, array.size - 1))] = data.draw(VALUES)
        changed[name] = array
    meta = meta_of(members)
    section = data.draw(st.sampled_from(["physics", "drop", "run", "numerics"]))
    meta["scene"][section] = {k: data.draw(SCENE_VALUES) if data.draw(st.booleans()) else v
                              for k, v in meta["scene"][section].items()}
    path = write(directory / "odd.npz", with_meta(changed, meta))
    with np.errstate(all="ignore"):  # the odd values make odd numbers (numpy's default: warn)
        loaded = outcome(path)
        if isinstance(loaded, bf.Result):
            loaded.summary()
            plt.close(loaded.plot())
