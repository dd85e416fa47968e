"""Trapping by contact-angle hysteresis: the quasi-static rest states of a pinned drop.

- :mod:`bendoframe.studies.trapping.quasi_static` - the uniform-pressure rest state of a drop
  with both menisci pinned, and the set of configurations it can rest in.
- :mod:`bendoframe.studies.trapping.authors` - the trapping paper's law and drop as scenes.
"""

from bendoframe.studies.trapping.authors import VOLUME, authors_law, authors_scene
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
    "VOLUME",
    "RestState",
    "authors_law",
    "authors_scene",
    "front_can_rest",
    "front_edge_state",
    "largest_resting_front",
    "rear_for_pressure",
    "rest_state",
    "trapped_intervals",
    "unit_load_deflection",
]
