"""From a scene to a result: assemble the model from plugins, discretise, integrate."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from .events import equilibrium_event
from .integrate import integrate
from .interfaces.conservative import ConservativeSystem
from .model import Model
from .plugin_manager import Plugins, default_plugins
from .profile_record import ProfileRecord
from .provenance import provenance
from .result import Result
from .scene import Scene
from .scene_io import SceneError, load_scene


def build_model(scene: Scene, plugins: Plugins | None = None) -> Model:
    """The :class:`Model` a scene describes, with each plugin created from its parameters."""
    plugins = plugins or default_plugins()
    ch, ph = scene.channel, scene.physics
    try:
        return Model(
            bendability=scene.bendability,
            volume=scene.volume,
            x_plus0=scene.drop.x_plus,
            support=plugins["support"].create(ch.support.name, ch.support.params),
            geometry=plugins["geometry"].create(ch.geometry.name, ch.geometry.params),
            wetting=plugins["wetting"].create(ph.wetting.name, ph.wetting.params),
            effects=tuple(plugins["effect"].create(e.name, e.params) for e in ph.effects),
        )
    except ValueError as exc:
        raise SceneError(str(exc)) from None


def run_scene(
    scene: Scene,
    plugins: Plugins | None = None,
    on_step: Callable[[float], None] | None = None,
    on_front: Callable[[float, float], None] | None = None,
) -> Result:
    """Run one scene; the result says how it ended and keeps everything computed.

    ``on_step(t)`` and ``on_front(t, x_plus)`` are called after every accepted step.
    """
    plugins = plugins or default_plugins()
    model = build_model(scene, plugins)
    num, ctl = scene.numerics, scene.run
    discretiser = plugins["discretiser"].create(num.discretiser.name, num.discretiser.params)
    try:
        system = discretiser.build(model, num.cells)
    except ValueError as exc:  # a discretiser refusing this model is a scene error
        raise SceneError(f"numerics.discretiser: {exc}") from None
    if isinstance(system, ConservativeSystem) and num.method != "BDF":
        raise SceneError(f"numerics.method: {num.discretiser.name} is advanced by BDF only, not {num.method!r}")
    profile_x = np.linspace(0.0, 1.0, ctl.profile_points) if ctl.profiles else np.empty(0)
    profiles = ProfileRecord(system, ctl.profiles, profile_x, ctl.t_end)
    traj = integrate(
        system, t_end=ctl.t_end, method=num.method, rtol=num.rtol, atol=num.atol,
        max_steps=num.max_steps,
        max_volume_drift=num.max_volume_drift,
        touch_gap=ctl.touch_gap, profiles=profiles, on_step=on_step, on_front=on_front,
        # A strip without a free end holds the drop: it settles rather than leaving (issue 3).
        extra_events=() if model.support.free_end else [equilibrium_event(system, ctl.equilibrium_speed)],
    )
    return Result(
        status=traj.status,
        message=traj.message,
        t=np.array(traj.t),
        x_minus=np.array(traj.x_minus),
        x_plus=np.array(traj.x_plus),
        dx_plus=np.array(traj.dx_plus),
        volume=np.array(traj.volume),
        min_gap=np.array(traj.min_gap),
        min_gap_x=np.array(traj.min_gap_x),
        profile_t=np.array(profiles.t),
        profile_x=profile_x,
        profile_h=np.array(profiles.h).reshape(len(profiles.t), profile_x.size),
        stats=traj.stats,
        wall_s=traj.wall_s,
        scene=scene.model_dump(mode="json"),
        provenance=provenance(plugins),
        derived={"relative_volume": scene.volume, **scene.laboratory.derived()} if scene.laboratory else {},
        state_changes=traj.state_changes,
    )


def run_file(path: str | Path, overrides: list[str] = (), plugins: Plugins | None = None) -> Result:
    """Load, validate and run a scene file."""
    return run_scene(load_scene(path, overrides, plugins), plugins)
