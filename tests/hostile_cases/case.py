"""One hostile case: the files it starts from, the command, and the outcomes it may have.

Outcomes a case may expect (``Case.expect``), each as the project documents it
(docs/reliability.md):

* ``ok``: exit 0, every output asked for present and whole, a result file physically valid;
* ``refused``: exit 2 and exactly one line on stderr, no traceback, nothing written;
* ``failed-status``: exit 0 or 1, at most one line on stderr, and the result (when one is
  asked for) saved with status ``failed``, or (a command without a result) exit 1, one line;
* ``interrupted``: exit 130 or 143, one line, nothing half-written;
* ``reported-bug``: a plugin's own bug: exit 1 and a last line naming the ``-p`` module.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

OUTCOMES = ("ok", "refused", "failed-status", "interrupted", "reported-bug")


@dataclass
class Case:
    """A command run in a fresh directory holding ``files``.

    ``argv`` follows ``bendoframe`` (or ``python`` when ``python`` is set, for the API).
    ``outputs`` are the files the user asked for: with exit 0 each must exist and be whole.
    ``result`` is a result file to check physically when it exists. ``protect`` names
    further inputs (besides ``files``) hashed before and after. ``forbid`` names files
    that must not exist afterwards (a figure of failed cases, a drawing of a cut run).
    ``refuse_within``: a refusal later than this (seconds) threw finished work away.
    ``scene_values``: dotted keys the result's scene must hold with exit 0.
    ``signal``: (signal number, seconds after start). ``then``: a second command run
    after the first (a resume), whose outcome is the case's.
    """

    name: str
    family: str
    command: str
    argv: list[str]
    expect: tuple[str, ...]
    files: dict[str, bytes | str] = field(default_factory=dict)
    outputs: list[str] = field(default_factory=list)
    result: str | None = None
    protect: list[str] = field(default_factory=list)
    forbid: list[str] = field(default_factory=list)
    setup: Callable[[Path], None] | None = None
    python: bool = False
    refuse_within: float | None = None
    scene_values: dict[str, object] = field(default_factory=dict)
    signal: tuple[int, float] | None = None
    then: list[str] | None = None
    fsize: int | None = None
    tmpfs: str | None = None
    timeout: float = 60.0
    shown: str | None = None  # the command line to report, when argv is not it

    def __post_init__(self) -> None:
        bad = [e for e in self.expect if e not in OUTCOMES]
        if bad or not self.expect:
            raise ValueError(f"{self.name}: expected outcomes {self.expect!r}, known {OUTCOMES}")

    def command_line(self) -> str:
        """The shell command this case runs (for the report)."""
        import shlex

        if self.shown is not None:
            return self.shown
        head = ["python"] if self.python else ["bendoframe"]
        return " ".join(shlex.quote(a) for a in head + self.argv)
