"""What a finished case got: handled, or which kind of failure.

A result file is checked independently of bendoframe's reader (numpy and json only): its
paths finite, time increasing, 0 <= x_- < x_+ <= 1 for every drop, the smallest gap
positive, and each drop's volume (the area between the deflected strips, conserved by the
model without effects) within 0.1% of its start.
"""

from __future__ import annotations

import hashlib
import json
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hostile_cases.case import Case

FAILURES = ("traceback", "hang", "accepted-wrongly", "data-lost", "mismatch")
PHYSICAL = {"reached_x1", "reached_x0", "walls_touch", "equilibrium", "t_end", "evaporated", "pinned"}


@dataclass
class Observed:
    status: int | None  # None: killed at the timeout
    stdout: str
    stderr: str
    wall_s: float


def digest(path: Path) -> str | None:
    """SHA-256 of a regular file, None when it is absent or not a regular file."""
    if not path.is_file() or path.is_symlink():
        return None
    return hashlib.sha256(path.read_bytes()).hexdigest()


def whole(path: Path) -> str:
    """'' when an output file is complete for its kind, else what is wrong with it."""
    if not path.exists():
        return "missing"
    if path.is_dir():
        return ""
    data = path.read_bytes()
    kind = path.suffix.lower()
    checks = {
        ".png": lambda: data.startswith(b"\x89PNG") and data.rstrip(b"\0").endswith(b"IEND\xaeB`\x82"),
        ".gif": lambda: data.startswith(b"GIF8") and data.endswith(b";"),
        ".pdf": lambda: data.startswith(b"%PDF") and b"%%EOF" in data[-64:],
        ".svg": lambda: b"</svg>" in data[-64:],
        ".mp4": lambda: len(data) > 8 and data[4:8] == b"ftyp",
        ".json": lambda: json.loads(data) is not None,
        ".parquet": lambda: data[:4] == b"PAR1" and data[-4:] == b"PAR1",
        ".npz": lambda: zipfile.ZipFile(path).testzip() is None,
        ".csv": lambda: data.endswith(b"\n"),
    }
    try:
        ok = checks.get(kind, lambda: True)()
    except (ValueError, zipfile.BadZipFile, OSError):
        ok = False
    return "" if ok else "not whole"


def physics(path: Path) -> tuple[str | None, str]:
    """(status, problem) of a result file; problem '' when it is physically possible."""
    try:
        with np.load(path, allow_pickle=False) as z:
            meta = json.loads(str(z["meta"]))
            arrays = {k: np.asarray(z[k]) for k in z.files if k != "meta"}
    except (OSError, ValueError, KeyError, zipfile.BadZipFile) as exc:
        return None, f"unreadable result: {exc}"
    status = meta.get("status")
    t = arrays.get("t")
    lo, hi = arrays.get("drop_x_minus"), arrays.get("drop_x_plus")
    if t is None or lo is None or hi is None or len(t) == 0:
        return status, "no path"
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
        return status, "non-finite path"
    if np.any(np.diff(t) < 0):
        return status, "time runs backwards"
    eps = 1e-9
    if np.any(lo < -eps) or np.any(hi > 1 + eps) or np.any(lo >= hi):
        return status, f"menisci out of order or range: x_- = {lo[-1]}, x_+ = {hi[-1]}"
    gap = arrays.get("min_gap")
    if gap is not None and (not np.all(np.isfinite(gap)) or np.any(gap <= 0)):
        return status, f"gap not positive: {np.min(gap)}"
    volume = arrays.get("drop_volume")
    effects = meta.get("scene", {}).get("physics", {}).get("effects")
    if volume is not None and volume.shape == lo.shape and not effects and status in PHYSICAL:
        drift = np.abs(volume[-1] - volume[0]) / np.abs(volume[0])
        if not np.all(np.isfinite(volume)) or np.any(drift > 1e-3 + declared_leak(meta)):
            return status, f"drop volume went from {volume[0]} to {volume[-1]}"
    return status, ""


def declared_leak(meta: dict) -> float:
    """The volume a scheme's own equations leak, relative (as its system declares it):
    finite volume with the supplement's face flux at the menisci loses O(dz^2), 0.5 dz^2
    with dz = 1 / cells on the mapped drop; every other scheme here conserves it."""
    scheme = meta.get("scene", {}).get("numerics", {}).get("discretiser", {})
    if not isinstance(scheme, dict) or scheme.get("name") != "finite-volume":
        return 0.0
    if scheme.get("boundary_flux", "paper") == "conservative":
        return 0.0
    return 0.5 / float(scheme.get("cells", 100)) ** 2


def scene_value(path: Path, key: str) -> object:
    with np.load(path, allow_pickle=False) as z:
        node = json.loads(str(z["meta"])).get("scene", {})
    for part in key.split("."):
        node = node.get(part) if isinstance(node, dict) else None
    return node


def _lines(text: str) -> list[str]:
    return [line for line in text.splitlines() if line.strip()]


def _files(root: Path) -> set[Path]:
    return {p for p in root.rglob("*") if p.is_file() or p.is_symlink()}


@dataclass
class Before:
    """What the working directory held before the command: its files and the inputs' hashes."""

    files: set[Path]
    hashes: dict[Path, str | None]

    @classmethod
    def take(cls, case: Case, workdir: Path) -> Before:
        inputs = [workdir / name for name in [*case.files, *case.protect] if name not in case.outputs]
        return cls(_files(workdir), {p: digest(p) for p in inputs})


def _data_lost(case: Case, workdir: Path, before: Before) -> str:
    for path, old in before.hashes.items():
        if old is not None and digest(path) != old:
            return f"input {path.name} was overwritten"
    for path in sorted(_files(workdir) - before.files):
        if path.name.startswith(".") and path.name.endswith(".tmp"):
            return f"a temporary was left behind: {path.name}"
        if "invalid" in path.parts:  # a sweep's unreadable part, set aside as it was
            continue
        if not path.is_symlink() and whole(path):
            return f"{path.relative_to(workdir)} is {whole(path)}"
    return ""


def _kind(case: Case, obs: Observed, workdir: Path) -> tuple[str, str]:
    """The outcome the command had (one of case.OUTCOMES, or 'other'), and why."""
    lines = _lines(obs.stderr)
    rc = obs.status
    result = workdir / case.result if case.result else None
    status = physics(result)[0] if result is not None and result.is_file() else None
    if rc == 0:
        return ("failed-status", "") if status == "failed" else ("ok", "")
    if rc == 2:
        return ("refused", "") if len(lines) == 1 else ("other", f"exit 2 with {len(lines)} lines")
    if rc == 1 and lines and ("(-p)" in lines[-1] or "(not installed)" in lines[-1]
                              or "internal error in plugin module" in lines[-1]):
        return "reported-bug", ""
    if rc == 1 and len(lines) <= 1:
        return "failed-status", ""
    if rc in (130, 143):
        return ("interrupted", "") if len(lines) <= 1 else ("other", f"exit {rc} with {len(lines)} lines")
    return "other", f"exit {rc}, {len(lines)} lines on stderr"


def classify(case: Case, obs: Observed, workdir: Path, before: Before) -> tuple[str, str]:
    """(verdict, detail): 'handled' or one of FAILURES."""
    if obs.status is None and case.refuse_within is not None:
        return "data-lost", f"still working after {case.timeout:.0f} s: the outputs were not checked first"
    if obs.status is None:
        return "hang", f"no exit within {case.timeout:.0f} s"
    traced = "Traceback (most recent call last)" in obs.stderr
    if traced and "reported-bug" not in case.expect:
        return "traceback", _lines(obs.stderr)[-1][:300]
    lost = _data_lost(case, workdir, before)
    if lost:
        return "data-lost", lost
    present = [name for name in case.forbid if (workdir / name).exists()]
    if present:
        return "accepted-wrongly", f"wrote {present[0]} (a cut or failed run drawn)"
    result = workdir / case.result if case.result else None
    if result is not None and result.is_file():
        status, problem = physics(result)
        if problem and status in PHYSICAL:
            return "accepted-wrongly", f"status {status} with {problem}"
    kind, why = _kind(case, obs, workdir)
    if kind == "refused" and case.refuse_within is not None and obs.wall_s > case.refuse_within:
        return "data-lost", f"refused after {obs.wall_s:.1f} s of work (the check came last)"
    if kind in ("ok", "failed-status") and obs.status == 0:
        missing = [name for name in case.outputs if whole(workdir / name)]
        if missing:
            return "data-lost", f"exit 0 but {missing[0]} is {whole(workdir / missing[0])}"
        for key, want in case.scene_values.items():
            got = scene_value(result, key) if result is not None and result.is_file() else None
            if got != want:
                return "accepted-wrongly", f"{key} ran as {got!r}, the file says {want!r}"
    if kind in case.expect:
        return "handled", kind
    if obs.status == 0 and ({"refused", "interrupted", "failed-status"} & set(case.expect)):
        return "accepted-wrongly", f"exit 0 where {'/'.join(case.expect)} was due"
    return "mismatch", why or f"{kind} where {'/'.join(case.expect)} was due"
