"""Several runs of one layout advanced together: each trajectory what :func:`integrate` gives it."""

from __future__ import annotations

from collections.abc import Sequence

from bendoframe.interfaces import System
from bendoframe.interfaces.observer import Observer
from bendoframe.solver.integrate import integrate
from bendoframe.solver.record import Trajectory
from bendoframe.solver.resolution_control import ResolutionControl
from bendoframe.solver.settings import RunSettings

#: The arguments of :func:`integrate` for one run: (system, settings, observers, resolution).
PreparedRun = tuple[System, RunSettings, Sequence[Observer], ResolutionControl | None]


def integrate_batch(runs: Sequence[PreparedRun]) -> list[Trajectory]:
    """The trajectory of each run, in order, as ``integrate(*run)`` gives it."""
    return [integrate(*run) for run in runs]
