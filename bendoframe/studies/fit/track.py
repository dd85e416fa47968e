"""Measured meniscus tracks: reading a CSV (or a folder of them) and checking it.

A track is a table with a header row naming its columns::

    # units: s m
    t,x_plus,x_minus,sigma_plus
    0.0,0.0189,0.0102,0.0002
    ...

A track file is read in bounded time and memory (:mod:`bendoframe.results.bounded_read`): a
regular file of at most :data:`MAX_TRACK_BYTES` (a FIFO, a device or a directory is refused
unread), UTF-8 text (a byte-order mark allowed; UTF-16 and binary data refused), a folder of
at most :data:`MAX_TRACKS` files. ``t`` and ``x_plus`` are required; ``x_minus`` (the rear meniscus, where it was tracked)
and the per-point standard uncertainties ``sigma_plus``, ``sigma_minus`` (or ``sigma``
for both) are optional. A ``# units: TIME LENGTH`` comment before the header states the
units; without one they are the scene's (seconds and metres for a laboratory scene, the
capillary time tau_c and the strip length L otherwise).
"""

from __future__ import annotations

import csv
import itertools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from bendoframe.results.bounded_read import InputFileError, read_text
from bendoframe.studies.fit.errors import FitInputError

#: Time units and their size in seconds; ``tau_c`` is the scene's capillary time.
TIME_UNITS = {"s": 1.0, "ms": 1e-3, "min": 60.0, "tau_c": None}
#: Length units and their size in metres; ``L`` is the scene's strip length.
LENGTH_UNITS = {"m": 1.0, "mm": 1e-3, "um": 1e-6, "L": None}
COLUMNS = ("t", "x_plus", "x_minus", "sigma", "sigma_plus", "sigma_minus")
#: A track file larger than this is refused: a camera at 10 000 frames per second for a
#: minute gives 600 000 rows of ~60 characters, 36 MB.
MAX_TRACK_BYTES = 64 << 20
#: A track folder of more repetitions than this is refused (read one by one, each bounded).
MAX_TRACKS = 1000


class TrackError(FitInputError, InputFileError):
    """A track that cannot be read or makes no sense; the message names file and column."""


@dataclass(frozen=True)
class Track:
    """One measured repetition, in its own units (``time_unit``, ``length_unit``).

    ``x_minus`` and the uncertainties are ``None`` where the file has no such column.
    """

    name: str
    t: np.ndarray
    x_plus: np.ndarray
    x_minus: np.ndarray | None = None
    sigma_plus: np.ndarray | None = None
    sigma_minus: np.ndarray | None = None
    time_unit: str | None = None
    length_unit: str | None = None

    @property
    def n_values(self) -> int:
        """The number of measured positions (x_+ and, where tracked, x_-)."""
        return self.t.size * (1 if self.x_minus is None else 2)

    @property
    def has_uncertainties(self) -> bool:
        return self.sigma_plus is not None


def _units(line: str, name: str) -> tuple[str, str]:
    words = line.split(":", 1)[1].split()
    if len(words) != 2 or words[0] not in TIME_UNITS or words[1] not in LENGTH_UNITS:
        raise TrackError(
            f"{name}: '# units:' takes a time unit ({', '.join(TIME_UNITS)}) and a length unit "
            f"({', '.join(LENGTH_UNITS)}), e.g. '# units: s m' (got {line.strip()!r})"
        )
    return words[0], words[1]


def read_csv(path: Path, max_bytes: int = MAX_TRACK_BYTES) -> Track:
    """One track file of at most ``max_bytes``; :class:`TrackError` names the first problem found."""
    name = path.name
    lines = read_text(path, "track", max_bytes, TrackError).splitlines()
    time_unit = length_unit = None
    body = []
    for line in lines:
        stripped = line.strip()
        if stripped.startswith("#"):
            if stripped.lstrip("# ").lower().startswith("units:"):
                time_unit, length_unit = _units(stripped.lstrip("# "), name)
        elif stripped:
            body.append(stripped)
    try:
        rows = list(csv.reader(body))
    except csv.Error as exc:  # a field longer than csv's limit, a stray quote
        raise TrackError(f"{name}: not a CSV table ({exc})") from None
    if not rows:
        raise TrackError(f"{name}: no header row (expected columns t,x_plus[,x_minus][,sigma...])")
    header = [h.strip() for h in rows[0]]
    unknown = [h for h in header if h not in COLUMNS]
    if unknown:
        raise TrackError(f"{name}: unknown column {unknown[0]!r}; allowed: {', '.join(COLUMNS)}")
    if len(set(header)) != len(header):
        raise TrackError(f"{name}: a column is named twice in {header}")
    for required in ("t", "x_plus"):
        if required not in header:
            raise TrackError(f"{name}: no column {required!r} (the header is {','.join(header)})")
    values: dict[str, list[float]] = {h: [] for h in header}
    for number, row in enumerate(rows[1:], start=1):
        if len(row) != len(header):
            raise TrackError(f"{name}: data row {number} has {len(row)} fields, the header {len(header)}")
        for h, cell in zip(header, row):
            try:
                values[h].append(float(cell))
            except ValueError:
                raise TrackError(f"{name}: data row {number}, column {h}: {cell.strip()!r} is not a number") from None
    arrays = {h: np.array(v) for h, v in values.items()}
    sigma = arrays.get("sigma")
    if sigma is not None and ("sigma_plus" in arrays or "sigma_minus" in arrays):
        raise TrackError(f"{name}: give 'sigma' or 'sigma_plus'/'sigma_minus', not both")
    track = Track(
        name=path.name,
        t=arrays["t"],
        x_plus=arrays["x_plus"],
        x_minus=arrays.get("x_minus"),
        sigma_plus=arrays.get("sigma_plus", sigma),
        sigma_minus=arrays.get("sigma_minus", sigma if "x_minus" in arrays else None),
        time_unit=time_unit,
        length_unit=length_unit,
    )
    check(track, name)
    return track


def check(track: Track, name: str) -> None:
    """Finite values, strictly increasing times, positive uncertainties, x_- < x_+."""
    columns = {"t": track.t, "x_plus": track.x_plus, "x_minus": track.x_minus,
               "sigma_plus": track.sigma_plus, "sigma_minus": track.sigma_minus}
    for column, v in columns.items():
        if v is None:
            continue
        bad = np.nonzero(~np.isfinite(v))[0]
        if bad.size:
            raise TrackError(f"{name}: column {column}, data row {bad[0] + 1}: {v[bad[0]]} (values must be finite)")
    if track.t.size == 0:
        raise TrackError(f"{name}: no data rows")
    steps = np.diff(track.t)
    if np.any(steps <= 0.0):
        k = int(np.nonzero(steps <= 0.0)[0][0])
        what = "repeated" if steps[k] == 0.0 else "decreasing"
        raise TrackError(
            f"{name}: column t must increase strictly; data rows {k + 1} and {k + 2} have {what} times "
            f"{track.t[k]:g}, {track.t[k + 1]:g}"
        )
    if track.sigma_plus is not None and "x_minus" in columns and track.x_minus is not None \
            and track.sigma_minus is None:
        raise TrackError(f"{name}: sigma_plus is given but sigma_minus is not (x_minus is tracked)")
    if track.sigma_minus is not None and track.sigma_plus is None:
        raise TrackError(f"{name}: sigma_minus is given but sigma_plus is not")
    for column in ("sigma_plus", "sigma_minus"):
        v = columns[column]
        if v is not None and np.any(v <= 0.0):
            raise TrackError(f"{name}: column {column} must be > 0 (a standard uncertainty)")
    if track.x_minus is not None and np.any(track.x_minus >= track.x_plus):
        k = int(np.nonzero(track.x_minus >= track.x_plus)[0][0])
        raise TrackError(f"{name}: data row {k + 1}: x_minus = {track.x_minus[k]:g} must be < x_plus = {track.x_plus[k]:g}")


def read_tracks(path: str | Path, max_bytes: int = MAX_TRACK_BYTES) -> list[Track]:
    """A track file, or every ``*.csv`` of a folder (one repetition each, sorted by name, at
    most :data:`MAX_TRACKS`), each of at most ``max_bytes``."""
    path = Path(path)
    if path.is_dir():
        files = sorted(itertools.islice(path.glob("*.csv"), MAX_TRACKS + 1))
        if not files:
            raise TrackError(f"{str(path)!r}: a track folder holds .csv files; this one has none")
        if len(files) > MAX_TRACKS:
            raise TrackError(f"{str(path)!r}: more than {MAX_TRACKS} track files; a folder holds one per repetition")
        return [read_csv(f, max_bytes) for f in files]
    if not path.exists():
        raise TrackError(f"track {str(path)!r} does not exist")
    return [read_csv(path, max_bytes)]


#: A measured position may lie this far (a fraction of L) outside 0 <= x <= L: a meniscus
#: tracked at the channel's end carries its measurement error too. Beyond it the number
#: is not a position in this channel (e.g. millimetres read as metres).
CHANNEL_TOLERANCE = 0.02


def check_in_channel(track: Track, length: float) -> None:
    """Every position lies in the channel, 0 <= x <= ``length`` (L in the track's units),
    to within ``CHANNEL_TOLERANCE`` of L."""
    tol = CHANNEL_TOLERANCE * length
    for column, v in (("x_plus", track.x_plus), ("x_minus", track.x_minus)):
        if v is None:
            continue
        outside = np.nonzero((v < -tol) | (v > length + tol))[0]
        if outside.size:
            k = int(outside[0])
            raise TrackError(
                f"{track.name}: column {column}, data row {k + 1}: {v[k]:g} lies outside the channel "
                f"0 <= x <= {length:g}"
            )


def check_enough_points(track: Track, n_free: int) -> None:
    """More measured positions than free parameters (else nothing is determined)."""
    if track.n_values <= n_free:
        raise TrackError(
            f"{track.name}: {track.n_values} measured positions cannot determine {n_free} free "
            f"parameters; the track needs more than {n_free}"
        )


def resolve_units(track: Track, laboratory: bool) -> tuple[str, str]:
    """The track's time and length units: its header's, else the scene's.

    A dimensional unit needs a laboratory scene (a dimensionless one has no tau_c or L in
    seconds and metres); that mistake is a :class:`TrackError`.
    """
    time_unit = track.time_unit or ("s" if laboratory else "tau_c")
    length_unit = track.length_unit or ("m" if laboratory else "L")
    if not laboratory and (time_unit != "tau_c" or length_unit != "L"):
        raise TrackError(
            f"{track.name}: units {time_unit} {length_unit} need a [laboratory] scene; "
            "a dimensionless scene's track is in tau_c and L"
        )
    return time_unit, length_unit
