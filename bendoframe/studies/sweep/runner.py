"""Running a sweep: expand the cases, skip the finished ones, run the rest, consolidate.

The store is locked for the whole run (:mod:`.lock`), and a directory holding a different
sweep (other axes) is refused. A scheduler is reached before anything is written. On an
interrupt (Ctrl-C, SIGTERM) the table of the finished cases is still written.

The progress bar is **tqdm** (a terminal bar that degrades to plain lines when the
output is not a terminal, and stays quiet when disabled).
"""

from __future__ import annotations

import os
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from bendoframe.extras import needs
from bendoframe.results.arguments import BATCH
from bendoframe.results.held_interrupts import interrupts_held
from bendoframe.solver.settings import DEFAULT_BATCH
from bendoframe.studies.sweep.axis_check import check_axes
from bendoframe.studies.sweep.cases import expand
from bendoframe.studies.sweep.distributed import connect, run_dask
from bendoframe.studies.sweep.local import run_processes
from bendoframe.studies.sweep.lock import DirectoryBusy, DirectoryLock
from bendoframe.studies.sweep.record import LOST
from bendoframe.studies.sweep.spec import SweepError, SweepSpec
from bendoframe.studies.sweep.store import SweepStore

with needs("bendoframe.studies.sweep", "sweep"):
    from tqdm import tqdm


@dataclass
class SweepOutcome:
    """What one invocation did: how many cases ran, were skipped, and how they ended."""

    directory: Path
    table: Path
    cases: int
    ran: int
    skipped: int
    statuses: Counter = field(default_factory=Counter)
    wall_s: float = 0.0
    #: Why each part found invalid was set aside (to ``parts/invalid/``; its case ran again).
    set_aside: list[str] = field(default_factory=list)

    @property
    def lost(self) -> int:
        """Cases whose worker was lost: not stored, run by the next invocation."""
        return self.statuses.get(LOST, 0)

    def __str__(self) -> str:
        ends = ", ".join(f"{k} {v}" for k, v in sorted(self.statuses.items())) or "none"
        aside = (f"; {len(self.set_aside)} invalid parts set aside in parts/invalid/ and their cases "
                 f"run again (the first: {self.set_aside[0]})" if self.set_aside else "")
        return (
            f"{self.cases} cases: {self.ran} run, {self.skipped} already done "
            f"({ends}) in {self.wall_s:.1f} s -> {self.table}{aside}"
        )


def run_sweep(
    spec: SweepSpec,
    *,
    jobs: int | None = None,
    scheduler: str | None = None,
    plugin_modules: tuple[str, ...] = (),
    retry_failed: bool = False,
    progress: bool = True,
    on_record: Callable[[dict[str, Any]], None] | None = None,
    batch: int = DEFAULT_BATCH,
) -> SweepOutcome:
    """Run every unfinished case of ``spec`` and write the consolidated table.

    Parameters
    ----------
    jobs
        Local worker processes (default: the number of CPUs; 1 runs in this process).
    scheduler
        A Dask scheduler address (``tcp://host:8786``); if given, the cases run there.
    retry_failed
        Run again the cases recorded as ``failed`` (e.g. after raising ``max_wall_s``).
    on_record
        Called with each new record after it is stored.
    batch
        Cases a worker (or a Dask task) runs together (:func:`~bendoframe.scenes.runner.run_scenes`),
        handing over their records when all are done; 1 runs them one at a time.

    Returns
    -------
    SweepOutcome
        Counts of this invocation; the records themselves are in ``outcome.table``.
    """
    BATCH.check(batch, "batch")
    start = time.perf_counter()
    store = SweepStore(spec.output)
    cases = expand(spec)
    check_axes(spec, plugin_modules)
    client = connect(scheduler) if scheduler else None
    try:
        with DirectoryLock(store.directory):
            ours = {"axes": sorted(spec.axes), "combine": spec.combine}
            theirs = store.identity()
            if theirs is not None and theirs != ours:
                raise SweepError(
                    f"{store.directory} holds another sweep (axes {theirs['axes']}, {theirs['combine']}); "
                    f"this one sweeps {ours['axes']} ({ours['combine']}): choose another output directory"
                )
            return _run_locked(spec, store, cases, client, jobs, plugin_modules, retry_failed,
                               progress, on_record, start, batch)
    except DirectoryBusy as exc:
        raise SweepError(str(exc)) from None
    finally:
        if client is not None:
            client.close()


def _run_locked(spec, store, cases, client, jobs, plugin_modules, retry_failed, progress, on_record, start,
                batch):
    store.write_manifest(spec.model_dump(mode="json"), cases)
    done = store.finished(cases, retry_failed=retry_failed)
    todo = [c for c in cases if c.case_id not in done]
    statuses: Counter = Counter()
    bar = tqdm(total=len(todo), desc="sweep", unit="case", disable=not progress or not todo)

    def finished(record: dict[str, Any]) -> None:
        if record["status"] != LOST:  # a lost worker is not the case's result: the next run retries
            store.write(record)
        statuses[record["status"]] += 1
        bar.update(1)
        bar.set_postfix_str(", ".join(f"{k} {v}" for k, v in sorted(statuses.items())))
        if on_record is not None:
            on_record(record)

    try:
        if client is not None:
            run_dask(todo, plugin_modules, finished, client, batch)
        else:
            run_processes(todo, plugin_modules, finished, jobs or os.cpu_count() or 1, batch)
    finally:
        bar.close()
        # the table of what finished is written whatever ended the loop, and a second
        # Ctrl-C (or a SIGTERM) while it is gathered waits for it
        with interrupts_held():
            table = store.consolidate(cases, {"spec": spec.model_dump(mode="json")})
    return SweepOutcome(
        store.directory,
        table,
        len(cases),
        sum(n for status, n in statuses.items() if status != LOST),
        len(done),
        statuses,
        time.perf_counter() - start,
        store.set_aside_reasons,
    )
