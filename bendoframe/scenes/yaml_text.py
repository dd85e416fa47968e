"""YAML scenes: PyYAML's safe loader without aliases (loaded only for ``.yaml`` files)."""

from __future__ import annotations

from typing import Any

import yaml

#: What a malformed YAML text raises.
YAMLError = yaml.YAMLError


class _NoAliasLoader(yaml.SafeLoader):
    """PyYAML's safe loader without aliases: ``*name`` is refused where it appears."""

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            raise yaml.composer.ComposerError(
                None, None, "aliases (*name) are not allowed in a scene: write the value out",
                event.start_mark)
        return super().compose_node(parent, index)


def load(text: str) -> Any:
    """The value of a YAML text (aliases refused: a few lines could expand to gigabytes)."""
    return yaml.load(text, Loader=_NoAliasLoader)


def where(exc: yaml.YAMLError) -> str | None:
    """The complaint with its line and column, where the parser marked them."""
    if isinstance(exc, yaml.MarkedYAMLError) and exc.problem_mark is not None:
        mark = exc.problem_mark
        return f"{exc.problem} (line {mark.line + 1}, column {mark.column + 1})"
    return None
