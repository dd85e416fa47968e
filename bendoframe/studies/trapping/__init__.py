"""Trapping by contact-angle hysteresis: the quasi-static rest states of a pinned drop.

- :mod:`bendoframe.studies.trapping.quasi_static` - the uniform-pressure rest state of a drop
  with both menisci pinned, and the set of configurations it can rest in.
"""

from bendoframe.studies.trapping.quasi_static import (
    RestState,
    front_can_rest,
    front_edge_state,
    largest_resting_front,
    rear_for_pressure,
    rest_state,
    trapped_intervals,
    unit_load_deflection,
)

__all__ = [
    "RestState",
    "front_can_rest",
    "front_edge_state",
    "largest_resting_front",
    "rear_for_pressure",
    "rest_state",
    "trapped_intervals",
    "unit_load_deflection",
]
