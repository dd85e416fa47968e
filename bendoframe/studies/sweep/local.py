"""Running cases on this machine: in-process for one job, else a pool of worker processes.

The cases go in batches (:func:`batches`): a worker runs a batch's cases together
(:func:`.record.run_cases`) and hands over their records when the batch is done. Each finished record is handed to ``on_record`` in the calling process as soon as it
arrives (the store writes it there, so only one process ever writes the directory). On
``KeyboardInterrupt`` the cases not yet started are cancelled, the running ones are
stopped, and the interrupt is raised again; the records already handed over are safe
on disk, and a rerun starts the stopped cases afresh.

Inside :func:`.kept_workers.workers_kept` the pool is kept for the next sweep instead of
being shut down at the end of this one.

A worker that dies (killed, out of memory, a script that starts a sweep without the
``if __name__ == "__main__":`` guard) breaks the pool: its cases are not results. They are
run again on a fresh pool, up to :data:`ATTEMPTS` times, and then handed over as ``lost``
records, which the store does not keep, so the next run tries them again. Each worker
watches its parent and exits when the parent is gone (``kill -9``), instead of finishing
its case for nobody.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import threading
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from multiprocessing import forkserver, resource_tracker
from typing import Any

from bendoframe.results.held_interrupts import interrupts_held
from bendoframe.studies.sweep.cases import Case
from bendoframe.studies.sweep.kept_workers import forget, kept_pool
from bendoframe.studies.sweep.record import lost_record, run_cases

OnRecord = Callable[[dict[str, Any]], None]


def batches(cases: list[Case], batch: int, jobs: int = 1) -> list[list[Case]]:
    """The cases in consecutive batches of at most ``batch``, as many as a whole number of
    rounds of the ``jobs`` workers needs and as even as they can be, so that no worker is
    left with the others' tail (200 cases, batches of 64 and two workers: four of 50, not
    64, 64, 64 and 8, which would leave one worker 128 of them)."""
    if not cases:
        return []
    count = jobs * -(-len(cases) // (batch * jobs))
    size = -(-len(cases) // count)
    return [cases[k : k + size] for k in range(0, len(cases), size)]


def run_serial(cases: list[Case], plugin_modules: tuple[str, ...], on_record: OnRecord, batch: int = 1) -> None:
    """Run the cases in this process, ``batch`` at a time."""
    for chunk in batches(cases, batch):
        for record in run_cases(chunk, plugin_modules):
            on_record(record)


def pool_context() -> multiprocessing.context.BaseContext:
    """``forkserver`` where the platform has it, with :mod:`.warm` preloaded; else ``spawn``.

    Both start workers from a clean, single-threaded process (``fork`` from a process with
    threads is unsafe); the fork server pays the imports and the plugin scan once per
    program, not once per worker and sweep. The fork server is started here, deaf to
    Ctrl-C (:func:`_start_fork_server`).
    """
    if "forkserver" in multiprocessing.get_all_start_methods():
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload(["bendoframe.studies.sweep.warm"])
        _start_fork_server()
        return context
    return multiprocessing.get_context("spawn")


def _start_fork_server() -> None:
    """Start the fork server (if it is not running) with SIGINT blocked.

    Ctrl-C goes to the terminal's whole process group. The fork server takes a second or
    two to import what it preloads, and a worker a moment to reach :func:`_worker_init`;
    a Ctrl-C then raised ``KeyboardInterrupt`` in them and printed their tracebacks after
    the sweep's own "interrupted" line. A blocked signal is inherited across the fork
    server's exec and by every worker forked from it, so neither ever sees SIGINT (the
    workers ignore it anyway, and are stopped by :func:`stop`); here the interrupt waits
    until the server is started. The resource tracker is started first: starting it
    unblocks SIGINT, whatever the mask was before.
    """
    resource_tracker.ensure_running()
    with interrupts_held():
        blocked = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
        try:
            forkserver.ensure_running()
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, blocked)


#: Pools tried for the cases of dead workers before they are handed over as ``lost``.
ATTEMPTS = 3


def run_processes(
    cases: list[Case], plugin_modules: tuple[str, ...], on_record: OnRecord, jobs: int, batch: int = 1
) -> None:
    """Run the cases on ``jobs`` worker processes started by :func:`pool_context`, each
    taking ``batch`` cases at a time (fewer: :func:`batches`)."""
    if jobs <= 1 or len(cases) <= 1:
        run_serial(cases, plugin_modules, on_record, batch)
        return
    todo, lost = list(cases), []
    for _ in range(ATTEMPTS):
        lost = _run_pool(todo, plugin_modules, on_record, jobs, batch)
        todo = [case for case, _ in lost]
        if not todo:
            return
    for case, exc in lost:
        on_record(lost_record(case, exc))


def _run_pool(
    cases: list[Case], plugin_modules: tuple[str, ...], on_record: OnRecord, jobs: int, batch: int
) -> list[tuple[Case, BaseException]]:
    """One pool over ``cases`` in batches; the cases whose worker died, with the executor's exception."""
    chunks = batches(cases, batch, jobs)
    pool = kept_pool(jobs, lambda: _new_pool(jobs))
    kept = pool is not None
    if pool is None:
        pool = _new_pool(min(jobs, len(chunks)))
    lost = []
    try:
        # the workers start as the cases are submitted: a Ctrl-C waits until each is started
        # and known to the pool, which :func:`stop` then ends (a worker started after the
        # interrupt would find the pool's queues gone, and say so with a traceback)
        with interrupts_held():
            pending: dict[Future, list[Case]] = {pool.submit(run_cases, c, plugin_modules): c for c in chunks}
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for future in done:
                chunk = pending.pop(future)
                try:
                    records = future.result()
                except Exception as exc:  # noqa: BLE001 - run_cases returns every case's error: this is the pool's
                    lost += [(case, exc) for case in chunk]
                    continue
                for record in records:
                    on_record(record)
    except BaseException:
        forget(pool)
        stop(pool)
        raise
    if lost:  # a worker died: the pool is broken
        forget(pool)
    if lost or not kept:
        pool.shutdown(wait=True)
    return lost


def _new_pool(workers: int) -> ProcessPoolExecutor:
    return ProcessPoolExecutor(max_workers=workers, mp_context=pool_context(), initializer=_worker_init)


def _worker_init() -> None:
    """In a worker: leave Ctrl-C to the parent (which stops the workers, :func:`stop`), and
    exit when the parent is gone."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    parent = multiprocessing.parent_process()
    if parent is not None:
        threading.Thread(target=_exit_with, args=(parent,), daemon=True, name="parent-watch").start()


def _exit_with(parent: multiprocessing.process.BaseProcess) -> None:
    parent.join()  # returns when the parent's sentinel closes: it has exited
    os._exit(1)


#: How long an interrupted sweep waits for the pool's manager thread to end (it ends as soon as
#: it sees its workers gone, in milliseconds; the bound only keeps a wedged pool from holding the exit).
MANAGER_JOIN_S = 5.0


def stop(pool: ProcessPoolExecutor) -> None:
    """Cancel the queued cases and end the running ones now, not after their case.

    Without this, an interrupted sweep would wait for every worker to finish the case it
    is running (and the one queued behind it) before exiting.
    """
    terminate = getattr(pool, "terminate_workers", None)  # Python >= 3.14
    if terminate is not None:
        terminate()
        return
    # before 3.14 there is no public API; shutdown() forgets the processes and the thread that
    # manages them, so take them first
    processes = list((pool._processes or {}).values())
    manager = pool._executor_manager_thread
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        process.terminate()
    # The manager closes its wake-up pipe as it ends; at exit, Python's own hook wakes every
    # manager still registered, and one that closes the pipe in between makes that write fail
    # with a traceback (concurrent.futures before 3.12). Once it has ended, the hook skips it.
    if manager is not None:
        manager.join(timeout=MANAGER_JOIN_S)
