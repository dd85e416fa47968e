"""Writing a file so that a reader, or a rerun after a crash, sees the old one or the new one.

The bytes go to a temporary file in the target's directory, are flushed to the disk
(``fsync``) and the temporary is renamed over the target (``os.replace`` is atomic on
POSIX); the directory is then synced so the rename itself survives a power cut. The
temporary is named ``.NAME.PID.XXXX.tmp``: a later write of the same name removes the
temporaries whose process is gone (a ``kill -9`` mid-write), never a live one's. The file
then has the mode a plain ``open`` would give it, ``0o666 & ~umask`` (a temporary is made
private, ``0o600``). Results, sweep tables and records, convergence tables, figures' data and
animations are written here (:func:`replacing` serves a writer that opens its own file);
what is written by a plain ``open``, such as a plot, has that mode already.

Only regular files are replaced: an output path naming a directory, a device or a FIFO is
refused (:class:`OutputPathError`), as is one whose directory cannot be written; the
check runs before the work (:func:`check_output`), so a long run never ends unsaved
because of a path that was wrong from the start.
"""

from __future__ import annotations

import contextlib
import glob
import os
import stat
import tempfile
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import BinaryIO

from bendoframe.results.held_interrupts import interrupts_held

_PREFIX_CHARS = 100  # of the target's name in a temporary's name: NAME_MAX is 255 bytes


class OutputPathError(ValueError):
    """An output path that cannot be written (bad input: the message names the path)."""


def _prefix(path: Path) -> str:
    return f".{path.name[:_PREFIX_CHARS]}."


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    return True


def clean_stale(path: Path) -> list[Path]:
    """Remove the temporaries of ``path`` left by processes that no longer run; those removed."""
    removed = []
    for name in glob.glob(glob.escape(str(path.parent / _prefix(path))) + "*.tmp"):
        pid = Path(name).name[len(_prefix(path)):].split(".", 1)[0]
        if pid.isdigit() and int(pid) != os.getpid() and not _alive(int(pid)):
            with contextlib.suppress(FileNotFoundError):
                os.unlink(name)
                removed.append(Path(name))
    return removed


def _existing_ancestor(path: Path) -> Path:
    parent = path.parent
    while not os.path.lexists(parent) and parent != parent.parent:
        parent = parent.parent
    return parent


def _same_file(path: Path, source: str | Path) -> bool:
    try:
        return os.path.samefile(path, source)
    except (OSError, ValueError):  # one of them does not exist (yet): compare where they lead
        return path.resolve() == Path(source).resolve()


def check_output(path: str | Path, what: str = "output", reads: Iterable[str | Path] = ()) -> Path:
    """``path`` if a result can be written there, else :class:`OutputPathError` naming why.

    Refused: an empty path, a NUL, an existing path that is not a regular file (a
    directory, a device, a FIFO), a parent that is a file, a name longer than the file
    system allows, a directory this process cannot create files in (read-only, no
    permission: tested by creating and removing a temporary, which also holds for root),
    and a file the command ``reads`` (its scene, its result, its track: the output would
    overwrite its own input). A missing directory is created when the file is written.
    """
    text = str(path)
    shown = text if len(text) <= 80 else f"{text[:80]}..."
    if text == "" or text.strip() == "":
        raise OutputPathError(f"{what}: an empty path; name a file, e.g. result.npz")
    if "\0" in text:
        raise OutputPathError(f"{what} {shown!r}: a path holds no NUL character")
    path = Path(path)
    if os.path.lexists(path):
        mode = os.stat(path).st_mode if path.exists() else 0
        if stat.S_ISDIR(mode):
            raise OutputPathError(f"{what} {shown!r} is a directory; name a file in it")
        if not stat.S_ISREG(mode):
            raise OutputPathError(f"{what} {shown!r} is not a regular file; only regular files are replaced")
    ancestor = _existing_ancestor(path)
    if not ancestor.is_dir():
        raise OutputPathError(f"{what} {shown!r}: {ancestor} is not a directory")
    limit = os.pathconf(ancestor, "PC_NAME_MAX")
    for part in path.parts:
        if len(os.fsencode(part)) > limit:
            raise OutputPathError(f"{what} {shown!r}: a name is longer than {limit} bytes")
    try:
        fd, probe = tempfile.mkstemp(dir=ancestor, prefix=_prefix(path) + f"{os.getpid()}.", suffix=".tmp")
    except OSError as exc:
        raise OutputPathError(f"{what} {shown!r}: cannot create files in {ancestor}: {exc.strerror}") from None
    os.close(fd)
    os.unlink(probe)
    for source in reads:
        if _same_file(path, source):
            raise OutputPathError(f"{what} {shown!r} is the input {str(source)[:80]!r}: writing it would "
                                  "overwrite what the command reads; name another file")
    return path


#: A result's suffix: :meth:`~bendoframe.results.result.Result.save` and ``run -o`` write
#: ``.npz`` only, so a result never lands on a scene, a track or a figure.
RESULT_SUFFIXES = (".npz",)


def check_suffix(path: str | Path, what: str, suffixes: Iterable[str], kind: str) -> Path:
    """``path`` if its suffix (in any case) is one of ``suffixes``, else :class:`OutputPathError`
    naming ``what`` and the suffixes: the suffix names the format written."""
    path = Path(path)
    allowed = tuple(suffixes)
    if path.suffix.lower() not in allowed:
        got = repr(path.suffix) if path.suffix else "no suffix"
        raise OutputPathError(f"{what} {str(path)[:80]!r}: {kind} is written as {', '.join(allowed)} "
                              f"(by suffix; got {got})")
    return path


def check_result_output(path: str | Path, what: str, reads: Iterable[str | Path] = ()) -> Path:
    """:func:`check_output`, and a result's suffix (:data:`RESULT_SUFFIXES`)."""
    return check_suffix(check_output(path, what, reads), what, RESULT_SUFFIXES, "a result")


def check_output_files(directory: str | Path, names: Iterable[str], what: str,
                       reads: Iterable[str | Path] = ()) -> Path:
    """``directory`` if each of the files ``names`` can be written in it (:func:`check_output`;
    the directory may not exist yet), else :class:`OutputPathError` naming the first that cannot."""
    directory = Path(directory)
    reads = list(reads)
    if os.path.lexists(directory) and not directory.is_dir():
        raise OutputPathError(f"{what} {str(directory)[:80]!r} is not a directory; name a directory")
    for name in names:
        check_output(directory / name, what, reads)
    return directory


def write_atomic(path: str | Path, write: Callable[[BinaryIO], None]) -> Path:
    """Write ``path`` by calling ``write(fh)`` on a temporary, then rename it over ``path``.

    The file gets the mode a plain ``open`` gives (:func:`shared_mode`: a result is not
    private). On any failure the temporary is removed and the old file, if any, is
    untouched; Ctrl-C and SIGTERM wait until the file is in place (:mod:`.held_interrupts`).
    """
    with interrupts_held(), replacing(path) as tmp, open(tmp, "wb") as fh:
        write(fh)
        fh.flush()
        os.fsync(fh.fileno())
    return Path(path)


@contextlib.contextmanager
def replacing(path: str | Path) -> Iterator[Path]:
    """A temporary path next to ``path`` for a writer that names its own file (pillow, ffmpeg),
    renamed over ``path`` when the block ends, with the mode a plain ``open`` gives
    (:func:`shared_mode`); on any failure it is removed and the old file is untouched.

    The writer must not choose its format by the temporary's suffix (``.tmp``).
    """
    path = Path(path)
    if os.path.lexists(path) and not stat.S_ISREG(os.stat(path).st_mode if path.exists() else 0):
        raise OutputPathError(f"{path} is not a regular file; only regular files are replaced")
    path.parent.mkdir(parents=True, exist_ok=True)
    clean_stale(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=_prefix(path) + f"{os.getpid()}.", suffix=".tmp")
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, shared_mode())  # mkstemp makes it private
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
    _sync_directory(path.parent)


def shared_mode() -> int:
    """``0o666 & ~umask``: the mode ``open`` gives a new file (the umask is read and restored)."""
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def write_bytes_atomic(path: str | Path, data: bytes) -> Path:
    """:func:`write_atomic` of ``data``."""
    return write_atomic(path, lambda fh: fh.write(data))


def _sync_directory(directory: Path) -> None:
    """Make a rename in ``directory`` durable (where the platform can open a directory)."""
    try:
        fd = os.open(directory, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:  # some file systems refuse fsync on a directory; the rename stands
        pass
    finally:
        os.close(fd)
