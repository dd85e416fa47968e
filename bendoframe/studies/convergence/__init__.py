"""Convergence and work-precision studies: how much accuracy each setting buys, and its cost.

- :func:`study` runs a scene over a scheme's resolutions (its cells, its degree),
  tolerances, discretisers and integrators and returns a :class:`ConvergenceTable`
  (``rows``, ``reference``, ``observed_order``, ``omissions``, ``cheapest(digits)``,
  ``to_csv``, ``to_json``);
- :func:`work_precision` draws error against wall time, one line per series;
- :mod:`.richardson` holds the extrapolation and the observed order;
- :mod:`.quantities` the quantities of interest (``t_X:0.7``, ``x_plus_final``,
  ``touch_time``, ``wall_shape:T``).

:func:`study` needs tqdm and :func:`work_precision` matplotlib (the ``convergence`` extra).
The names load on first use (:mod:`bendoframe.studies.lazy_names`), those of
:mod:`.richardson` aside: the rest works without the extra, and the command line, which reads
:mod:`.quantities` to describe its options, starts without the study machinery.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

# loaded now, not on first use: the function richardson shares its name with its submodule,
# which any import of the submodule would otherwise leave in its place (numpy only: cheap)
from bendoframe.studies.convergence.richardson import (
    RichardsonEstimate,
    observed_order,
    richardson,
    significant_digits,
)
from bendoframe.studies.lazy_names import lazy_getattr

if TYPE_CHECKING:
    from bendoframe.studies.convergence.plot import work_precision
    from bendoframe.studies.convergence.quantities import (
        Quantity,
        QuantityUndefined,
        parse_quantity,
    )
    from bendoframe.studies.convergence.settings import Setting
    from bendoframe.studies.convergence.studies import study
    from bendoframe.studies.convergence.table import ConvergenceTable, Row, SeriesOrder

__getattr__ = lazy_getattr(__name__, {
    "Quantity": ".quantities", "QuantityUndefined": ".quantities", "parse_quantity": ".quantities",
    "Setting": ".settings", "ConvergenceTable": ".table", "Row": ".table", "SeriesOrder": ".table",
    "study": ".studies", "work_precision": ".plot",
})

__all__ = [
    "ConvergenceTable", "Quantity", "QuantityUndefined", "RichardsonEstimate", "Row",
    "SeriesOrder", "Setting", "observed_order", "parse_quantity", "richardson",
    "significant_digits", "study", "work_precision",
]
