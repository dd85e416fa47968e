"""Effects: physics beyond the paper's model, present only where a scene names them."""

from __future__ import annotations

from .params import Plugin


class Effect(Plugin):
    """An extra physical effect; a discretiser asks it for the terms it contributes."""
