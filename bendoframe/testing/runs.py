"""The runs the checks make: the paper's reference case with one plugin swapped in, on every
installed scheme that can carry it, at short and cheap settings.

A check that runs the model asks :func:`carriers` for the installed discretisers whose
:attr:`~bendoframe.interfaces.Discretiser.capabilities` accept the model (the others are
named with their refusal), builds each at :meth:`Scheme.cheap` settings and integrates
through a :class:`Runs` cache, so that the checks of one plugin share their runs.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bendoframe.host.manager import Plugins, default_plugins
from bendoframe.interfaces import Discretiser, Effect, Observer, System
from bendoframe.interfaces.model import Model
from bendoframe.solver.integrate import integrate
from bendoframe.solver.record import Trajectory
from bendoframe.solver.settings import RunSettings

#: The paper's reference case (supplement, "Numerical solution"): nu = 5, V_hat = 0.3, x_+(0) = 0.7.
REFERENCE = {"bendability": 5.0, "volume": 0.3, "x_plus0": 0.7}
#: A short run: long enough for the menisci to move ~0.03 (the quasi-static bending is
#: set up by t ~ 0.01), short enough for a check to take well under a second.
SHORT_T = 0.05
#: A run to the drop's fate: long enough for the slowest built-in approach to rest
#: (clamped/clamped, decay time 48 / (|nu| V_hat) = 32 at the reference, at rest by t ~ 250),
#: with a step budget that bounds what a drop that never settles can cost.
FATE_T, FATE_STEPS = 1e4, 3000
#: The mean meniscus speed below which a fate run calls the drop at rest: the small-drop
#: drift |nu| V_hat dG(s, s)/ds / 6 is 1e-2..1e-1 at the reference start, so 1e-4 is a drop
#: that has all but stopped, reached in a few decay times instead of the scene default's 20.
REST_SPEED = 1e-4


def reference_model(
    plugins: Plugins | None = None, effects: tuple[Effect, ...] = (), **changes: Any
) -> Model:
    """The paper's reference case with the built-in support, geometry and wetting law;
    ``changes`` replace any of them (a plugin instance) or of the numbers in :data:`REFERENCE`."""
    plugins = plugins or default_plugins()
    parts = {
        "support": plugins["support"].create("clamped-free"),
        "geometry": plugins["geometry"].create("parallel"),
        "wetting": plugins["wetting"].create("equal-angles"),
    }
    return Model(**{**REFERENCE, **parts, **changes}, effects=effects)


def short_run(discretiser: Discretiser, model: Model, resolution: int | None = None,
              rtol: float = 1e-8) -> Trajectory:
    """Integrate to :data:`SHORT_T` (at ``resolution``, if given); returns the trajectory."""
    if resolution is not None:
        discretiser = discretiser.at(resolution)
    system = discretiser.build(model)
    return integrate(system, RunSettings(t_end=SHORT_T, rtol=rtol, atol=rtol * 1e-3))


@dataclass(frozen=True)
class Scheme:
    """An installed discretiser at the settings the checks run it with."""

    discretiser: Discretiser
    method: str
    rtol: float
    atol: float

    @classmethod
    def cheap(cls, discretiser: Discretiser) -> Scheme:
        """``discretiser`` at the first rung of its convergence ladder (the coarsest resolution
        its own study trusts) with its declared integrator and tolerances (what a scene gets)."""
        declared = discretiser.settings
        if declared.ladder is not None:
            low = discretiser.resolution_range()[0]
            discretiser = discretiser.at(max(low, min(declared.ladder.resolutions)))
        return cls(discretiser, declared.method, declared.rtol, declared.atol)

    @property
    def label(self) -> str:
        """The scheme as a scene would name it: ``finite-volume (cells = 25)``."""
        name = self.discretiser.settings.resolution
        at = "" if name is None else f" ({name} = {self.discretiser.resolution})"
        return f"{self.discretiser.name}{at}"

    def volume_tolerance(self, system: System) -> float:
        """How far the scheme's volume may drift over a check's run.

        A system whose semi-discrete equations keep the volume exactly
        (``conserves_volume``) drifts by round-off only: the built-ins measure 1e-15..1e-14 over
        a hundred steps, so 1e-10 leaves four orders for longer runs and worse conditioning.
        Another keeps it to its integration error, a fraction of ``rtol`` per unit of the
        state (the point-force scheme in a taper measures 0.05 rtol over a short run): 10 rtol,
        plus what its equations leak by themselves (``volume_leak``).
        """
        return 1e-10 if system.conserves_volume else 10.0 * self.rtol + system.volume_leak


@dataclass
class Run:
    """One integration: what ran (scheme, model, system) and what came of it."""

    scheme: Scheme
    model: Model
    system: System
    traj: Trajectory
    observers: tuple[Observer, ...] = ()

    @property
    def centre(self) -> np.ndarray:
        """The drop's centre (x_- + x_+) / 2 along the run."""
        return 0.5 * (self.traj.x_minus + self.traj.x_plus)

    @property
    def volume_drift(self) -> float:
        """The largest relative change of the drop volume over the run."""
        return float(np.max(np.abs(self.traj.volume / self.traj.volume[0] - 1.0)))

    def describe(self) -> str:
        """Where and how the run ended, for a failure message."""
        m, tr = self.model, self.traj
        why = f" ({tr.message})" if tr.message else ""
        return (f"on {self.scheme.label} with nu = {m.bendability:g}, V_hat = {m.volume:g}, "
                f"x_+(0) = {m.x_plus0:g} the run ended {tr.status.value}{why} at t = {tr.t[-1]:.4g} "
                f"with the drop at {tr.x_minus[-1]:.4f} < x < {tr.x_plus[-1]:.4f}")


def carriers(model: Model, plugins: Plugins) -> tuple[list[Scheme], list[str]]:
    """The installed schemes that declare they can run ``model`` (at :meth:`Scheme.cheap`
    settings), and why each other one cannot (its own refusal: capabilities, then settings)."""
    schemes, refused = [], []
    for name in plugins["discretiser"].names():
        discretiser = plugins["discretiser"].create(name)
        scheme = Scheme.cheap(discretiser)
        refusal = (discretiser.capabilities.refusal(model, discretiser.name)
                   or scheme.discretiser.check_settings(model, scheme.rtol, scheme.atol))
        if refusal is None:
            schemes.append(scheme)
        else:
            refused.append(refusal)
    return schemes, refused


@dataclass
class Runs:
    """The runs of one plugin's checks, each made once: checks that read the same run share it."""

    plugins_given: Plugins | None = None
    _cache: dict[Hashable, Run] = field(default_factory=dict)

    @property
    def plugins(self) -> Plugins:
        """The plugin set the runs draw their schemes and the reference parts from (looked up
        when a check first runs, not when the checks are listed)."""
        return self.plugins_given or default_plugins()

    def schemes(self, model: Model, what: str) -> list[Scheme]:
        """:func:`carriers` of ``model``; a check of ``what`` that no scheme can run fails."""
        schemes, refused = carriers(model, self.plugins)
        assert schemes, (f"no installed discretiser can run {what}: " + "; ".join(refused))
        return schemes

    def run(self, scheme: Scheme, model: Model, key: Hashable, t_end: float = SHORT_T,
            observers: Callable[[], Sequence[Observer]] | None = None) -> Run:
        """``model`` on ``scheme`` to ``t_end`` (to its fate, at rest or at an end, when
        ``t_end`` is :data:`FATE_T`), once per ``key``; ``observers`` makes fresh observers."""
        full_key = (scheme.label, key, t_end)
        if full_key not in self._cache:
            system = scheme.discretiser.build(model)
            limits = {"rest_speed": REST_SPEED, "max_steps": FATE_STEPS} if t_end >= FATE_T else {}
            settings = RunSettings(t_end=t_end, method=scheme.method, rtol=scheme.rtol,
                                   atol=scheme.atol, **limits)
            watching = tuple(observers()) if observers else ()
            traj = integrate(system, settings, observers=watching)
            self._cache[full_key] = Run(scheme, model, system, traj, watching)
        return self._cache[full_key]
