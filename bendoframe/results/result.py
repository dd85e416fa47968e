"""Results: the meniscus paths, volume history, end status and provenance of one run.

Saved as a single ``.npz`` holding the arrays and, under ``meta``, a JSON document with
the scene, the status, the solver statistics and the package and plugin versions, so a
file can be understood, and reloaded, without the code or the scene that made it.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from bendoframe.extras import needs
from bendoframe.interfaces.status import Status
from bendoframe.results import drop_paths, error_estimate, result_file, result_view
from bendoframe.results.arguments import PROGRESS, SNAPSHOTS, TIME, Range, check_choice, check_path
from bendoframe.results.atomic_file import RESULT_SUFFIXES, check_suffix, write_atomic
from bendoframe.solver.record import Trajectory
from bendoframe.toolkit.roots import bracketed_root

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.figure import Figure

_START_TOL = 1e-12  # x_+(0) within this of X counts as "started at X"


@dataclass
class Result(Trajectory):
    """One run: its arrays and end (:class:`~bendoframe.solver.record.Trajectory`), with the
    scene that made it and its provenance. Times are in units of tau_c; ``seconds`` converts
    where the scene was laboratory."""

    scene: dict[str, Any] = field(default_factory=dict)
    provenance: dict[str, Any] = field(default_factory=dict)
    derived: dict[str, float] = field(default_factory=dict)
    #: What each of the scene's observers found (``run.observers``), by name.
    observers: dict[str, Any] = field(default_factory=dict)
    #: The name of the scheme's resolution parameter (``"degree"``, ``"cells"``; ``None``: none).
    resolution_name: str | None = None
    #: The relative accuracy the run chose its resolution by (``None``: the scene fixed it).
    accuracy: float | None = None
    #: A Richardson estimate from a second run at half the resolution
    #: (``numerics.richardson``): ``{"resolutions", "order", "t_07", "min_gap"}``.
    richardson: dict[str, Any] | None = None
    #: How the support holds the strip at x = 0 and at x = 1 (``"clamped"``, ``"pinned"``,
    #: ``"sliding"``, ``"free"``: :attr:`~bendoframe.interfaces.SupportConditions.ends`), so a
    #: figure can draw the clamps without the plugin (``None``: a file written before).
    ends: tuple[str, str] | None = None

    # -- quantities ----------------------------------------------------------------------

    @property
    def end(self) -> int | None:
        """The end of the channel the drop reached, 0 or 1 (``None`` if it reached neither)."""
        return self.status.end

    def t_X(self, X: float, drop: int | None = None) -> float | None:
        """Time for the drop's leading meniscus to go from X to 1 along its way out; ``None``
        if the drop did not reach an end from X.

        The way out is measured from the end the drop left by: for a drop reaching x = 1 the
        leading meniscus is x_+ and its progress is x_+; for one reaching x = 0 it is x_- and
        its progress is 1 - x_- (the mirror image, x -> 1 - x, of the paper's strip). Measured
        from t = 0 when the run started at progress X (the paper's convention: the initial
        flat wall is out of equilibrium); otherwise from the last upward crossing of X,
        located on a cubic Hermite interpolant of the meniscus and its recorded speed.

        ``drop`` names one drop of a train by its place in the scene (0 nearest x = 0): its
        own path (:func:`~.drop_paths.drop_path`) up to its departure, by the end it left by
        (the run's "left" events, :func:`~.drop_paths.events`). A drop that others merged into
        keeps its label, and its path goes on as the merged drop's: the front jumps to the
        other drop's front at the merge, and a jump across X sets out from X at the merge time.
        A drop that merged into the one before it (the higher index of a merge) never left:
        ``None``. Without ``drop``: the run's drop; for a train, the drop whose departure
        ended the run (``None`` if the run ended otherwise).
        """
        way = self.way_out(X, drop)
        return None if way is None else way[1] - way[0]

    def way_out(self, X: float, drop: int | None = None) -> tuple[float, float] | None:
        """``(t_from, t_end)``: when the leading meniscus set out from X (0 for a run that started
        there) and when the drop reached its end, as :meth:`t_X` measures them; ``None`` if the
        drop did not reach an end from X.

        Raises
        ------
        TypeError, ValueError
            If ``X`` is not a number in 0 < X < 1, or ``drop`` names no drop of the scene.
        """
        PROGRESS.check(X, "X")
        if drop is not None:
            Range(0).check(drop, "drop")
        if drop is None and self.drop_x_plus.shape[1] > 1:  # a train: the drop that ended the run
            last = [e for e in drop_paths.events(self) if e["kind"] == "left" and e["t"] == self.t[-1]]
            if self.end is None or not last:
                return None
            drop = last[-1]["drops"][0]
        if drop is None:
            if self.end is None:
                return None
            t_end, end = float(self.t[-1]), self.end
            path = drop_paths.DropPath(self.t, self.x_minus, self.x_plus, self.dx_minus, self.dx_plus)
        else:
            path = drop_paths.drop_path(self, drop)  # ValueError for a drop the scene did not have
            gone = drop_paths.departure(self, drop)
            if gone is None:
                return None
            t_end, end = gone
        t_from = _set_out(path, end, X)
        return None if t_from is None else (t_from, t_end)

    def events(self) -> list[dict[str, Any]]:
        """The merges and departures of the run in time order (:func:`.drop_paths.events`), each
        departure with its drop's t_0.7 (:meth:`t_X`), ``"t_07"``."""
        return [{**e, "t_07": self.t_X(0.7, e["drops"][0])} if e["kind"] == "left" else e
                for e in drop_paths.events(self)]

    def drops_at_end(self) -> list[dict[str, Any]]:
        """Every drop on the strip at the run's end (:func:`.drop_paths.on_strip_at_end`):
        ``{"index", "x_minus", "x_plus", "volume"}``, index its place in the scene."""
        return [{"index": i, "x_minus": float(self.drop_x_minus[-1, i]), "x_plus": float(self.drop_x_plus[-1, i]),
                 "volume": float(self.drop_volume[-1, i])} for i in drop_paths.on_strip_at_end(self)]

    def t_X_error(self, X: float) -> float | None:
        """The estimated error of :meth:`t_X` (:func:`.error_estimate.t_X_error`; ``None``
        where t_X is undefined or the scheme makes no estimate)."""
        return error_estimate.t_X_error(self, PROGRESS.check(X, "X"))

    @property
    def min_gap_error(self) -> float | None:
        """The estimated error of the smallest gap (:func:`.error_estimate.min_gap_error`)."""
        return error_estimate.min_gap_error(self)

    @property
    def volume_drift(self) -> float:
        """The largest relative change of the drop volume over the run; of a train, of any
        drop's volume against the liquid it holds (:func:`.drop_paths.volume_drift`)."""
        if self.drop_volume.shape[1] > 1:
            return drop_paths.volume_drift(self)
        return float(np.max(np.abs(self.volume / self.volume[0] - 1.0)))

    def seconds(self, t: float | None) -> float | None:
        """A dimensionless time in seconds (laboratory scenes only)."""
        tau = self.derived.get("capillary_time_s")
        if t is not None:
            TIME.check(t, "t")
        return None if t is None or tau is None else t * tau

    def summary(self) -> dict[str, Any]:
        """The numbers a researcher reads first (the keys of ``bendoframe run --json``)."""
        i = int(np.argmin(self.min_gap))
        out = {
            "status": self.status.value,
            "message": self.message,
            "end": self.end,
            "t": float(self.t[-1]),
            "x_minus": float(self.x_minus[-1]),
            "x_plus": float(self.x_plus[-1]),
            "t_07": self.t_X(0.7),
            "volume_drift": self.volume_drift,
            "min_gap": float(self.min_gap[i]),
            "min_gap_x": float(self.min_gap_x[i]),
            "min_gap_t": float(self.t[i]),
            **result_view.widest_gap(self),
            "t_07_error": self.t_X_error(0.7),
            "min_gap_error": self.min_gap_error,
            "resolution": error_estimate.resolutions_used(self),
            "warnings": error_estimate.warnings(self),
            "steps": int(self.stats.get("steps", 0)),
            "wall_s": self.wall_s,
            "drops": self.drops_at_end(),
            "events": self.events(),
        }
        if self.state_changes:
            out["state_changes"] = self.state_changes
        if self.observers:
            out["observers"] = self.observers
        if self.richardson is not None:
            out["richardson"] = self.richardson
        if "capillary_time_s" in self.derived:
            out.update({"t_s": self.seconds(out["t"]), "t_07_s": self.seconds(out["t_07"]), **self.derived})
        return out

    # -- files ---------------------------------------------------------------------------

    def save(self, path: str | Path) -> Path:
        """Write the result atomically: a reader never sees a half-written file.

        Only a regular file is replaced (:func:`~bendoframe.results.atomic_file.write_atomic`); the
        data are on the disk before the rename. ``path`` ends in ``.npz``, as ``run -o`` does
        (:func:`~bendoframe.results.atomic_file.check_suffix`): a result never replaces a scene.
        """
        path = check_suffix(check_path(path, "path"), "path", RESULT_SUFFIXES, "a result")
        meta = {
            "format": "bendoframe-result/1",
            "status": self.status.value,
            "message": self.message,
            "stats": self.stats,
            "wall_s": self.wall_s,
            "scene": self.scene,
            "provenance": self.provenance,
            "derived": self.derived,
            "summary": self.summary(),
            "state_changes": self.state_changes,
            "observers": self.observers,
            "transitions": self.transitions,
            "resolution_name": self.resolution_name,
            "accuracy": self.accuracy,
            "richardson": self.richardson,
            "ends": self.ends,
        }
        arrays = self.arrays()
        write_atomic(path, lambda fh: np.savez_compressed(fh, meta=np.array(json.dumps(meta)), **arrays))
        return path

    @classmethod
    def load(cls, path: str | Path, max_bytes: int = result_file.MAX_FILE_BYTES,
             max_inflated: int = result_file.MAX_INFLATED) -> Result:
        """Read a file written by :meth:`save`, every member checked first
        (:func:`.result_file.read`: a :class:`~.result_file.ResultFileError` names the file
        and the member or field for anything else, a file above ``max_bytes`` or inflating
        past ``max_inflated`` among them)."""
        meta, arrays = result_file.read(check_path(path, "path"), max_bytes=max_bytes, max_inflated=max_inflated)
        if "dx_minus" not in arrays:  # written before the back meniscus's speed was recorded
            arrays["dx_minus"] = result_view.differenced(arrays["t"], arrays["x_minus"])
        if "profile_h0" not in arrays:  # written before h0 was kept: the wall at t = 0, undeformed
            arrays["profile_h0"] = arrays["profile_h"][0] if len(arrays["profile_h"]) else np.empty(0)
        for name in ("min_gap_deflection", "resolution", "rate_error", "gap_error"):  # written before
            arrays.setdefault(name, np.full(arrays["t"].shape, np.nan))                # they were recorded
        for name, one in (("drop_x_minus", "x_minus"), ("drop_x_plus", "x_plus"), ("drop_dx_minus", "dx_minus"),
                          ("drop_dx_plus", "dx_plus"), ("drop_volume", "volume")):  # one drop, before trains
            arrays.setdefault(name, arrays[one][:, None])
        return cls(
            status=Status.read(meta["status"]), message=meta["message"], stats=meta["stats"],
            wall_s=meta["wall_s"], scene=meta["scene"], provenance=meta["provenance"],
            derived=meta["derived"], state_changes=meta.get("state_changes", []),
            observers=meta.get("observers", {}), transitions=meta.get("transitions", []),
            resolution_name=meta.get("resolution_name"), accuracy=meta.get("accuracy"),
            richardson=meta.get("richardson"), ends=tuple(meta["ends"]) if meta.get("ends") else None,
            **arrays,
        )

    # -- looking at the run (bendoframe.results.result_view, bendoframe.results.plots) --------------------

    def wall(self, t: float) -> result_view.Wall:
        """The strips (at +-h(x)) and the drop (x_- to x_+) at time t: :func:`.result_view.wall`."""
        return result_view.wall(self, TIME.check(t, "t"))

    def speeds(self) -> tuple[np.ndarray, np.ndarray]:
        """(dx_-/dt, dx_+/dt) at every accepted step: :func:`.result_view.speeds`."""
        return result_view.speeds(self)

    def to_dataframe(self) -> pd.DataFrame:
        """The paths, one row per accepted step (needs pandas): :func:`.result_view.to_dataframe`."""
        return result_view.to_dataframe(self)

    def plot(self, path: str | Path | None = None, snapshots: int = 4, walls: str = "auto") -> Figure:
        """The run in one figure (needs matplotlib): :func:`bendoframe.results.plots.run_figure.draw`
        (``walls``: ``"gap"``, ``"deflection"`` or ``"auto"``, :mod:`~bendoframe.results.plots.wall_view`)."""
        with needs("Result.plot", "plots"):
            from bendoframe.results.plots.run_figure import draw
        from bendoframe.results.plots.wall_view import VIEWS

        check_path(path, "path", optional=True)
        SNAPSHOTS.check(snapshots, "snapshots")
        check_choice(walls, "walls", VIEWS)

        return draw(self, path, snapshots=snapshots, walls=walls)


def _set_out(path: drop_paths.DropPath, end: int, X: float) -> float | None:
    """When a drop on ``path``, leaving by ``end``, set out from progress X: 0 if it started
    there, else its last upward crossing of X (at a merge's jump, the merge time)."""
    t = path.t
    s, v = (path.x_plus, path.dx_plus) if end == 1 else (1.0 - path.x_minus, -path.dx_minus)
    if abs(s[0] - X) <= _START_TOL:
        return 0.0
    below = np.nonzero((s[:-1] < X) & (s[1:] >= X))[0]
    if below.size == 0:
        return None
    k = int(below[-1])
    t0, t1 = t[k], t[k + 1]
    if t1 <= t0:  # the front jumped at a merge
        return float(t0)
    return float(bracketed_root(lambda x: result_view.hermite(x, t0, t1, s[k], s[k + 1], v[k], v[k + 1]) - X,
                                t0, t1, xtol=1e-15))
