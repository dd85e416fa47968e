"""Observers: what watches a run without the integrator knowing it (as py-pde's trackers do).

After every accepted step, and at every state change, the controller hands each observer a
:class:`Step`: the time, the state and the step's dense output, with the system that gives
them meaning, so an observer can read the menisci, evaluate the wall anywhere on the strip
or interpolate inside the step. An observer keeps what it is asked to keep, or ends the run
by returning a :class:`Stop`; at the end its :meth:`Observer.value` (JSON-able) goes into
the result file under ``observers`` and into ``bendoframe run --json``.

A scene names its observers (``[run] observers = ["max-deflection", ...]``) as plugins of
this kind; the run's own recorders (the path, the wall profiles, progress, the volume
guard, the step and wall-time limits) are observers of the same interface.
"""

from __future__ import annotations

from abc import abstractmethod
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from bendoframe.interfaces.params import Plugin
from bendoframe.interfaces.status import Status

if TYPE_CHECKING:
    from bendoframe.interfaces.resolution import SpatialError
    from bendoframe.interfaces.system import System

#: A step's interpolant: the state y(t) for t in the step.
Dense = Callable[[float], np.ndarray]


@dataclass(frozen=True)
class Step:
    """The run advanced from ``t_old`` to ``t``: ``y`` at ``t``, ``dense`` over the step, in
    the state layout of ``system``. ``restart`` marks a state change, after which the
    integrator starts afresh (the step is the part of it before the change); ``error`` is the
    system's estimate of its spatial error at ``t``, where it makes one
    (:class:`~bendoframe.interfaces.resolution.SpatialError`)."""

    t_old: float
    t: float
    y: np.ndarray
    dense: Dense
    system: System
    restart: bool = False
    error: SpatialError | None = None

    @property
    def menisci(self) -> tuple[float, float]:
        """(x_-, x_+) at ``t``."""
        return self.system.menisci(self.y)

    def wall(self, x: np.ndarray, t: float | None = None) -> np.ndarray:
        """The half-gap h at positions ``x`` at ``t`` (default: the step's end); a time inside
        the step is read from its interpolant."""
        y = self.y if t is None or t == self.t else self.dense(t)
        return self.system.profile(y, np.asarray(x, dtype=float))

    def deflection(self, x: np.ndarray, t: float | None = None) -> np.ndarray:
        """The deflection w = h - h0 at positions ``x`` at ``t`` (as :meth:`wall`)."""
        x = np.asarray(x, dtype=float)
        return self.wall(x, t) - self.system.model.geometry.h0(x)

    def volume(self) -> float:
        """The drop volume at ``t``."""
        return self.system.volume(self.y)


@dataclass(frozen=True)
class Stop:
    """How and why a run ends."""

    status: Status
    message: str = ""


class Observer(Plugin):
    """Watches a run; every hook but :meth:`value` may be left as it is.

    A plugin observer is registered with ``bendoframe_register_observers`` and named in a
    scene's ``run.observers``; its parameters are its ``Params``, as for any plugin.
    """

    def started(self, step: Step) -> None:
        """The run starts: ``step.t_old == step.t == 0`` and ``step.y`` is the initial state."""

    def changing(self) -> None:
        """The system is about to change its discrete state (a meniscus mode), or the run to
        go on in another system (a new resolution): later steps carry the new one."""

    def accepted(self, step: Step) -> Stop | None:
        """The run has advanced by ``step``; return a :class:`Stop` to end it here."""
        return None

    @abstractmethod
    def value(self) -> Any:
        """What the observer found, JSON-able (numbers, strings, lists, dicts; ``None`` for a
        recorder whose data the result holds elsewhere)."""
