"""Running cases on this machine: in-process for one job, else a pool of worker processes.

Each finished record is handed to ``on_record`` in the calling process as soon as it
arrives (the store writes it there, so only one process ever writes the directory). On
``KeyboardInterrupt`` the cases not yet started are cancelled, the running ones are
stopped, and the interrupt is raised again; the records already handed over are safe
on disk, and a rerun starts the stopped cases afresh.
"""

from __future__ import annotations

import multiprocessing
import signal
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from typing import Any

from bendoframe.studies.sweep.cases import Case
from bendoframe.studies.sweep.record import lost_record, run_case

OnRecord = Callable[[dict[str, Any]], None]


def run_serial(cases: list[Case], plugin_modules: tuple[str, ...], on_record: OnRecord) -> None:
    """Run the cases one after another in this process."""
    for case in cases:
        on_record(run_case(case, plugin_modules))


def pool_context() -> multiprocessing.context.BaseContext:
    """``forkserver`` where the platform has it, with :mod:`.warm` preloaded; else ``spawn``.

    Both start workers from a clean, single-threaded process (``fork`` from a process with
    threads is unsafe); the fork server pays the imports and the plugin scan once per
    program, not once per worker and sweep.
    """
    if "forkserver" in multiprocessing.get_all_start_methods():
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload(["bendoframe.studies.sweep.warm"])
        return context
    return multiprocessing.get_context("spawn")


def run_processes(
    cases: list[Case], plugin_modules: tuple[str, ...], on_record: OnRecord, jobs: int
) -> None:
    """Run the cases on ``jobs`` worker processes started by :func:`pool_context`."""
    if jobs <= 1 or len(cases) <= 1:
        run_serial(cases, plugin_modules, on_record)
        return
    pool = ProcessPoolExecutor(
        max_workers=min(jobs, len(cases)), mp_context=pool_context(), initializer=_ignore_interrupts
    )
    try:
        pending: dict[Future, Case] = {pool.submit(run_case, c, plugin_modules): c for c in cases}
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for future in done:
                case = pending.pop(future)
                try:
                    record = future.result()
                except Exception as exc:  # noqa: BLE001 - a worker died (e.g. killed, out of memory)
                    record = lost_record(case, exc)
                on_record(record)
    except BaseException:
        stop(pool)
        raise
    pool.shutdown(wait=True)


def _ignore_interrupts() -> None:
    """In a worker: leave Ctrl-C to the parent, which stops the workers (:func:`stop`)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def stop(pool: ProcessPoolExecutor) -> None:
    """Cancel the queued cases and end the running ones now, not after their case.

    Without this, an interrupted sweep would wait for every worker to finish the case it
    is running (and the one queued behind it) before exiting.
    """
    terminate = getattr(pool, "terminate_workers", None)  # Python >= 3.14
    if terminate is not None:
        terminate()
        return
    # before 3.14 there is no public API; shutdown() forgets the processes, so take them first
    processes = list((pool._processes or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        process.terminate()
