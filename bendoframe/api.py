"""The notebook API: ``bendoframe.run(...)`` gives a Result, ``bendoframe.sweep(...)`` a table.

Overrides are written either as keywords with ``__`` between the levels
(``drop__volume=0.1``, ``numerics__discretiser="spectral-pressure"``) or as a mapping of
dotted keys (``{"drop.volume": 0.1}``); both may be given, the keywords last. Values are
Python objects (not TOML text as on the command line), and the scene is validated
exactly as a file is.

Every argument is checked before anything runs, with the command line's limits
(:mod:`bendoframe.results.arguments`): one of the wrong kind (a string where a mapping of
overrides belongs, a key that is not a string) raises :class:`TypeError`, one out of its
range (``jobs=0``) :class:`ValueError`, each naming the argument; a scene that does not
validate raises :class:`SceneError` naming the field.
"""

from __future__ import annotations

import copy
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from bendoframe.extras import needs
from bendoframe.host.manager import Plugins, default_plugins
from bendoframe.results.arguments import (
    BATCH,
    JOBS,
    PROGRESS,
    check_choice,
    check_mapping,
    check_overrides,
    check_path,
)
from bendoframe.results.atomic_file import check_output_files
from bendoframe.results.result import Result
from bendoframe.scenes import runner, scene_io
from bendoframe.scenes.dotted import set_dotted
from bendoframe.scenes.runner import run_scene
from bendoframe.scenes.scene import Scene
from bendoframe.scenes.scene_io import SceneError, read_mapping
from bendoframe.solver.settings import DEFAULT_BATCH

if TYPE_CHECKING:
    import pandas as pd

SceneLike = Scene | str | Path | Mapping[str, Any]
#: How a sweep's axes combine (:class:`~bendoframe.studies.sweep.SweepSpec`'s ``combine``).
COMBINE = ("product", "zip")


def _plugins(plugins: Plugins | None) -> Plugins:
    """``plugins``, or the installed ones for ``None``; TypeError for anything else."""
    if plugins is None:
        return default_plugins()
    if not isinstance(plugins, Plugins):
        raise TypeError(f"plugins must be a plugin set (bendoframe.host.manager.load_plugins()) or None, "
                        f"not {type(plugins).__name__}")
    return plugins


def validate(data: dict[str, Any], plugins: Plugins | None = None) -> Scene:
    """A :class:`Scene` from a mapping, validated against ``plugins`` (default: the
    installed ones), or :class:`SceneError` naming the fields."""
    check_mapping(data, "data", optional=False, example="{'drop': {'volume': 0.3, 'x_plus': 0.7}, ...}")
    return scene_io.validate(data, _plugins(plugins))


def load_scene(path: str | Path, overrides: list[str] = (), plugins: Plugins | None = None) -> Scene:
    """Read a scene file (or ``example:NAME``), apply ``--set``-style ``overrides`` and
    validate it against ``plugins`` (default: the installed ones)."""
    check_path(path, "path")
    return scene_io.load_scene(path, check_overrides(overrides), _plugins(plugins))


def run_file(path: str | Path, overrides: list[str] = (), plugins: Plugins | None = None) -> Result:
    """Load, validate and run a scene file (``plugins`` default: the installed ones)."""
    check_path(path, "path")
    return runner.run_file(path, check_overrides(overrides), _plugins(plugins))


def scene_mapping(scene: SceneLike) -> dict[str, Any]:
    """A fresh scene mapping from a :class:`Scene`, a scene file's path or a mapping."""
    if isinstance(scene, Scene):
        return scene.model_dump(mode="json", exclude_none=True)
    if isinstance(scene, (str, Path)):
        return read_mapping(scene)
    if isinstance(scene, Mapping):
        return copy.deepcopy(dict(scene))
    raise TypeError(f"scene must be a Scene, a path or a mapping, not {type(scene).__name__}")


def with_overrides(data: dict[str, Any], overrides: Mapping[str, Any] | None, keywords: Mapping[str, Any]) -> dict[str, Any]:
    """``data`` with dotted-key ``overrides`` and then ``a__b=value`` ``keywords`` set."""
    items = [*check_mapping(overrides, "overrides").items(), *((k.replace("__", "."), v) for k, v in keywords.items())]
    for key, value in items:
        try:
            set_dotted(data, key, value)
        except SceneError as exc:
            raise SceneError(f"override {exc}") from None
    return data


def run(
    scene: SceneLike,
    overrides: Mapping[str, Any] | None = None,
    *,
    plugins: Plugins | None = None,
    **keywords: Any,
) -> Result:
    """Run a scene and return its :class:`~bendoframe.results.result.Result`.

    Parameters
    ----------
    scene
        A :class:`Scene`, the path of a scene file (.toml, .json, .yaml) or a mapping.
    overrides
        Dotted keys to set first, e.g. ``{"drop.volume": 0.1}``.
    plugins
        The plugin set (default: the installed plugins).
    **keywords
        Further overrides with ``__`` for the dots, e.g. ``drop__volume=0.1``.

    Raises
    ------
    SceneError
        If the scene, with its overrides, does not validate; the message names the fields.

    Examples
    --------
    >>> result = run("example:reference", numerics__discretiser__degree=24)  # doctest: +SKIP
    >>> result.t_X(0.7), result.wall(1.0).h.min()                     # doctest: +SKIP
    """
    data = with_overrides(scene_mapping(scene), overrides, keywords)
    return run_scene(validate(data, plugins))


def _sweep_arguments(axes: Any, combine: Any, t_X: Any, output: Any, jobs: Any, progress: Any) -> None:
    """:func:`sweep`'s arguments checked, before any case runs."""
    check_mapping(axes, "axes", optional=False, example="{'physics.bendability': [1.0, 5.0]}")
    for key, values in axes.items():
        if isinstance(values, (str, bytes)) or not isinstance(values, Sequence):
            raise TypeError(f"axes[{key!r}] must be a list of values, not {type(values).__name__}")
    check_choice(combine, "combine", COMBINE)
    if isinstance(t_X, (str, bytes)) or not isinstance(t_X, Sequence):
        raise TypeError(f"t_X must be a list of numbers in 0 < X < 1, e.g. [0.7], not {type(t_X).__name__}")
    for X in t_X:
        PROGRESS.check(X, "t_X")
    check_path(output, "output", optional=True)
    JOBS.check(jobs, "jobs")
    if not isinstance(progress, bool):
        raise TypeError(f"progress must be True or False, not {type(progress).__name__}")


def sweep(
    base: SceneLike,
    axes: Mapping[str, list[Any]],
    *,
    combine: str = "product",
    t_X: list[float] = (0.7,),
    output: str | Path | None = None,
    jobs: int = 1,
    progress: bool = False,
    batch: int = DEFAULT_BATCH,
    **keywords: Any,
) -> pd.DataFrame:
    """Run ``base`` over ``axes`` (dotted field -> values) and return the table of records.

    One row per case, with the columns of :mod:`bendoframe.studies.sweep.record` (``nu``,
    ``V_hat``, ``status``, ``t_0.7``, ...). ``output`` keeps the record store (a rerun
    resumes); without it the records live in a temporary directory for the call.
    ``jobs > 1`` runs cases in worker processes (from a script, under
    ``if __name__ == "__main__":``). Each worker runs ``batch`` cases at a time together
    (:func:`~bendoframe.scenes.runner.run_scenes`; 1: one at a time). Further keywords
    override the base scene as in :func:`run`. Needs the ``sweep`` extra.
    """
    _sweep_arguments(axes, combine, t_X, output, jobs, progress)
    BATCH.check(batch, "batch")
    with needs("bendoframe.sweep", "sweep"):
        from bendoframe.studies.sweep import SweepSpec, load_results, run_sweep

    data = with_overrides(scene_mapping(base), None, keywords)
    if output is not None:
        check_output_files(output, ["results.parquet"], "output")
    with tempfile.TemporaryDirectory(prefix="bendoframe-sweep-") as scratch:
        spec = SweepSpec(base=data, axes=dict(axes), combine=combine, t_X=list(t_X),
                         output=Path(output) if output is not None else Path(scratch))
        run_sweep(spec, jobs=jobs, progress=progress, batch=batch)
        return load_results(spec.output)
