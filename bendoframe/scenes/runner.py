"""From a scene to a result: assemble the model from plugins, discretise, integrate.

The plugins are those the scene was validated against, created from the parameters
validated then (:meth:`~bendoframe.scenes.plugin_spec.PluginSpec.create`); the result records
that plugin set's versions. Many scenes run in batches (:func:`run_scenes`), each batch
handed at once to :func:`~bendoframe.solver.batch_integrate.integrate_batch`.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from bendoframe.host.manager import Plugins
from bendoframe.host.provenance import provenance
from bendoframe.interfaces import Observer, PluginConfigError, System
from bendoframe.interfaces.model import Model
from bendoframe.interfaces.resolution import Resolvable
from bendoframe.interfaces.status import Status
from bendoframe.results import error_estimate
from bendoframe.results.arguments import BATCH
from bendoframe.results.result import Result
from bendoframe.scenes.scene import Scene
from bendoframe.scenes.scene_io import SceneError, load_scene, validate
from bendoframe.solver.batch_integrate import integrate_batch
from bendoframe.solver.integrate import integrate
from bendoframe.solver.record import Trajectory
from bendoframe.solver.resolution_control import ResolutionControl, gap_accuracy
from bendoframe.solver.settings import DEFAULT_BATCH, RunSettings
from bendoframe.solver.steppers import methods_for


def _is_scene(scene: object) -> None:
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a validated Scene (bendoframe.validate or load_scene), "
                        f"not {type(scene).__name__}")


def build_model(scene: Scene) -> Model:
    """The :class:`Model` a scene describes, with each plugin created from its parameters.

    Two drops or more are a train (``Model(train=...)``); one drop, given as ``[drop]`` or as
    one ``[[drops]]`` table, is the single-drop model. A plugin refusing the scene raises
    :class:`~bendoframe.interfaces.PluginConfigError`, reported as a scene error; any other
    exception is a bug and propagates as one.
    """
    _is_scene(scene)
    ch, ph = scene.channel, scene.physics
    drops = scene.drops
    placed = {"train": drops} if len(drops) > 1 else {"volume": drops[0].volume, "x_plus0": drops[0].x_plus0}
    try:
        return Model(
            bendability=scene.bendability,
            **placed,
            support=ch.support.create(),
            geometry=ch.geometry.create(),
            wetting=ph.wetting.create(),
            effects=tuple(e.create() for e in ph.effects),
        )
    except PluginConfigError as exc:
        raise SceneError(str(exc)) from None


def build_system(scene: Scene, model: Model) -> System:
    """The discretiser's system for ``model``, after the checks that refuse a scene the scheme
    cannot run: physics it does not carry, settings it cannot meet in double precision, an
    integrator its form does not take."""
    num = scene.numerics
    discretiser = num.discretiser.create()
    refusal = discretiser.capabilities.refusal(model, discretiser.name)
    if refusal is not None:
        raise SceneError(f"numerics.discretiser: {refusal}")
    refusal = discretiser.check_settings(model, num.rtol, num.atol)
    if refusal is not None:  # a setting the scheme cannot meet in double precision
        raise SceneError(refusal)
    try:
        system = discretiser.build(model)
    except PluginConfigError as exc:  # a discretiser refusing this model is a scene error
        raise SceneError(f"numerics.discretiser: {exc}") from None
    if num.method not in methods_for(system.form):
        raise SceneError(f"numerics.method: {num.discretiser.name} is advanced by "
                         f"{', '.join(methods_for(system.form))}, not {num.method!r}")
    return system


def run_settings(scene: Scene) -> RunSettings:
    """The solver's settings a scene asks for."""
    num, ctl = scene.numerics, scene.run
    return RunSettings(
        t_end=ctl.t_end, method=num.method, rtol=num.rtol, atol=num.atol, touch_gap=ctl.touch_gap,
        rest_speed=ctl.equilibrium_speed, max_steps=num.max_steps, max_wall_s=ctl.max_wall_s,
        max_volume_drift=num.max_volume_drift, profiles=ctl.profiles, follow_gap=chosen_accuracy(scene) is not None,
        profile_x=np.linspace(0.0, 1.0, ctl.profile_points) if ctl.profiles else np.empty(0),
    )


def resolution_control(scene: Scene, system: System) -> ResolutionControl | None:
    """The error control a scene's resolution asks for: adapting it to ``numerics.accuracy``
    when the run chooses it, measuring the estimate at a fixed one; ``None`` for a scheme that
    makes no estimate of its own, or at a fixed resolution whose scene asks for none
    (``numerics.error_estimate``)."""
    if not isinstance(system, Resolvable):
        return None
    target = chosen_accuracy(scene)
    if target is None and not scene.numerics.error_estimate:
        return None
    if target is None:  # a fixed resolution: its error is measured against the scheme's default
        target = scene.numerics.discretiser.plugin_class.settings.accuracy
    return ResolutionControl(target, gap_accuracy(target), adapt=chosen_accuracy(scene) is not None)


def chosen_accuracy(scene: Scene) -> float | None:
    """The accuracy a run that chooses its resolution asks for (``numerics.accuracy``, else the
    scheme's default); ``None`` when the scene fixes the resolution."""
    spec = scene.numerics.discretiser
    declared = spec.plugin_class.settings
    if declared.accuracy is None or spec.create().resolution is not None:
        return None
    return scene.numerics.accuracy if scene.numerics.accuracy is not None else declared.accuracy


def _checked_watchers(watchers: object, name: str = "watchers") -> Sequence[Observer]:
    if isinstance(watchers, (str, bytes)) or not isinstance(watchers, Sequence) or \
            not all(isinstance(w, Observer) for w in watchers):
        raise TypeError(f"{name} must be a list of Observer instances, not {type(watchers).__name__}")
    return watchers


def run_scene(scene: Scene, *, watchers: Sequence[Observer] = ()) -> Result:
    """Run one scene; the result says how it ended and keeps everything computed.

    ``watchers`` see every accepted step after the scene's own observers (progress bars,
    watchdogs); they report nothing into the result. With ``numerics.richardson`` the scene
    runs again at half its resolution, and the result carries the Richardson estimate.
    """
    _is_scene(scene)
    setup = _Setup(scene, _checked_watchers(watchers))
    return _with_richardson(setup, integrate(*setup.arguments))


def run_scenes(scenes: Sequence[Scene], *, batch: int = DEFAULT_BATCH,
               watchers: Sequence[Sequence[Observer]] | None = None) -> list[Result]:
    """Run many scenes, ``batch`` at a time; each result what :func:`run_scene` gives its
    scene (to the integrator's tolerance), in the scenes' order.

    The runs of a batch go at once to :func:`~bendoframe.solver.batch_integrate.integrate_batch`;
    ``batch = 1`` runs each alone, and so does a scene with ``numerics.richardson`` (its
    second run needs the first). ``watchers[k]`` watch scene k's run (as :func:`run_scene`'s).
    Every scene's model and system are built before any runs: a scene its plugins or its
    scheme refuse raises :class:`SceneError` naming its index, and nothing has run. A run
    interrupted (Ctrl-C) stops them all: :class:`KeyboardInterrupt` once its batch has
    returned, the other results not kept.
    """
    if isinstance(scenes, (str, bytes)) or not isinstance(scenes, Sequence):
        raise TypeError(f"scenes must be a list of validated Scenes, not {type(scenes).__name__}")
    for scene in scenes:
        _is_scene(scene)
    BATCH.check(batch, "batch")
    if watchers is None:
        watchers = [()] * len(scenes)
    elif isinstance(watchers, (str, bytes)) or not isinstance(watchers, Sequence):
        raise TypeError(f"watchers must be a list of one list of Observers per scene, not {type(watchers).__name__}")
    elif len(watchers) != len(scenes):
        raise ValueError(f"watchers must hold one list of Observers per scene ({len(scenes)}), not {len(watchers)}")
    setups = []
    for k, (scene, watching) in enumerate(zip(scenes, watchers)):
        try:
            setups.append(_Setup(scene, _checked_watchers(watching, f"watchers[{k}]")))
        except SceneError as exc:
            raise SceneError(f"scenes[{k}]: {exc}") from None
    results: list[Result | None] = [None] * len(scenes)
    for group in _groups(scenes, batch):
        trajectories = integrate_batch([setups[k].arguments for k in group])
        for k, traj in zip(group, trajectories):
            results[k] = _with_richardson(setups[k], traj)
        if any(results[k].status == Status.INTERRUPTED for k in group):
            raise KeyboardInterrupt  # each run kept its path; the others are not run
    return results


def _groups(scenes: Sequence[Scene], batch: int) -> list[list[int]]:
    """The scenes' indices in the batches they run in: a Richardson scene alone, the others
    ``batch`` at a time in their order."""
    groups: list[list[int]] = []
    open_group: list[int] = []
    for k, scene in enumerate(scenes):
        if scene.numerics.richardson or batch == 1:
            groups.append([k])
            continue
        if not open_group:
            groups.append(open_group)
        open_group.append(k)
        if len(open_group) == batch:
            open_group = []
    return groups


def _with_richardson(setup: _Setup, traj: Trajectory) -> Result:
    """The scene's result from its trajectory, with the Richardson estimate if it asks for one."""
    result = setup.result(traj)
    if setup.scene.numerics.richardson and result.status not in (Status.FAILED, Status.INTERRUPTED):
        result.richardson = _richardson(setup.scene, result)
    return result


def _richardson(scene: Scene, fine: Result) -> dict:
    """The Richardson estimate of ``fine``'s errors from the scene at half its resolution."""
    spec = scene.numerics.discretiser
    scheme = spec.plugin_class
    name, n = scheme.settings.resolution, spec.create().resolution
    coarse_n = max(scheme.resolution_range()[0], n // 2)
    data = scene.model_dump(mode="json", exclude_none=True)
    data["numerics"]["discretiser"][name] = coarse_n
    data["numerics"]["richardson"] = False
    data["run"]["profiles"] = 0
    coarse = _Setup(validate(data, scene.plugins), ())
    return error_estimate.richardson(fine, coarse.result(integrate(*coarse.arguments)), (n, coarse_n),
                                     scheme.settings.ladder.order)


class _Setup:
    """A scene's model, system, settings and observers (the arguments of :func:`integrate`),
    and its result from the trajectory they give."""

    def __init__(self, scene: Scene, watchers: Sequence[Observer]) -> None:
        self.scene, self.model = scene, build_model(scene)
        system = build_system(scene, self.model)
        self.named = {spec.name: spec.create() for spec in scene.run.observers}
        self.arguments = (system, run_settings(scene), [*self.named.values(), *watchers],
                          resolution_control(scene, system))

    def result(self, traj: Trajectory) -> Result:
        scene = self.scene
        return Result(
            **{name: getattr(traj, name) for name in Trajectory.names()},
            status=traj.status, message=traj.message, stats=traj.stats, wall_s=traj.wall_s,
            state_changes=traj.state_changes, y_final=traj.y_final, transitions=traj.transitions,
            resolution_name=scene.numerics.discretiser.plugin_class.settings.resolution,
            accuracy=chosen_accuracy(scene), ends=self.model.conditions.ends,
            observers={name: observer.value() for name, observer in self.named.items()},
            scene=scene.model_dump(mode="json"),
            provenance=provenance(scene.plugins),
            derived={"relative_volume": scene.volume, **scene.laboratory.derived()} if scene.laboratory else {},
        )


def run_file(path: str | Path, overrides: list[str], plugins: Plugins) -> Result:
    """Load, validate (against ``plugins``) and run a scene file."""
    return run_scene(load_scene(path, overrides, plugins))
