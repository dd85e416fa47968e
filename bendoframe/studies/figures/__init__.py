"""The paper's figures as functions: each runs its cases as a sweep, draws a PNG with
matplotlib and writes the data behind it (CSV) and a JSON note of settings and timing.

- ``fig3`` - :func:`bendoframe.studies.figures.fig3.make`, t_0.7 against 1/(|nu| V_hat)
- ``fig4`` - :func:`bendoframe.studies.figures.fig4.make`, the t_0.7 map and the touching curve
- ``small-volume`` - :func:`bendoframe.studies.figures.small_volume.make`, nu t_0.7 against V_hat
- ``trapping`` - :func:`bendoframe.studies.figures.trapping.make`, where hysteresis traps a drop (PRF 2021)
- ``train`` - :func:`bendoframe.studies.figures.train.make`, how much sooner drops leave together, and
  when drops between clamps meet

The ``figures`` extra installs matplotlib (plots) with the ``sweep`` extra's packages.
"""

from dataclasses import replace

from bendoframe.interfaces.discretiser import Discretiser
from bendoframe.studies.figures import fig3, fig4, small_volume, train, trapping
from bendoframe.studies.figures.common import FigureData, Settings
from bendoframe.studies.trapping.authors import NUMERICS

#: name -> function(out_dir, settings, **options) -> FigureData
FIGURES = {"fig3": fig3.make, "fig4": fig4.make, "small-volume": small_volume.make,
           "trapping": trapping.make, "train": train.make}


def scheme_of(figure: str, settings: Settings) -> type[Discretiser]:
    """The discretiser the cases of ``figure`` run on: for ``trapping`` the authors' setting
    (:data:`~bendoframe.studies.trapping.authors.NUMERICS`), for the others ``settings``'."""
    if figure == "trapping":
        settings = replace(settings, discretiser=NUMERICS["discretiser"]["name"])
    return settings.scheme()


__all__ = ["FIGURES", "FigureData", "Settings", "scheme_of"]
