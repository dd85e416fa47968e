"""Sweeps inside ``workers_kept`` share one pool of workers, which ends with the block."""

from __future__ import annotations

import numpy as np
import pytest
from paths import DOCS

from bendoframe.studies.sweep import SweepSpec, load_results, local, run_sweep
from bendoframe.studies.sweep.kept_workers import forget, kept_pool, workers_kept

# the default scheme's reference drop at three bendabilities: ~20 ms a case
BASE = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}}
AXES = {"physics.bendability": [2.0, 5.0, -3.0]}


@pytest.fixture
def pools(monkeypatch) -> list:
    """Every pool the sweeps make."""
    made = []
    new_pool = local._new_pool

    def counted(workers):
        made.append(new_pool(workers))
        return made[-1]

    monkeypatch.setattr(local, "_new_pool", counted)
    return made


def _sweep(tmp_path, name: str, **kw):
    spec = SweepSpec(base=BASE, axes=AXES, t_X=[0.7], output=tmp_path / name)
    run_sweep(spec, jobs=2, progress=False, batch=1, **kw)
    return load_results(tmp_path / name)


def test_sweeps_in_the_block_share_one_pool_and_it_ends_with_the_block(tmp_path, pools):
    alone = _sweep(tmp_path, "alone")
    assert len(pools) == 1
    with workers_kept():
        first, second = _sweep(tmp_path, "first"), _sweep(tmp_path, "second")
        assert len(pools) == 2  # the block's one pool, for both sweeps
        workers = list(pools[1]._processes.values())
        assert all(w.is_alive() for w in workers)
    assert all(w.exitcode is not None for w in workers), "the kept workers outlived the block"
    for table in (first, second):  # the same cases on the same arithmetic: the same numbers
        assert list(table["status"]) == list(alone["status"])
        np.testing.assert_array_equal(table["t_0.7"].to_numpy(float), alone["t_0.7"].to_numpy(float))


def test_an_interrupt_forgets_the_kept_pool_and_the_next_sweep_starts_a_fresh_one(tmp_path, pools):
    def interrupt(record):
        raise KeyboardInterrupt

    with workers_kept():
        with pytest.raises(KeyboardInterrupt):
            _sweep(tmp_path, "stopped", on_record=interrupt)
        table = _sweep(tmp_path, "after")
    assert len(pools) == 2  # the stopped one, then a fresh one
    assert list(table["status"]) == ["reached_x1"] * 3


class _StandIn:
    """A pool that only notes its shutdown."""

    def __init__(self) -> None:
        self.shut = False

    def shutdown(self, wait: bool) -> None:
        self.shut = True


def test_kept_pools_are_per_worker_count_only_inside_a_block_and_end_with_it():
    assert kept_pool(2, _StandIn) is None  # outside a block a sweep makes and ends its own
    with workers_kept():
        two = kept_pool(2, _StandIn)
        with workers_kept():  # nested: the outer block's pools, kept past the inner block
            assert kept_pool(2, _StandIn) is two
        assert not two.shut
        three = kept_pool(3, _StandIn)
        assert three is not two
        forget(two)  # broken or stopped: its sweep ends it, and the next one gets a fresh pool
        fresh = kept_pool(2, _StandIn)
        assert fresh is not two
    assert fresh.shut and three.shut and not two.shut


def test_the_pages_example_is_its_script_and_brackets_where_t07_is_one(tmp_path):
    """docs/sweeps.md shows docs/examples/kept_workers.py (run here as the script it is: its
    workers import it again); the bracket it prints must hold t_0.7 = 1 between its ends."""
    import subprocess
    import sys

    import bendoframe as bf

    script = DOCS / "examples" / "kept_workers.py"
    code = script.read_text()
    assert code[code.index('"""', 3) + 3 :].lstrip("\n") in (DOCS / "sweeps.md").read_text()
    out = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True,
                         timeout=120, check=False)
    assert out.returncode == 0, out.stderr
    lo, hi = (float(v) for v in out.stdout.strip().strip("()").split(","))
    assert (lo, hi) == (4.90625, 5.0)  # three levels, each a quarter of the last: (8 - 2) / 64 wide

    def t07(nu):
        return bf.run(bf.validate({"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": nu}})).t_X(0.7)

    assert t07(lo) > 1.0 > t07(hi)
