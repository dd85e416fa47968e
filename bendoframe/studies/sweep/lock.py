"""One sweep at a time per output directory: an exclusive ``flock`` on ``DIR/.lock``.

Two sweeps writing one directory would interleave their manifests and tables, or compute
every case twice. The lock is taken with ``fcntl.flock`` (advisory, released by the
kernel when the process ends, even by ``kill -9``, so it never goes stale); the file holds
the owner's process id, for the message the second sweep prints.
"""

from __future__ import annotations

import fcntl
import os
from pathlib import Path
from typing import Self


class DirectoryBusy(RuntimeError):
    """Another process holds the sweep directory."""


class DirectoryLock:
    """``with DirectoryLock(path):`` holds ``path/.lock`` exclusively, or raises :class:`DirectoryBusy`."""

    def __init__(self, directory: str | Path):
        self.path = Path(directory) / ".lock"
        self._fd: int | None = None

    def __enter__(self) -> Self:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o666)  # the umask decides, as for open()
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            owner = os.read(fd, 32).decode(errors="replace").strip() or "?"
            os.close(fd)
            raise DirectoryBusy(
                f"{self.path.parent} is being written by another sweep (process {owner}); "
                "wait for it to finish, or choose another output directory"
            ) from None
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        self._fd = fd
        return self

    def __exit__(self, *exc) -> None:
        if self._fd is not None:
            os.close(self._fd)  # closing releases the lock; the file stays (removing it would race)
            self._fd = None
