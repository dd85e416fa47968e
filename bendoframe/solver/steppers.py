"""Steppers: one integrator advancing one system, as the controller sees it.

The controller knows only :class:`Stepper`: ``step()``, the state ``(t, y)``, the last step's
dense output, ``project()`` onto the system's invariant and the work ``counts()``. Which
integrator advances a system is decided here, once, from the form the system declares
(``System.form``: ``"ode"`` or ``"balance"``) and the scene's ``numerics.method``.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from bendoframe.interfaces import OdeSystem, System
from bendoframe.interfaces.observer import Dense
from bendoframe.solver.balance_bdf import BalanceBDF
from bendoframe.solver.balance_radau import BalanceRadau

if TYPE_CHECKING:
    from scipy.integrate import OdeSolver

    from bendoframe.toolkit.jacobian import GroupedJacobian



class Stepper(ABC):
    """Advances one system from ``t0`` towards ``t_end`` one accepted step at a time."""

    t: float
    y: np.ndarray

    @abstractmethod
    def step(self) -> str | None:
        """Take one accepted step; return ``None``, or why no step could be taken."""

    @property
    @abstractmethod
    def finished(self) -> bool:
        """True once the stepper has reached ``t_end``."""

    @abstractmethod
    def dense_output(self) -> Dense:
        """The last step's interpolant, ``y(t)`` for t in that step; it stays valid after
        later steps (the profile record reads it at the end of a run)."""

    def project(self, y: np.ndarray) -> np.ndarray:
        """``y`` moved onto the invariants the stepper keeps (an interpolated state keeps them
        only to the interpolation error); the identity where there are none."""
        return y

    @abstractmethod
    def counts(self) -> dict[str, int]:
        """The work done so far: evaluations, Jacobians, LU decompositions."""

    @abstractmethod
    def retune(self, rtol: float, atol: float) -> None:
        """Take the next steps at these tolerances (the step history is kept)."""

    @property
    def step_size(self) -> float | None:
        """The size of the next step the stepper would try (``None`` where it does not say)."""
        return None


class NDFStepper(Stepper):
    """The NDF/BDF integrator (:mod:`~bendoframe.solver.balance_bdf`) on a system in balance form,
    or on an ODE as its special case (:mod:`~bendoframe.solver.ode_form`)."""

    def __init__(self, solver: BalanceBDF, jacobian: GroupedJacobian | None = None) -> None:
        self.solver = solver
        self.jacobian = jacobian

    t = property(lambda self: self.solver.t)
    y = property(lambda self: self.solver.y)

    def step(self) -> str | None:
        return self.solver.step()

    @property
    def finished(self) -> bool:
        return self.solver.status == "finished"

    def dense_output(self) -> Dense:
        return self.solver.dense_output()

    def project(self, y: np.ndarray) -> np.ndarray:
        return self.solver.project(y)

    def retune(self, rtol: float, atol: float) -> None:
        self.solver.retune(rtol, atol)

    def counts(self) -> dict[str, int]:
        grouped = self.jacobian.evaluations * len(self.jacobian.groups) if self.jacobian else 0
        return {**self.solver.counts(), "rhs_evaluations_in_jacobians": grouped}

    @property
    def step_size(self) -> float:
        return float(self.solver.h)


def _balance(system, t0, y0, t_end, rtol, atol, first_step) -> Stepper:
    # the BDF starts at order 1 (backward Euler), so from a step of its own
    return NDFStepper(BalanceBDF(system, t0, y0, t_end, rtol=rtol, atol=atol))


def _balance_radau(system, t0, y0, t_end, rtol, atol, first_step) -> Stepper:
    return NDFStepper(BalanceRadau(system, t0, y0, t_end, rtol=rtol, atol=atol, first_step=first_step))


class ScipyStepper(Stepper):
    """One of scipy's ``OdeSolver`` objects on an ODE system dy/dt = f(t, y)."""

    def __init__(self, solver: OdeSolver, jacobian: GroupedJacobian | None) -> None:
        self.solver = solver
        self.jacobian = jacobian

    t = property(lambda self: self.solver.t)
    y = property(lambda self: self.solver.y)

    def step(self) -> str | None:
        message = self.solver.step()
        return message if self.solver.status == "failed" else None

    @property
    def finished(self) -> bool:
        return self.solver.status == "finished"

    def dense_output(self) -> Dense:
        return self.solver.dense_output()

    def retune(self, rtol: float, atol: float) -> None:
        # scipy's Radau reads rtol, atol and newton_tol (set from rtol as in its __init__) at every step
        s = self.solver
        s.rtol, s.atol, s.newton_tol = rtol, atol, BalanceRadau.newton_tolerance(rtol)

    def counts(self) -> dict[str, int]:
        s = self.solver
        grouped = self.jacobian.evaluations * len(self.jacobian.groups) if self.jacobian else 0
        return {"rhs_evaluations": s.nfev, "jacobian_evaluations": s.njev,
                "lu_decompositions": s.nlu, "rhs_evaluations_in_jacobians": grouped}


def _jacobian(system: OdeSystem) -> tuple[Callable, GroupedJacobian | None]:
    """The system's analytic Jacobian, or complex-step / central differences on its sparsity."""
    if system.has_jacobian:
        return system.jacobian, None
    from bendoframe.toolkit.jacobian import GroupedJacobian  # scipy.sparse: only for ODE systems

    grouped = GroupedJacobian(system.rhs, system.jac_sparsity, system.complex_step)
    return grouped, grouped


def _ode_bdf(system: OdeSystem, t0, y0, t_end, rtol, atol, first_step) -> Stepper:
    from bendoframe.solver.ode_form import OdeBDF  # sparse LU: only for ODE systems

    jac, grouped = _jacobian(system)
    solver = OdeBDF(system.rhs, jac, t0, y0, t_end, rtol=rtol, atol=atol,
                    invariant=system.volume_weights, conserves=system.conserves_volume)
    return NDFStepper(solver, grouped)


def _radau(system: OdeSystem, t0, y0, t_end, rtol, atol, first_step) -> Stepper:
    from scipy.integrate import Radau  # scipy.integrate loads only for the scenes that ask for it

    jac, grouped = _jacobian(system)
    first = None if first_step is None else min(first_step, t_end - t0)
    return ScipyStepper(Radau(system.rhs, t0, y0, t_end, rtol=rtol, atol=atol, jac=jac, first_step=first), grouped)


#: (system form, numerics.method) -> how to make its stepper.
STEPPERS: dict[tuple[str, str], Callable[..., Stepper]] = {
    ("ode", "BDF"): _ode_bdf,
    ("ode", "Radau"): _radau,
    ("balance", "BDF"): _balance,
    ("balance", "Radau"): _balance_radau,
}


def methods_for(form: str) -> list[str]:
    """The ``numerics.method`` values that can advance a system of this form."""
    return [method for (f, method) in STEPPERS if f == form]


def make_stepper(system: System, t0: float, y0: np.ndarray, t_end: float, *,
                 method: str, rtol: float, atol: float, first_step: float | None = None) -> Stepper:
    """The stepper for ``system`` (by its declared form) and ``method``, started at ``(t0, y0)``
    (with a first step of ``first_step`` where the integrator can take one: a run that goes
    on in a new system of the same smooth motion)."""
    try:
        make = STEPPERS[(system.form, method)]
    except KeyError:
        raise ValueError(
            f"numerics.method: a system in {system.form} form is advanced by "
            f"{', '.join(methods_for(system.form))}, not {method!r}"
        ) from None
    return make(system, t0, y0, t_end, rtol, atol, first_step)
