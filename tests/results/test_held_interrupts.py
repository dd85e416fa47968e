"""An interrupt that arrives while a requested file is written waits until the file is complete.

The signals are sent to this process from inside the write, so the test does not race a
timer: without the hold, the write would be cut short where the signal lands.
"""

from __future__ import annotations

import os
import signal

import pytest

from bendoframe.cli import interrupts
from bendoframe.results.atomic_file import write_atomic
from bendoframe.results.held_interrupts import interrupts_held
from bendoframe.studies.sweep import SweepSpec, load_results, run_sweep
from bendoframe.studies.sweep.store import SweepStore


@pytest.fixture
def sigterm_raises():
    """SIGTERM handled as the command line handles it (raises Terminated), restored after."""
    previous = signal.getsignal(signal.SIGTERM)
    interrupts.install()
    yield
    signal.signal(signal.SIGTERM, previous)
    interrupts._received.clear()


def test_a_signal_inside_the_block_arrives_when_it_ends():
    reached_x1 = False
    with pytest.raises(KeyboardInterrupt), interrupts_held():
        os.kill(os.getpid(), signal.SIGINT)
        for _ in range(1000):  # Python checks for signals between bytecodes: many chances
            pass
        reached_x1 = True
    assert reached_x1
    # the handlers are the ones from before the block
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_nothing_held_means_nothing_delivered():
    with interrupts_held():
        pass
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_sigterm_in_the_middle_of_a_write_leaves_the_whole_file(tmp_path, sigterm_raises):
    target = tmp_path / "result.npz"

    def write(fh):
        fh.write(b"first half ")
        os.kill(os.getpid(), signal.SIGTERM)
        for _ in range(1000):
            pass
        fh.write(b"second half")

    with pytest.raises(interrupts.Terminated):
        write_atomic(target, write)
    assert target.read_bytes() == b"first half second half"
    assert [p.name for p in tmp_path.iterdir()] == ["result.npz"]  # no temporary left


def test_sigterm_while_a_sweep_gathers_its_table_leaves_the_table(tmp_path, sigterm_raises, monkeypatch):
    # Two fast cases (rejected by validation at once: V_hat > x_+); the signal arrives while
    # the parts are read for the final table, where it used to leave no table at all.
    spec = SweepSpec(base={"drop": {"x_plus": 0.7}, "physics": {"bendability": 5.0}},
                     axes={"drop.volume": [2.0, 3.0]}, output=tmp_path / "sweep")
    read, consolidate = SweepStore.read, SweepStore.consolidate
    gathering = []

    def read_then_signal(self, case_id):
        if gathering:
            os.kill(os.getpid(), signal.SIGTERM)
        return read(self, case_id)

    def gather(self, *args, **kwargs):
        gathering.append(True)
        return consolidate(self, *args, **kwargs)

    monkeypatch.setattr(SweepStore, "read", read_then_signal)
    monkeypatch.setattr(SweepStore, "consolidate", gather)
    with pytest.raises(interrupts.Terminated):
        run_sweep(spec, jobs=1, progress=False)
    assert gathering
    assert len(load_results(spec.output)) == 2
