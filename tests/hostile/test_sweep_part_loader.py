"""Sweep parts read strictly: the record of its case, or set aside (with why) and run again.

:meth:`SweepStore.read` of any part ends in the record, every field of its declared type,
or in ``None`` with the part moved to ``parts/invalid/`` and the reason beside it; never an
exception. A resume of a sweep whose part holds a string in a numeric field sets it aside,
says so, and computes that case again.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from bendoframe.studies.sweep import load_results, load_sweep, run_sweep
from bendoframe.studies.sweep.part_file import MAX_PART_BYTES, PartError, read_part
from bendoframe.studies.sweep.record import FLOAT_FIELDS
from bendoframe.studies.sweep.store import SweepStore, to_table

#: Reading a part is cheap: four times the profile's count of examples (100 in ci).
MANY = settings(max_examples=max(100, 4 * settings.default.max_examples))
CASE = "c0000-0123456789ab"
RECORD = {"case_id": CASE, "case_index": 0, "drop.volume": 0.3, "nu": 5.0, "V_hat": 0.3, "x_plus0": 0.7,
          "status": "reached_x1", "message": "", "error": "", "t_final": 1.2, "x_minus_final": 0.7,
          "x_plus_final": 1.0, "volume_drift": 1e-9, "min_gap": 0.8, "min_gap_x": 1.0, "min_gap_t": 1.2,
          "touch_t": None, "touch_x": None, "steps": 120, "solver_wall_s": 0.1, "t_0.7": 1.1, "wall_s": 0.2,
          "bendoframe_version": "1", "python": "3.11", "numpy": "2", "scipy": "1", "plugins": "{}",
          "host": "h", "finished": "2026-01-01T00:00:00+00:00"}


def read(store: SweepStore, data: bytes) -> dict | None:
    """What the store reads from a part of ``data``: the record, or ``None`` with it set aside."""
    path = store.part_path(CASE)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data)
    before = len(store.set_aside_reasons)
    record = store.read(CASE)
    if record is None:
        assert not path.exists() and len(store.set_aside_reasons) == before + 1
        reason = store.set_aside_reasons[-1]
        assert "\n" not in reason and f"{CASE}.json" in reason and "parts/invalid/" in reason, reason
    else:
        assert record["case_id"] == CASE and isinstance(record["status"], str)
        for key in FLOAT_FIELDS:
            assert record.get(key) is None or isinstance(record[key], (int, float))
    return record


@pytest.fixture
def store(tmp_path) -> SweepStore:
    return SweepStore(tmp_path)


class TestDeclaredFields:
    def test_a_good_part_reads(self, store):
        assert read(store, json.dumps(RECORD).encode()) == RECORD

    @pytest.mark.parametrize(("change", "words"), [
        ({"t_final": "1.2"}, "t_final holds str '1.2', not a number or null"),
        ({"t_0.7": [1.1]}, "t_0.7 holds list"),
        ({"nu": True}, "nu holds bool"),
        ({"case_index": 0.0}, "case_index holds float"),
        ({"steps": "120"}, "steps holds str"),
        ({"status": 3}, "status holds int"),
        ({"case_id": "c0001-other"}, "the record of another case"),
        ({"host": 7}, "host holds int"),
    ])
    def test_a_field_of_the_wrong_type_is_named(self, store, change, words):
        assert read(store, json.dumps({**RECORD, **change}).encode()) is None
        assert words in store.set_aside_reasons[-1]
        why = next((store.parts / "invalid").glob("*.why")).read_text()
        assert words in why

    @pytest.mark.parametrize(("data", "words"), [
        (b"", "not a JSON record"),
        (b"[1, 2]", "not a record"),
        (b'{"case_id": "x", "case_id": "y"}', "duplicate key 'case_id'"),
        (json.dumps(RECORD).encode("utf-16"), "UTF-16"),
        (b"\x00" * 10, "binary data"),
    ])
    def test_a_part_that_is_no_record_is_named(self, store, data, words):
        assert read(store, data) is None
        assert words in store.set_aside_reasons[-1]

    def test_a_missing_field_is_named(self, store):
        assert read(store, json.dumps({k: v for k, v in RECORD.items() if k != "status"}).encode()) is None
        assert "no field 'status'" in store.set_aside_reasons[-1]

    def test_a_part_past_the_cap_is_refused_unread(self, tmp_path):
        path = tmp_path / f"{CASE}.json"
        path.write_text(json.dumps({**RECORD, "message": "x" * 2000}))
        with pytest.raises(PartError, match="larger than 1000 bytes"):
            read_part(path, CASE, max_bytes=1000)
        assert MAX_PART_BYTES >= 1 << 20

    def test_a_fifo_part_is_set_aside_without_blocking(self, store):
        path = store.part_path(CASE)
        path.parent.mkdir(parents=True)
        __import__("os").mkfifo(path)
        assert store.read(CASE) is None and "not a regular file" in store.set_aside_reasons[-1]


JSON = st.recursive(st.none() | st.booleans() | st.integers(-5, 5) | st.floats() | st.text(max_size=5),
                    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=4), inner, max_size=3),
                    max_leaves=6)


@st.composite
def parts(draw) -> bytes:
    """A record with fields dropped or replaced by random JSON, or random bytes."""
    if draw(st.integers(0, 4)) == 0:
        return draw(st.binary(max_size=300))
    record = dict(RECORD)
    for _ in range(draw(st.integers(0, 3))):
        key = draw(st.sampled_from([*RECORD, "extra"]))
        if draw(st.booleans()):
            record.pop(key, None)
        else:
            record[key] = draw(JSON)
    return json.dumps(record).encode()


@pytest.fixture(scope="module")
def random_store(tmp_path_factory) -> SweepStore:
    return SweepStore(tmp_path_factory.mktemp("sweep"))


@MANY
@given(data=parts())
def test_random_parts_read_or_are_set_aside(random_store, data):
    record = read(random_store, data)
    if record is not None:  # a record that reads goes into the table
        assert to_table([record, RECORD]).num_rows == 2


def test_a_resume_sets_a_bad_part_aside_and_runs_its_case_again(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "base.toml").write_text(
        "[drop]\nvolume = 0.3\nx_plus = 0.7\n[physics]\nbendability = 5.0\n[numerics]\n"
        'discretiser = { name = "spectral-pressure", degree = 8 }\n[run]\nt_end = 0.01\n')
    (tmp_path / "w.toml").write_text('[sweep]\nbase = "base.toml"\noutput = "out"\n[axes]\n"drop.volume" = [0.2, 0.3]\n')
    first = run_sweep(load_sweep("w.toml"), jobs=1, progress=False)
    assert first.ran == 2
    bad = min(Path("out/parts").glob("*.json"))
    record = json.loads(bad.read_text())
    bad.write_text(json.dumps({**record, "t_final": "soon"}))  # a string where a number belongs
    again = run_sweep(load_sweep("w.toml"), jobs=1, progress=False)
    assert (again.ran, again.skipped) == (1, 1)
    assert "1 invalid parts set aside" in str(again) and "t_final holds str 'soon'" in str(again)
    table = load_results("out")
    assert sorted(table["drop.volume"]) == [0.2, 0.3] and table["t_final"].dtype.kind == "f"
    assert run_sweep(load_sweep("w.toml"), jobs=1, progress=False).ran == 0  # the recomputed part is good
