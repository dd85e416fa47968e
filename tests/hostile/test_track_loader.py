"""Measured tracks read bounded: a correct track, or one line naming the file (and the column).

Random bytes, random tables in random encodings (UTF-8, UTF-8 with a byte-order mark,
UTF-16, UTF-32, Latin-1), random columns, cells holding NaN, inf, text or nothing, times out
of order: each ends in a list of tracks whose times increase strictly and whose values are
finite, or in a :class:`TrackError` of one line naming the file. A FIFO, a device, a file
past the size cap are refused unread.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from bendoframe.studies.fit.track import COLUMNS, TrackError, read_tracks

#: Reading a track is cheap: four times the profile's count of examples (100 in ci).
MANY = settings(max_examples=max(100, 4 * settings.default.max_examples))


def outcome(path: Path, **caps):
    """The tracks read, or the one-line error (any other exception fails the test)."""
    try:
        tracks = read_tracks(path, **caps)
    except TrackError as exc:
        message = str(exc)
        assert "\n" not in message and path.name in message and len(message) < 600, message
        return exc
    for track in tracks:
        assert np.all(np.diff(track.t) > 0) and np.all(np.isfinite(track.t))
        assert np.all(np.isfinite(track.x_plus)) and track.t.shape == track.x_plus.shape
    return tracks


@pytest.fixture(scope="module")
def directory(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("tracks")


class TestFiles:
    def test_a_good_track_reads(self, tmp_path):
        (tmp_path / "t.csv").write_text("# units: s m\nt,x_plus\n0,0.01\n0.5,0.012\n")
        (track,) = outcome(tmp_path / "t.csv")
        assert track.time_unit == "s" and list(track.x_plus) == [0.01, 0.012]

    def test_a_utf8_byte_order_mark_is_allowed(self, tmp_path):
        (tmp_path / "t.csv").write_bytes(b"\xef\xbb\xbft,x_plus\n0,0.5\n1,0.6\n")  # Excel's "CSV UTF-8"
        (track,) = outcome(tmp_path / "t.csv")
        assert list(track.t) == [0.0, 1.0]

    @pytest.mark.parametrize(("data", "words"), [
        ("t,x_plus\n0,0.5\n".encode("utf-16"), "UTF-16"),
        (b"t,x_plus\n0,0.5\x00\n", "binary data"),
        (b"t,x_plus\n0,0.5\xe9\n", "not UTF-8"),
        (b"", "no header row"),
        (b"t,x_plus\n0,nan\n", "must be finite"),
        (b"t,x_plus\n1,0.5\n0,0.6\n", "decreasing"),
        (b"t,x_plus,t\n0,0.5,0\n", "named twice"),
    ])
    def test_bad_text_is_named(self, tmp_path, data, words):
        (tmp_path / "t.csv").write_bytes(data)
        error = outcome(tmp_path / "t.csv")
        assert isinstance(error, TrackError) and words in str(error), error

    @pytest.mark.timeout(20)
    @pytest.mark.parametrize("special", ["fifo", "dev_zero", "dev_urandom"])
    def test_no_fifo_or_device_is_read(self, tmp_path, special):
        path = tmp_path / "t.csv"
        if special == "fifo":
            os.mkfifo(path)
        else:
            path.symlink_to(f"/dev/{special.removeprefix('dev_')}")
        error = outcome(path)
        assert isinstance(error, TrackError) and "not a regular file" in str(error)

    def test_a_file_past_the_cap_is_refused_unread(self, tmp_path):
        (tmp_path / "t.csv").write_text("t,x_plus\n" + "0,0.5\n" * 1000)
        error = outcome(tmp_path / "t.csv", max_bytes=1000)
        assert isinstance(error, TrackError) and "larger than 1000 bytes" in str(error)

    def test_a_folder_of_tracks_reads_each_bounded(self, tmp_path):
        (tmp_path / "a.csv").write_text("t,x_plus\n0,0.5\n1,0.6\n")
        os.mkfifo(tmp_path / "b.csv")
        error = outcome(tmp_path)
        assert isinstance(error, TrackError) and "b.csv" in str(error)


CELLS = st.one_of(st.floats(allow_nan=True, allow_infinity=True).map(repr), st.integers(-3, 3).map(str),
                  st.sampled_from(["", " ", "nan", "inf", "-inf", "1e400", "x", '"1"', '"', "1_0", "0x1"]),
                  st.text(max_size=4))
ENCODINGS = st.sampled_from(["utf-8", "utf-8-sig", "utf-16", "utf-32", "latin-1"])


@st.composite
def tables(draw) -> bytes:
    """A CSV table with random columns and cells, maybe a units line, in a random encoding."""
    header = draw(st.lists(st.sampled_from([*COLUMNS, "x", "T"]), min_size=1, max_size=5))
    rows = draw(st.lists(st.lists(CELLS, min_size=len(header) - 1, max_size=len(header) + 1), max_size=8))
    if draw(st.booleans()):  # sorted numeric times and positions: some reach the later checks
        rows = [[repr(float(i)), *[repr(0.5 + 0.01 * i)] * (len(header) - 1)] for i in range(draw(st.integers(0, 6)))]
    units = draw(st.sampled_from(["", "# units: s m\n", "# units: ms L\n", "# units: parsec\n"]))
    text = units + ",".join(header) + "\n" + "\n".join(",".join(r) for r in rows) + "\n"
    try:
        return text.encode(draw(ENCODINGS))
    except UnicodeEncodeError:
        return text.encode("utf-8")


@MANY
@given(data=st.one_of(tables(), st.binary(max_size=500)))
def test_random_tracks_read_or_say_what_is_wrong(directory, data):
    path = directory / "t.csv"
    path.write_bytes(data)
    with np.errstate(all="ignore"):
        outcome(path)
