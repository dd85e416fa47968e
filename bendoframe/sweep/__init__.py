"""Parameter sweeps: a scene run over a grid or list of any of its fields.

- :mod:`~bendoframe.sweep.spec` - the sweep file (base scene, axes, t_X, limits)
- :mod:`~bendoframe.sweep.cases` - expansion into cases, each named by a content hash
- :mod:`~bendoframe.sweep.record` - one case run and reduced to a flat record
- :mod:`~bendoframe.sweep.store` - durable part files and the consolidated Parquet table
- :mod:`~bendoframe.sweep.local`, :mod:`~bendoframe.sweep.distributed` - executors
- :mod:`~bendoframe.sweep.runner` - :func:`run_sweep`, with resume and a progress bar

Optional dependencies (the ``sweep`` extra): pyarrow writes the Parquet table, pandas
reads it back, tqdm draws the progress bar, dask[distributed] runs cases on a cluster.
"""

import sys
import types

from .cases import Case, expand
from .record import run_case, t_X_column
from .runner import SweepOutcome, run_sweep
from .spec import SweepError, SweepSpec, load_sweep, sweep_from_mapping
from .store import SweepStore, load_results

__all__ = [
    "Case",
    "SweepError",
    "SweepOutcome",
    "SweepSpec",
    "SweepStore",
    "expand",
    "load_results",
    "load_sweep",
    "run_case",
    "run_sweep",
    "sweep_from_mapping",
    "t_X_column",
]


class _CallableSweepPackage(types.ModuleType):
    """This package, callable as :func:`bendoframe.sweep` (the notebook API).

    ``bendoframe.sweep`` names both this package and the function: importing the package
    rebinds the name on ``bendoframe``, so the package forwards a call to the function.
    """

    def __call__(self, *args, **kwargs):
        from ..api import sweep

        return sweep(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableSweepPackage
