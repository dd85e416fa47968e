"""Reading an input file in bounded time and memory: the rules every loader shares.

Scenes, result files, measured tracks and sweep parts are read through here, so each ends a
hostile file in one line naming it, never a hang or an unbounded read:

* only a regular file is read: it is opened with ``O_NONBLOCK`` (a FIFO does not wait for a
  writer) and ``fstat`` refuses a FIFO, a directory or a device (``/dev/zero``) before a
  byte is read;
* a file larger than the caller's cap is refused from its size, before it is read;
* text must be UTF-8 (a UTF-8 byte-order mark is allowed) and hold no NUL (binary data);
* a zip archive (``.npz``) is refused when the inflated sizes its directory declares exceed
  the caller's cap, before anything is inflated (and :mod:`zipfile` stops each member at
  its declared size, so a member that lies about it cannot inflate further).

Each function raises the caller's error class (a :class:`InputFileError`), so a scene says
``SceneError`` and a result file ``ResultFileError``.
"""

from __future__ import annotations

import contextlib
import os
import stat
import zipfile
from collections.abc import Iterator
from pathlib import Path
from typing import BinaryIO

#: Characters of a path or value shown in a message.
ECHO = 60


class InputFileError(ValueError):
    """An input file that cannot be read or does not hold what it should (bad input: one line)."""


def _shown(path: Path) -> str:
    text = str(path)
    return text if len(text) <= ECHO else f"...{text[-ECHO:]}"


def size_words(limit: int) -> str:
    """A byte count in words: ``4 MiB``, ``512 KiB``, ``100 bytes``."""
    for unit, size in (("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)):
        if limit >= size and limit % size == 0:
            return f"{limit // size} {unit}"
    return f"{limit} bytes"


@contextlib.contextmanager
def open_regular(path: str | Path, what: str, max_bytes: int,
                 error: type[InputFileError] = InputFileError) -> Iterator[BinaryIO]:
    """The open binary file at ``path`` if it is a regular file of at most ``max_bytes``."""
    path = Path(path)
    try:
        # O_NONBLOCK: opening a FIFO does not wait for a writer; fstat then refuses it
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
    except OSError as exc:
        raise error(f"cannot read {what} {_shown(path)!r}: {exc.strerror}") from None
    except ValueError:  # an embedded NUL
        raise error(f"cannot read {what} {_shown(path)!r}: a path holds no NUL") from None
    found = os.fstat(fd)
    if not stat.S_ISREG(found.st_mode):
        os.close(fd)
        kind = "a directory" if stat.S_ISDIR(found.st_mode) else "not a regular file"
        raise error(f"cannot read {what} {_shown(path)!r}: {kind}")
    if found.st_size > max_bytes:
        os.close(fd)
        raise error(f"{path.name}: {found.st_size} bytes, larger than {size_words(max_bytes)}; a {what} file is smaller")
    with os.fdopen(fd, "rb") as fh:
        yield fh


def read_bytes(path: str | Path, what: str, max_bytes: int,
               error: type[InputFileError] = InputFileError) -> bytes:
    """The bytes of a regular file of at most ``max_bytes`` (a file growing past it while
    read is refused too)."""
    path = Path(path)
    with open_regular(path, what, max_bytes, error) as fh:
        data = fh.read(max_bytes + 1)
    if len(data) > max_bytes:
        raise error(f"{path.name}: larger than {size_words(max_bytes)}; a {what} file is smaller")
    return data


def decode_text(data: bytes, name: str, what: str, error: type[InputFileError] = InputFileError) -> str:
    """``data`` as UTF-8 text (without a byte-order mark), refusing binary data and UTF-16."""
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise error(f"{name}: UTF-16 text; a {what} is UTF-8 (save it as UTF-8)")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise error(f"{name}: not UTF-8 text (byte {exc.start}: {data[exc.start:exc.start + 1]!r})") from None
    nul = text.find("\0")
    if nul >= 0:
        raise error(f"{name}: binary data, not text (a NUL at character {nul}); a {what} is UTF-8 text")
    return text


def read_text(path: str | Path, what: str, max_bytes: int, error: type[InputFileError] = InputFileError) -> str:
    """The UTF-8 text of a regular file of at most ``max_bytes`` (:func:`decode_text`)."""
    return decode_text(read_bytes(path, what, max_bytes, error), Path(path).name, what, error)


def check_inflated(archive: zipfile.ZipFile, name: str, max_inflated: int,
                   error: type[InputFileError] = InputFileError) -> None:
    """Refuse ``archive`` when its members' declared inflated sizes add up past ``max_inflated``."""
    total = sum(info.file_size for info in archive.infolist())
    if total > max_inflated:
        raise error(f"{name}: its members inflate to {total} bytes, more than {size_words(max_inflated)}")
