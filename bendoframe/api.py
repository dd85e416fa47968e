"""The notebook API: ``bendoframe.run(...)`` gives a Result, ``bendoframe.sweep(...)`` a table.

Overrides are written either as keywords with ``__`` between the levels
(``drop__volume=0.1``, ``numerics__discretiser="spectral-pressure"``) or as a mapping of
dotted keys (``{"drop.volume": 0.1}``); both may be given, the keywords last. Values are
Python objects (not TOML text as on the command line), and the scene is validated
exactly as a file is.
"""

from __future__ import annotations

import copy
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from bendoframe.extras import needs
from bendoframe.host.manager import Plugins, default_plugins
from bendoframe.results.result import Result
from bendoframe.scenes import runner, scene_io
from bendoframe.scenes.dotted import set_dotted
from bendoframe.scenes.runner import run_scene
from bendoframe.scenes.scene import Scene
from bendoframe.scenes.scene_io import SceneError, read_mapping

if TYPE_CHECKING:
    import pandas as pd

SceneLike = Scene | str | Path | Mapping[str, Any]


def validate(data: dict[str, Any], plugins: Plugins | None = None) -> Scene:
    """A :class:`Scene` from a mapping, validated against ``plugins`` (default: the
    installed ones), or :class:`SceneError` naming the fields."""
    return scene_io.validate(data, default_plugins() if plugins is None else plugins)


def load_scene(path: str | Path, overrides: list[str] = (), plugins: Plugins | None = None) -> Scene:
    """Read a scene file (or ``example:NAME``), apply ``--set``-style ``overrides`` and
    validate it against ``plugins`` (default: the installed ones)."""
    return scene_io.load_scene(path, list(overrides), default_plugins() if plugins is None else plugins)


def run_file(path: str | Path, overrides: list[str] = (), plugins: Plugins | None = None) -> Result:
    """Load, validate and run a scene file (``plugins`` default: the installed ones)."""
    return runner.run_file(path, list(overrides), default_plugins() if plugins is None else plugins)


def scene_mapping(scene: SceneLike) -> dict[str, Any]:
    """A fresh scene mapping from a :class:`Scene`, a scene file's path or a mapping."""
    if isinstance(scene, Scene):
        return scene.model_dump(mode="json", exclude_none=True)
    if isinstance(scene, (str, Path)):
        return read_mapping(scene)
    if isinstance(scene, Mapping):
        return copy.deepcopy(dict(scene))
    raise SceneError(f"a scene is a Scene, a path or a mapping, not {type(scene).__name__}")


def with_overrides(data: dict[str, Any], overrides: Mapping[str, Any] | None, keywords: Mapping[str, Any]) -> dict[str, Any]:
    """``data`` with dotted-key ``overrides`` and then ``a__b=value`` ``keywords`` set."""
    items = [*(overrides or {}).items(), *((k.replace("__", "."), v) for k, v in keywords.items())]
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


def sweep(
    base: SceneLike,
    axes: Mapping[str, list[Any]],
    *,
    combine: str = "product",
    t_X: list[float] = (0.7,),
    output: str | Path | None = None,
    jobs: int = 1,
    progress: bool = False,
    **keywords: Any,
) -> pd.DataFrame:
    """Run ``base`` over ``axes`` (dotted field -> values) and return the table of records.

    One row per case, with the columns of :mod:`bendoframe.studies.sweep.record` (``nu``,
    ``V_hat``, ``status``, ``t_0.7``, ...). ``output`` keeps the record store (a rerun
    resumes); without it the records live in a temporary directory for the call.
    ``jobs > 1`` runs cases in worker processes (from a script, under
    ``if __name__ == "__main__":``). Further keywords override the base scene as in
    :func:`run`. Needs the ``sweep`` extra.
    """
    with needs("bendoframe.sweep", "sweep"):
        from bendoframe.studies.sweep import SweepSpec, load_results, run_sweep

    data = with_overrides(scene_mapping(base), None, keywords)
    with tempfile.TemporaryDirectory(prefix="bendoframe-sweep-") as scratch:
        spec = SweepSpec(base=data, axes=dict(axes), combine=combine, t_X=list(t_X),
                         output=Path(output) if output is not None else Path(scratch))
        run_sweep(spec, jobs=jobs, progress=progress)
        return load_results(spec.output)
