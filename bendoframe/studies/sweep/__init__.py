"""Parameter sweeps: a scene run over a grid or list of any of its fields.

- :mod:`~bendoframe.studies.sweep.spec` - the sweep file (base scene, axes, t_X, limits)
- :mod:`~bendoframe.studies.sweep.cases` - expansion into cases, each named by a content hash
- :mod:`~bendoframe.studies.sweep.record` - one case run and reduced to a flat record
- :mod:`~bendoframe.studies.sweep.store` - durable part files and the consolidated Parquet table
- :mod:`~bendoframe.studies.sweep.local`, :mod:`~bendoframe.studies.sweep.distributed` - executors
- :mod:`~bendoframe.studies.sweep.runner` - :func:`run_sweep`, with resume and a progress bar

Optional dependencies (the ``sweep`` extra): pyarrow writes the Parquet table, pandas
reads it back, tqdm draws the progress bar, dask[distributed] runs cases on a cluster.
The names below load on first use, so that the pool of :mod:`.local` (a fit's workers
use it) needs none of them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from bendoframe.studies.lazy_names import lazy_getattr

if TYPE_CHECKING:
    from bendoframe.studies.sweep.cases import Case, expand
    from bendoframe.studies.sweep.record import run_case, t_X_column
    from bendoframe.studies.sweep.runner import SweepOutcome, run_sweep
    from bendoframe.studies.sweep.spec import SweepError, SweepSpec, load_sweep, sweep_from_mapping
    from bendoframe.studies.sweep.store import SweepStore, load_results

__getattr__ = lazy_getattr(__name__, {
    "Case": ".cases", "expand": ".cases", "run_case": ".record", "t_X_column": ".record",
    "SweepOutcome": ".runner", "run_sweep": ".runner", "SweepError": ".spec", "SweepSpec": ".spec",
    "load_sweep": ".spec", "sweep_from_mapping": ".spec", "SweepStore": ".store", "load_results": ".store",
})

__all__ = [
    "Case", "SweepError", "SweepOutcome", "SweepSpec", "SweepStore", "expand", "load_results",
    "load_sweep", "run_case", "run_sweep", "sweep_from_mapping", "t_X_column",
]
