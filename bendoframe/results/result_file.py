"""Reading a result file (``.npz``) strictly: every member declared, its dtype and shape checked.

A result file is a zip archive of ``.npy`` members (:meth:`Result.save`): ``meta``, a JSON
text in a 0-d unicode array, and the arrays of :class:`~bendoframe.solver.record.RunArrays`.
:func:`read` refuses, in one line naming the file and the member or field (a
:class:`ResultFileError`), anything else: a file that is not a regular file or is larger than
:data:`MAX_FILE_BYTES`; an archive whose members would inflate past :data:`MAX_INFLATED`
(read from the zip directory, before anything is inflated) or whose ``meta`` would inflate
past :data:`MAX_META_BYTES`; a member whose ``.npy`` header declares more data than the
member holds (so a forged header cannot allocate); a missing array, an array that is not of
floating point, of the wrong shape or whose times are not finite and increasing; a ``meta``
that is not JSON, names a key twice or holds a field of the wrong type
(:mod:`bendoframe.results.result_meta`). Members that are not declared are ignored.
"""

from __future__ import annotations

import math
import tokenize
import zipfile
import zlib
from pathlib import Path
from typing import Any

import numpy as np

from bendoframe.results import result_meta
from bendoframe.results.bounded_read import InputFileError, check_inflated, open_regular, size_words

#: A result file larger than this is refused. A run at the scene's default limits (100 000
#: steps, one drop, 32 profiles of 201 points) holds 17 arrays of 100 000 float64 values,
#: 13.6 MB before compression; a 20-drop train of 1 000 000 steps holds 0.9 GB.
MAX_FILE_BYTES = 1 << 30
#: The members of a result file may inflate to at most this, in all (a zip bomb is refused
#: from the sizes its directory declares).
MAX_INFLATED = 2 << 30
#: ``meta`` may inflate to at most this: the scene is at most 4 MiB and a pinning run's
#: state changes ~100 bytes each.
MAX_META_BYTES = 64 << 20
#: The longest ``.npy`` header read (numpy's own default limit).
MAX_HEADER = 10_000

#: The path arrays, one value per recorded state; those a file may lack (written before
#: they were recorded) are filled in by :meth:`Result.load`.
PATH = ("t", "x_minus", "x_plus", "dx_minus", "dx_plus", "volume", "min_gap", "min_gap_x",
        "min_gap_deflection", "resolution", "rate_error", "gap_error")
REQUIRED_PATH = ("t", "x_minus", "x_plus", "dx_plus", "volume", "min_gap", "min_gap_x")
#: One column per drop of the scene.
DROPS = ("drop_x_minus", "drop_x_plus", "drop_dx_minus", "drop_dx_plus", "drop_volume")
PROFILES = ("profile_t", "profile_x", "profile_h", "profile_h0")
#: Path arrays that must be finite everywhere (the others hold NaN where undefined); the
#: profiles are finite too.
FINITE = ("t", "x_minus", "x_plus")


class ResultFileError(InputFileError):
    """A file that is not a readable bendoframe result (bad input: one line naming file and field)."""


def _member(archive: zipfile.ZipFile, info: zipfile.ZipInfo, name: str) -> np.ndarray:
    """The array in one ``.npy`` member, its header checked against the member's size first."""
    where = f"{name}: member {info.filename!r}"
    if info.flag_bits & 0x1:
        raise ResultFileError(f"{where} is encrypted")
    if info.compress_type not in (zipfile.ZIP_STORED, zipfile.ZIP_DEFLATED):
        raise ResultFileError(f"{where}: compression method {info.compress_type} (a result is stored or deflated)")
    fmt = np.lib.format
    try:
        with archive.open(info) as fh:
            version = fmt.read_magic(fh)
            if version not in ((1, 0), (2, 0)):
                raise ResultFileError(f"{where}: .npy format version {version} (a result writes 1.0)")
            header = fmt.read_array_header_1_0 if version == (1, 0) else fmt.read_array_header_2_0
            shape, fortran, dtype = header(fh, max_header_size=MAX_HEADER)
            if any(n < 0 for n in shape) or dtype.hasobject or dtype.names is not None:
                raise ResultFileError(f"{where}: shape {shape}, dtype {dtype} is no array of numbers or text")
            nbytes = math.prod(shape) * dtype.itemsize
            if nbytes != info.file_size - fh.tell():
                raise ResultFileError(f"{where}: its header declares {nbytes} bytes of data, "
                                      f"the member holds {info.file_size - fh.tell()}")
            data = fh.read(nbytes)
    # numpy parses the header's dict with tokenize and ast: a damaged one raises their errors
    # and zipfile refuses a member needing a zip feature it lacks (NotImplementedError)
    except (ValueError, EOFError, zipfile.BadZipFile, zlib.error, OSError, SyntaxError, tokenize.TokenError,
            NotImplementedError) as exc:
        if isinstance(exc, ResultFileError):
            raise
        raise ResultFileError(f"{where} is not a readable .npy array ({_said(exc)})") from None
    return np.frombuffer(data, dtype=dtype).reshape(shape, order="F" if fortran else "C")


def _said(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {text[:120]}" if text else type(exc).__name__


def _floats(raw: dict[str, np.ndarray], names: tuple[str, ...], name: str) -> dict[str, np.ndarray]:
    """The members ``names`` that are present, as float64 arrays (a non-float member refused)."""
    out = {}
    for key in names:
        if key not in raw:
            continue
        array = raw[key]
        if array.dtype.kind != "f" or array.dtype.itemsize not in (4, 8):
            raise ResultFileError(f"{name}: {key} holds {array.dtype}, not floating-point numbers")
        out[key] = array.astype(np.float64)
    return out


def _need(arrays: dict[str, np.ndarray], name: str, key: str, shape: tuple[int | None, ...], said: str) -> None:
    """Refuse ``arrays[key]`` unless its shape is ``shape`` (``None``: any length there)."""
    got = arrays[key].shape
    if len(got) != len(shape) or any(s is not None and s != g for s, g in zip(shape, got)):
        raise ResultFileError(f"{name}: {key} has shape {got}; expected {said}")


def _shapes(arrays: dict[str, np.ndarray], name: str) -> None:
    """Every array of the shape its kind declares, the path's times finite and increasing."""
    for key in (*REQUIRED_PATH, "profile_t", "profile_x", "profile_h"):
        if key not in arrays:
            raise ResultFileError(f"{name}: no array {key!r} (a result file holds {', '.join(REQUIRED_PATH)} "
                                  "and the profiles)")
    n = arrays["t"].shape[0] if arrays["t"].ndim == 1 else 0
    if n < 1:
        raise ResultFileError(f"{name}: t has shape {arrays['t'].shape}; expected (n,) with n >= 1 states")
    for key in PATH:
        if key in arrays:
            _need(arrays, name, key, (n,), f"({n},), one value per state as t")
    present = [key for key in DROPS if key in arrays]
    if present and len(present) < len(DROPS):
        missing = next(key for key in DROPS if key not in arrays)
        raise ResultFileError(f"{name}: no array {missing!r} beside {present[0]!r} (the drop arrays go together)")
    columns = [arrays[key].shape[1] for key in DROPS if key in arrays and arrays[key].ndim == 2]
    k = max(columns[0], 1) if columns else 1
    for key in DROPS:
        if key in arrays:
            _need(arrays, name, key, (n, k), f"({n}, {k}), one column per drop as the other drop arrays")
    for key in FINITE:
        bad = np.nonzero(~np.isfinite(arrays[key]))[0]
        if bad.size:
            raise ResultFileError(f"{name}: {key}[{bad[0]}] = {arrays[key][bad[0]]} (must be finite)")
    back = np.nonzero(np.diff(arrays["t"]) < 0.0)[0]
    if back.size:
        raise ResultFileError(f"{name}: t decreases at index {int(back[0]) + 1} (times are in order)")
    _need(arrays, name, "profile_t", (None,), "(m,), one time per kept profile")
    _need(arrays, name, "profile_x", (None,), "(p,), the points of every profile")
    for key in ("profile_t", "profile_x", "profile_h", "profile_h0"):
        if key in arrays and not np.all(np.isfinite(arrays[key])):
            raise ResultFileError(f"{name}: {key} holds a value that is not finite")
    if np.any(np.diff(arrays["profile_t"]) < 0.0):
        raise ResultFileError(f"{name}: profile_t decreases (the profiles are kept in time order)")
    m, p = arrays["profile_t"].shape[0], arrays["profile_x"].shape[0]
    _need(arrays, name, "profile_h", (m, p) if m else (0, None), f"({m}, {p}), a profile per time of profile_t")
    if "profile_h0" in arrays:
        _need(arrays, name, "profile_h0", (p,) if m else (None,), f"({p},), h0 at each point of profile_x")


def read(path: str | Path, max_bytes: int = MAX_FILE_BYTES, max_inflated: int = MAX_INFLATED,
         max_meta: int = MAX_META_BYTES) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """The checked ``meta`` and arrays of the result file at ``path``, or :class:`ResultFileError`."""
    path = Path(path)
    name = path.name
    with open_regular(path, "result", max_bytes, ResultFileError) as fh:
        try:
            archive = zipfile.ZipFile(fh)
        # NotImplementedError: a directory entry asking for a zip version zipfile does not read
        except (zipfile.BadZipFile, zlib.error, OSError, ValueError, EOFError, NotImplementedError):
            raise ResultFileError(f"{name}: not a bendoframe result file (not a zip archive)") from None
        with archive:
            check_inflated(archive, name, max_inflated, ResultFileError)
            members = {info.filename.removesuffix(".npy"): info for info in archive.infolist()}
            if "meta" not in members:
                raise ResultFileError(f"{name}: not a bendoframe result file (no member 'meta')")
            if members["meta"].file_size > max_meta:
                raise ResultFileError(f"{name}: meta inflates to {members['meta'].file_size} bytes, "
                                      f"more than {size_words(max_meta)}")
            wanted = ("meta", *PATH, *DROPS, *PROFILES)
            raw = {key: _member(archive, members[key], name) for key in wanted if key in members}
    meta = result_meta.read(raw.pop("meta"), name, ResultFileError)
    arrays = _floats(raw, (*PATH, *DROPS, *PROFILES), name)
    _shapes(arrays, name)
    result_meta.check_against(meta, arrays["drop_x_plus"].shape[1] if "drop_x_plus" in arrays else 1,
                              name, ResultFileError)
    return meta, arrays
