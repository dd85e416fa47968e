"""Systems written as an ODE, dy/dt = f(t, y): the form the finite-volume and point-force
schemes take, advanced by the NDF integrator (:mod:`bendoframe.solver.ode_form`) or scipy's Radau."""

from __future__ import annotations

from abc import abstractmethod
from typing import TYPE_CHECKING

import numpy as np

from bendoframe.interfaces.system import System

if TYPE_CHECKING:
    import scipy.sparse as sp


class OdeSystem(System):
    """A system whose evolution is ``dy/dt = rhs(t, y)``; the Jacobian is the system's own
    (:meth:`jacobian`) or differenced from :meth:`rhs` on :attr:`jac_sparsity`."""

    form = "ode"
    #: Which entries of the Jacobian may be non-zero (``None``: treat it as dense).
    jac_sparsity: sp.spmatrix | None = None
    #: True when ``rhs`` is holomorphic and accepts complex ``y``: the Jacobian is then
    #: differentiated by complex step, exact to round-off; otherwise by central differences.
    complex_step: bool = False
    #: The weights w of a volume that is linear in the state, V = w @ y (``None``: not
    #: linear). The integrator then puts V where its formulas put it after each step, by
    #: the smallest change that does, along w: Newton's solves keep it only to their
    #: round-off, which grows with the step's stiffness.
    volume_weights: np.ndarray | None = None
    #: Where x_- and x_+ sit in the state vector (:meth:`meniscus_speeds` reads them from ``rhs``).
    menisci_index: tuple[int, int] = (-2, -1)

    @abstractmethod
    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        """dy/dt: the discretised thin-film equation (eq. S26) and the kinematic conditions (eq. S29)."""

    def jacobian(self, t: float, y: np.ndarray) -> sp.spmatrix | np.ndarray | None:
        """The Jacobian df/dy, or ``None`` to let the integrator difference ``rhs``."""
        return None

    @property
    def has_jacobian(self) -> bool:
        """True when :meth:`jacobian` is the system's own."""
        return type(self).jacobian is not OdeSystem.jacobian

    def meniscus_speeds(self, t: float, y: np.ndarray) -> tuple[float, float]:
        """(dx_-/dt, dx_+/dt): the menisci's rows of ``rhs``."""
        f = self.rhs(t, y)
        return f[self.menisci_index[0]], f[self.menisci_index[1]]
