"""Running cases on a Dask distributed cluster (``bendoframe sweep --scheduler tcp://...``).

**dask.distributed** is used because it reaches from a laptop's ``LocalCluster`` to
clusters started by dask-jobqueue (SLURM, PBS), Kubernetes or SSH with the same client
API, and returns each result as it finishes. The workers need bendoframe (and any
``-p`` plugin modules) installed in the same versions; each record carries the worker's
versions and host name, so a mismatch shows in the table.

Records come back to the client, which writes them: the output directory need not be
shared with the workers.
"""

from __future__ import annotations

from bendoframe.studies.sweep.cases import Case
from bendoframe.studies.sweep.local import OnRecord
from bendoframe.studies.sweep.record import lost_record, run_case


def run_dask(
    cases: list[Case], plugin_modules: tuple[str, ...], on_record: OnRecord, address: str
) -> None:
    """Run the cases on the cluster whose scheduler is at ``address``."""
    from dask.distributed import Client, as_completed  # optional dependency: the sweep extra

    with Client(address) as client:
        futures = client.map(
            run_case,
            cases,
            plugin_modules=plugin_modules,
            pure=False,
            key=[f"bendoframe-case-{c.case_id}-{c.index}" for c in cases],
        )
        by_key = {f.key: c for f, c in zip(futures, cases)}
        try:
            for future in as_completed(futures):
                try:
                    record = future.result()
                except Exception as exc:  # noqa: BLE001 - KilledWorker, lost connection, ...
                    record = lost_record(by_key[future.key], exc)
                on_record(record)
        except BaseException:
            client.cancel(futures)
            raise
