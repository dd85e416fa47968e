"""Running cases on a Dask distributed cluster (``bendoframe sweep --scheduler tcp://...``).

**dask.distributed** is used because it reaches from a laptop's ``LocalCluster`` to
clusters started by dask-jobqueue (SLURM, PBS), Kubernetes or SSH with the same client
API, and returns each result as it finishes. The workers need bendoframe (and any
``-p`` plugin modules) installed in the same versions; each record carries the worker's
versions and host name, so a mismatch shows in the table.

Records come back to the client, which writes them: the output directory need not be
shared with the workers. The scheduler is reached (:func:`connect`) before anything is
written, so an address that is wrong or down ends at once with one line and no table; a
TCP address is probed with a plain socket first, which fails in milliseconds where the
client would retry for its whole timeout.
"""

from __future__ import annotations

import socket

from bendoframe.extras import needs
from bendoframe.studies.sweep.cases import Case
from bendoframe.studies.sweep.local import OnRecord, batches
from bendoframe.studies.sweep.record import lost_record, run_cases
from bendoframe.studies.sweep.spec import SweepError

#: Seconds to wait for the scheduler before giving up.
CONNECT_TIMEOUT_S = 10.0


def connect(address: str, timeout: float = CONNECT_TIMEOUT_S):
    """A ``dask.distributed.Client`` of the scheduler at ``address``, or :class:`SweepError`."""
    with needs("a sweep on a Dask cluster (--scheduler)", "sweep"):
        from dask.distributed import Client
        from distributed.comm import parse_address
        from distributed.comm.addressing import parse_host_port

    try:
        scheme, location = parse_address(address)
        if scheme == "tcp":
            host, port = parse_host_port(location, 8786)
            if not host:
                raise ValueError("no host")
            socket.create_connection((host, port), timeout=timeout).close()
        return Client(address, timeout=timeout)
    except (ValueError, TypeError) as exc:
        raise SweepError(f"--scheduler {address!r}: not a scheduler address ({exc}); "
                         "e.g. tcp://10.0.0.1:8786") from None
    except OSError as exc:  # refused, unreachable, unknown host, timed out
        reason = exc.strerror or str(exc) or type(exc).__name__
        raise SweepError(f"--scheduler {address!r}: cannot reach the scheduler: {reason}") from None


def run_dask(cases: list[Case], plugin_modules: tuple[str, ...], on_record: OnRecord, client,
             batch: int = 1) -> None:
    """Run the cases on the cluster of ``client`` (from :func:`connect`), one task per batch
    of at most ``batch`` cases (:func:`.record.run_cases`), fewer where the cluster has more
    worker threads than batches."""
    with needs("a sweep on a Dask cluster (--scheduler)", "sweep"):
        from dask.distributed import as_completed

    # batches small enough that every worker thread of the cluster gets one
    chunks = batches(cases, batch, max(1, sum(client.nthreads().values())))
    futures = client.map(
        run_cases,
        chunks,
        plugin_modules=plugin_modules,
        pure=False,
        key=[f"bendoframe-cases-{c[0].case_id}-{c[0].index}-{len(c)}" for c in chunks],
    )
    by_key = {f.key: c for f, c in zip(futures, chunks)}
    try:
        for future in as_completed(futures):
            try:
                records = future.result()
            except Exception as exc:  # noqa: BLE001 - KilledWorker, lost connection: not the cases' results
                records = [lost_record(case, exc) for case in by_key[future.key]]
            for record in records:
                on_record(record)
    except BaseException:
        client.cancel(futures)
        raise
