"""Steppers: one integrator advancing one system, as the controller sees it.

The controller knows only :class:`Stepper`: ``step()``, the state ``(t, y)``, the last step's
dense output, ``project()`` onto the system's invariant and the work ``counts()``. Which
integrator advances a system is decided here, once, from the form the system declares
(``SemiDiscreteSystem.form``: ``"ode"`` or ``"balance"``) and the scene's ``numerics.method``.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable

import numpy as np
from scipy.integrate import OdeSolver, Radau

from bendoframe.interfaces import SemiDiscreteSystem
from bendoframe.solver.balance_bdf import BalanceBDF
from bendoframe.solver.ode_bdf import NEWTON_MAXITER, FreshJacobianBDF
from bendoframe.toolkit.jacobian import GroupedJacobian

Dense = Callable[[float], np.ndarray]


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
        """The last step's interpolant, ``y(t)`` for t in that step."""

    def project(self, y: np.ndarray) -> np.ndarray:
        """``y`` moved onto the invariants the stepper keeps (an interpolated state keeps them
        only to the interpolation error); the identity where there are none."""
        return y

    @abstractmethod
    def counts(self) -> dict[str, int]:
        """The work done so far: evaluations, Jacobians, LU decompositions."""


class BalanceStepper(Stepper):
    """:class:`~bendoframe.solver.balance_bdf.BalanceBDF` on a system in balance form."""

    def __init__(self, system, t0: float, y0: np.ndarray, t_end: float, rtol: float, atol: float) -> None:
        self.solver = BalanceBDF(system, t0, y0, t_end, rtol=rtol, atol=atol)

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

    def counts(self) -> dict[str, int]:
        s = self.solver
        return {"rhs_evaluations": s.nfev, "jacobian_evaluations": s.njev, "lu_decompositions": s.nlu,
                "rhs_evaluations_in_jacobians": 0}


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

    def counts(self) -> dict[str, int]:
        s = self.solver
        grouped = self.jacobian.evaluations * len(self.jacobian.groups) if self.jacobian else 0
        return {"rhs_evaluations": s.nfev, "jacobian_evaluations": s.njev,
                "lu_decompositions": s.nlu, "rhs_evaluations_in_jacobians": grouped}


def _ode(method: str) -> Callable[..., Stepper]:
    def make(system: SemiDiscreteSystem, t0, y0, t_end, rtol, atol) -> Stepper:
        jac = None if system.has_jacobian else GroupedJacobian(system.rhs, system.jac_sparsity, system.complex_step)
        options = {"jac": system.jacobian if system.has_jacobian else jac}
        if method == "BDF":  # full Newton with an analytic Jacobian; J at the predictor otherwise
            solver = FreshJacobianBDF(system.rhs, t0, y0, t_end, rtol=rtol, atol=atol,
                                      refreshes=NEWTON_MAXITER if system.has_jacobian else 0, **options)
        else:
            solver = Radau(system.rhs, t0, y0, t_end, rtol=rtol, atol=atol, **options)
        return ScipyStepper(solver, jac)
    return make


#: (system form, numerics.method) -> how to make its stepper.
STEPPERS: dict[tuple[str, str], Callable[..., Stepper]] = {
    ("ode", "BDF"): _ode("BDF"),
    ("ode", "Radau"): _ode("Radau"),
    ("balance", "BDF"): BalanceStepper,
}


def methods_for(form: str) -> list[str]:
    """The ``numerics.method`` values that can advance a system of this form."""
    return [method for (f, method) in STEPPERS if f == form]


def make_stepper(system: SemiDiscreteSystem, t0: float, y0: np.ndarray, t_end: float, *,
                 method: str, rtol: float, atol: float) -> Stepper:
    """The stepper for ``system`` (by its declared form) and ``method``, started at ``(t0, y0)``."""
    try:
        make = STEPPERS[(system.form, method)]
    except KeyError:
        raise ValueError(
            f"numerics.method: a system in {system.form} form is advanced by "
            f"{', '.join(methods_for(system.form))}, not {method!r}"
        ) from None
    return make(system, t0, y0, t_end, rtol, atol)
