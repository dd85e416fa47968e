"""Where a matplotlib figure may be written: a path :func:`~bendoframe.results.atomic_file.check_output`
accepts whose suffix names a format matplotlib writes (``savefig`` chooses the format by the
suffix and refuses any other, after the work that made the figure)."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

from bendoframe.extras import needs
from bendoframe.results.atomic_file import check_output, check_suffix

with needs("bendoframe.results.plots", "plots"):
    from matplotlib.backend_bases import FigureCanvasBase


def figure_suffixes() -> tuple[str, ...]:
    """The suffixes matplotlib's ``savefig`` writes (``.png``, ``.pdf``, ``.svg``, ...)."""
    return tuple(f".{name}" for name in sorted(FigureCanvasBase.get_supported_filetypes()))


def check_figure_output(path: str | Path, what: str, reads: Iterable[str | Path] = ()) -> Path:
    """``path`` if a figure can be written there, else :class:`~bendoframe.results.atomic_file.OutputPathError`
    naming ``what`` and the formats matplotlib supports."""
    return check_suffix(check_output(path, what, reads), what, figure_suffixes(), "a figure")
