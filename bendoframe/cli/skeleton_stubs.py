"""What each kind's skeleton holds for ``bendoframe new-plugin``: its imports and the method
the author writes, with a docstring that says what it must return (an observer's skeleton
works as it is)."""

from __future__ import annotations

from dataclasses import dataclass

from bendoframe.interfaces.effect import TERMS


@dataclass(frozen=True)
class Stub:
    """A kind's skeleton: what it imports, the method to write and what that returns.

    ``body`` replaces the single stub method with methods of its own (an observer's skeleton
    works as it is: it counts the steps and keeps the front meniscus's furthest point).
    """

    interfaces: tuple[str, ...]
    signature: str
    returns: str
    numpy: bool = False
    extra: str = ""
    #: The imports are there for the author's first lines (the stub does not use them).
    hint_imports: bool = False
    body: str = ""


_OBSERVER_BODY = '''
    def started(self, step: Step) -> None:
        """The run starts (t = 0, the initial state): forget any earlier run."""
        self.steps = 0
        self.furthest = {"x_plus": step.menisci[1], "t": step.t}

    def accepted(self, step: Step) -> Stop | None:
        """The run advanced by ``step``: keep what to report; a Stop would end the run."""
        self.steps += 1
        x_plus = step.menisci[1]
        if x_plus > self.furthest["x_plus"]:
            self.furthest = {"x_plus": x_plus, "t": step.t}
        return None

    def value(self) -> dict:
        """What the observer found, JSON-able: the steps and the front's furthest point.

        It goes into the result file under "observers" and into `bendoframe run --json`.
        """
        return {"steps": self.steps, **self.furthest}
'''

STUBS = {
    "support": Stub(
        (
            "DEFLECTION",
            "MOMENT",
            "SHEAR",
            "SLOPE",
            "BeamSupport",
            "EndConditions",
            "SupportConditions",
        ),
        "conditions(self) -> SupportConditions",
        "Two linear conditions on (w, w_x, w_xx, w_xxx) at x = 0 and two at x = 1.\n\n"
        "The paper's strip (supplement eq. E:BC_base) is\n"
        "SupportConditions(at_0=EndConditions(np.array([DEFLECTION, SLOPE])),\n"
        "                  at_1=EndConditions(np.array([MOMENT, SHEAR]))).",
        numpy=True,
        hint_imports=True,
    ),
    "wetting": Stub(
        ("MeniscusState", "WettingLaw"),
        "pressure(self, state: MeniscusState) -> float",
        "The dimensionless pressure w_xxxx just inside the drop at this meniscus.\n\n"
        "Units B H0 / L^4; equal, constant angles give -state.bendability / state.h\n"
        "(supplement eq. E:BC_pressure), of the sign opposite to nu. state.h may be\n"
        "complex (complex-step Jacobian).",
    ),
    "geometry": Stub(
        ("Geometry",),
        "h0(self, x: np.ndarray, derivative: int = 0) -> np.ndarray",
        "The derivative-th x-derivative (0..5) of the undeformed half-gap h0(x).\n\n"
        "Scaled with H0, positive on 0 <= x <= 1, shaped like x, defined a little beyond\n"
        "the strip and holomorphic in x (complex-step Jacobian).",
        numpy=True,
    ),
    "discretiser": Stub(
        ("Discretiser", "System"),
        "build(self, model: Model) -> System",
        "The system for the model: an OdeSystem (dy/dt = f(t, y)) or a BalanceSystem.\n\n"
        "Declare `settings` (SchemeSettings: its resolution parameter, integrator,\n"
        "tolerances, ladder) and `capabilities`. See bendoframe.interfaces.system and the\n"
        'supplement, "Numerical solution".',
        extra="from bendoframe.interfaces.model import Model",
    ),
    "effect": Stub(
        ("Effect",),
        "body_force(self, state: DropState, x: np.ndarray) -> np.ndarray",
        "The body-force pressure gradient G at positions x in the drop.\n\n"
        "It enters the flux as q = -h^3 (p_x - G) / (3 |nu|). An effect may provide any of\n"
        f"{', '.join(TERMS)}; replace this method if yours provides another.",
        numpy=True,
        extra="from bendoframe.interfaces.effect import DropState",
    ),
    "observer": Stub(
        ("Observer", "Step", "Stop"),
        "value(self) -> dict",
        "What the observer found, JSON-able.",
        body=_OBSERVER_BODY,
    ),
}
