"""What the figure scripts share: numerical settings, running a grid as a sweep, output.

Each figure runs its cases through :func:`bendoframe.studies.sweep.run_sweep`, so a figure is
parallel (local processes or a Dask cluster), resumable, and leaves the full record of
every case - including the ones that touched or failed - next to its PNG.

Plots use **matplotlib**'s object-oriented ``Figure`` (the Agg canvas): no pyplot state,
no display needed, and the caller's backend is left alone.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Any

from bendoframe.extras import needs
from bendoframe.host.manager import Plugins, load_plugins
from bendoframe.interfaces.discretiser import Discretiser
from bendoframe.scenes.numerics import Numerics
from bendoframe.solver.settings import DEFAULT_BATCH
from bendoframe.studies.sweep import SweepSpec, load_results, run_sweep
from bendoframe.studies.sweep.store import atomic_write_bytes

with needs("bendoframe.studies.figures", "figures"):
    import pandas as pd
    from matplotlib.figure import Figure


@dataclass(frozen=True)
class Settings:
    """How finely a figure is computed and where its cases run.

    ``quick`` selects a few cases at a coarse setting (for tests and a first look); the
    full grids follow the paper. Without ``resolution`` and ``rtol`` the cases run the
    default scheme at its defaults (``spectral-pressure``, six digits of the reference
    t_0.7); ``quick`` runs it at degree 8, rtol 1e-6 (four digits). ``discretiser`` names
    another scheme (``finite-volume`` at ``resolution = 100`` cells is the paper's).
    ``resolution`` is the scheme's own resolution parameter (the degree of
    spectral-pressure, the cells of finite-volume), set as ``numerics.discretiser.<name>``.
    ``plugin_modules`` are loaded besides the installed plugins in every worker
    (``bendoframe -p``).
    """

    quick: bool = False
    resolution: int | None = None
    rtol: float | None = None
    discretiser: str | None = None
    jobs: int | None = None
    #: Cases a worker runs together (:func:`~bendoframe.scenes.runner.run_scenes`); 1: one at a time.
    batch: int = DEFAULT_BATCH
    scheduler: str | None = None
    progress: bool = True
    max_wall_s: float | None = 900.0
    work_dir: str | Path | None = None
    plugin_modules: tuple[str, ...] = ()

    def sweep_dir(self, out_dir: Path, name: str) -> Path:
        """Where the sweep behind a figure keeps its records (default ``OUT/sweeps/NAME``)."""
        return Path(self.work_dir or out_dir / "sweeps") / name

    @property
    def resolution_asked(self) -> int | None:
        """The resolution asked for (``None``: the scheme's default)."""
        return self.resolution or (8 if self.quick else None)

    @property
    def tolerance(self) -> float | None:
        """The rtol asked for (``None``: the scheme's default)."""
        return self.rtol or (1e-6 if self.quick else None)

    def scheme(self) -> type[Discretiser]:
        """The discretiser the cases run on: ``discretiser``, or the scenes' default."""
        name = self.discretiser or Numerics.model_fields["discretiser"].default
        return _plugins(self.plugin_modules)["discretiser"].get(name)

    def numerics(self) -> dict[str, Any]:
        """The scene's ``[numerics]``: only what was asked for, the rest the scheme's defaults.

        A ``quick`` figure on a scheme without a resolution (point-force) runs it as it is;
        a ``resolution`` given for one is refused (``ValueError``).
        """
        scheme = self.scheme()
        table: dict[str, Any] = {} if self.discretiser is None else {"name": self.discretiser}
        name = scheme.settings.resolution
        if name is None and self.resolution is not None:
            raise ValueError(f"discretiser {scheme.name!r} has no resolution to set")
        if name is not None and self.resolution_asked is not None:
            table[name] = self.resolution_asked
        out: dict[str, Any] = {"discretiser": table} if table else {}
        if self.tolerance is not None:
            out["rtol"], out["atol"] = self.tolerance, self.tolerance * 1e-3
        return out

    def describe(self) -> dict[str, Any]:
        """The settings as a figure's JSON note records them."""
        return {
            "quick": self.quick,
            "discretiser": self.discretiser or "default",
            "resolution": self.resolution_asked or "default",
            "resolution_name": self.scheme().settings.resolution,
            "rtol": self.tolerance or "default",
            "max_wall_s": self.max_wall_s,
        }


@cache
def _plugins(modules: tuple[str, ...]) -> Plugins:
    """The registries a figure's scheme is looked up in, once per set of ``-p`` modules."""
    return load_plugins(modules)


#: The statuses of a case that gave the figure nothing (a failed run, an internal error).
NOTHING = ("failed", "error", "lost")


class EveryCaseFailed(RuntimeError):
    """Every case of a figure failed: there is nothing to draw, and nothing is written."""


def failed_cases(table: pd.DataFrame) -> int:
    """How many cases of ``table`` gave the figure nothing (:data:`NOTHING`)."""
    return int(table["status"].isin(NOTHING).sum()) if "status" in table else 0


@dataclass
class FigureData:
    """A made figure: the table behind it and the files written."""

    name: str
    table: pd.DataFrame
    png: Path
    data: Path
    meta: Path
    wall_s: float
    extra: dict[str, pd.DataFrame] = field(default_factory=dict)


def base_scene(settings: Settings, x_plus: float) -> dict[str, Any]:
    """The clamped-free, parallel, equal-angle scene of the paper at the figure's resolution."""
    return {
        "drop": {"x_plus": x_plus, "volume": 0.3},
        "physics": {"bendability": 1.0},
        "numerics": settings.numerics(),
        "run": {"t_end": 1e4},
    }


def run_grid(
    directory: Path,
    settings: Settings,
    axes: dict[str, list[Any]],
    *,
    x_plus: float = 0.7,
    combine: str = "product",
    t_X: tuple[float, ...] = (0.7,),
) -> pd.DataFrame:
    """Run the cases of ``axes`` on the paper's scene as a sweep recorded in ``directory``."""
    spec = SweepSpec(
        base=base_scene(settings, x_plus),
        axes=axes,
        combine=combine,
        t_X=list(t_X),
        max_wall_s=settings.max_wall_s,
        output=directory,
    )
    run_sweep(spec, jobs=settings.jobs, scheduler=settings.scheduler, progress=settings.progress,
              plugin_modules=settings.plugin_modules, batch=settings.batch)
    return load_results(directory)


def write_csv(table: pd.DataFrame, path: Path) -> Path:
    """Write a table as CSV atomically."""
    atomic_write_bytes(path, table.to_csv(index=False).encode())
    return path


def finish(
    name: str,
    out_dir: Path,
    fig: Figure,
    table: pd.DataFrame,
    settings: Settings,
    start: float,
    notes: dict[str, Any],
    extra: dict[str, pd.DataFrame] | None = None,
) -> FigureData:
    """Write ``NAME.png``, ``NAME.csv`` (and ``NAME-<key>.csv`` for ``extra``) and ``NAME.json``;
    nothing, :class:`EveryCaseFailed`, when every case failed."""
    if len(table) and failed_cases(table) == len(table):
        first = table["message"].iloc[0] if "message" in table else ""
        raise EveryCaseFailed(f"{name}: every one of the {len(table)} cases failed"
                              + (f" (the first: {first})" if first else "") + "; nothing was written")
    if settings.quick and fig.axes:  # a quick figure says so on its face, not only in its JSON
        ax = fig.axes[0]
        ax.set_title(f"{ax.get_title()}\nquick: a few cases on a coarse mesh", fontsize=10)
    out_dir.mkdir(parents=True, exist_ok=True)
    png = out_dir / f"{name}.png"
    tmp = out_dir / f".{name}.tmp.png"
    fig.savefig(tmp, dpi=150)
    tmp.replace(png)
    data = write_csv(table, out_dir / f"{name}.csv")
    for key, frame in (extra or {}).items():
        write_csv(frame, out_dir / f"{name}-{key}.csv")
    wall = time.perf_counter() - start
    statuses = table["status"].value_counts().to_dict() if "status" in table else {}
    meta = out_dir / f"{name}.json"
    doc = {
        "figure": name,
        "settings": settings.describe(),
        "wall_s": round(wall, 3),  # this invocation: small when it resumed finished sweeps
        "cases": len(table),
        "statuses": statuses,
        **notes,
    }
    atomic_write_bytes(meta, json.dumps(doc, indent=1, default=str).encode())
    return FigureData(name, table, png, data, meta, wall, dict(extra or {}))
