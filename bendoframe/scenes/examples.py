"""The example scenes that ship inside the package, named ``example:NAME`` wherever a scene
path goes (``bendoframe run example:reference``, ``bendoframe.run("example:reference")``), so
they work after a plain install, from any directory."""

from __future__ import annotations

from pathlib import Path

#: What marks a scene argument as a packaged example rather than a file.
PREFIX = "example:"
DIRECTORY = Path(__file__).resolve().parents[1] / "examples"


def names() -> list[str]:
    """The packaged examples, by name."""
    return sorted(p.stem for p in DIRECTORY.glob("*.toml"))


def summary(name: str) -> str:
    """The first comment line of the example ``name``: what it runs."""
    for line in (DIRECTORY / f"{name}.toml").read_text().splitlines():
        if line.startswith("#"):
            return line.lstrip("# ").strip()
    return ""


def scene_path(path: str | Path) -> Path:
    """``path`` itself, or the packaged file ``example:NAME`` names.

    Raises
    ------
    ValueError
        If ``example:NAME`` names no packaged example (the message lists them).
    """
    text = str(path)
    if not text.startswith(PREFIX):
        return Path(path)
    name = text[len(PREFIX):].removesuffix(".toml")
    if name not in names():
        raise ValueError(f"{text!r}: no such example; the packaged ones are "
                         + ", ".join(PREFIX + n for n in names()))
    return DIRECTORY / f"{name}.toml"
