"""What a scene may ask for beyond each field's own range: a drop its scheme resolves, and
wall profiles a run can hold.

Both are checked when the scene is validated, before anything is built or run: a drop
shorter than its discretiser resolves at the scene's tolerances
(:meth:`~bendoframe.interfaces.Discretiser.smallest_volume`) would end with a status its
state does not bear out, and kept profiles too many to hold would fail only after the run
(docs/scenes.md, "Limits a scene is held to").
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from bendoframe.scenes.scene import Scene

#: The largest h(x, t) a run keeps: (run.profiles + 1) x run.profile_points float64 values. The
#: array is held by the run, written into the result file and read back whole by ``plot`` and
#: ``animate``, so two or three copies are in memory at once; 1 GiB (10 000 profiles of 13 000
#: points) keeps that within a laptop's memory. The default (32 x 201) is 52 KB.
MAX_PROFILE_BYTES = 1 << 30


def profile_refusal(profiles: int, points: int) -> str | None:
    """Why ``run.profiles`` x ``run.profile_points`` cannot be held, or ``None``."""
    size = (profiles + 1) * points * 8 if profiles else 0
    if size <= MAX_PROFILE_BYTES:
        return None
    return (f"run.profiles x run.profile_points = {profiles} x {points} keeps {size / 2**30:.3g} GiB of wall "
            f"profiles, above the {MAX_PROFILE_BYTES / 2**30:g} GiB a result holds; keep fewer profiles or points")


def volume_refusal(scene: Scene) -> str | None:
    """Why a drop of ``scene`` is shorter than its discretiser resolves, or ``None``."""
    spec = scene.numerics.discretiser
    scheme = spec.create()
    single = scene.train is None
    for i, drop in enumerate(scene.drops):
        smallest, why = scheme.smallest_volume(drop.x_plus0, scene.numerics.rtol, scene.numerics.atol)
        if drop.volume < smallest:
            field = "drop.volume" if single else f"drops.{i}.volume"
            if scene.laboratory is not None:
                field += " (V_hat, from [laboratory])"
            return (f"{field} = {drop.volume:.3g} is below {smallest:.3g}, the smallest drop {spec.name} "
                    f"resolves at numerics.rtol = {scene.numerics.rtol:g}, numerics.atol = {scene.numerics.atol:g}: "
                    f"{why}")
    return None
