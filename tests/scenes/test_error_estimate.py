"""``numerics.error_estimate``: a fixed resolution's run without its spatial estimate."""

from __future__ import annotations

import numpy as np
import pytest

import bendoframe as bf
from bendoframe.results.result import Result
from bendoframe.scenes.scene_io import SceneError


def scene(degree=12, **numerics):
    discretiser = {"name": "spectral-pressure", "degree": degree} if degree else {"name": "spectral-pressure"}
    return bf.validate({"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0},
                        "numerics": {"discretiser": discretiser, **numerics}, "run": {"profiles": 0}})


@pytest.mark.parametrize("method", ["Radau", "BDF"])
@pytest.mark.parametrize("batch", [1, 4])
def test_without_the_estimate_the_path_is_the_same_and_carries_none(method: str, batch: int) -> None:
    """At a fixed degree the estimate is only recorded: leaving it out must change no step and
    no number of the path (compared exactly), alone and in a batch, and leave the estimate's
    columns NaN and the summary without one."""
    kept, skipped = bf.run_scenes([scene(method=method), scene(method=method, error_estimate=False)] * (batch // 2 or 1),
                                  batch=batch)[:2]
    assert isinstance(kept, Result) and kept.status == skipped.status
    assert np.any(np.isfinite(kept.rate_error))
    assert np.all(np.isnan(skipped.rate_error)) and np.all(np.isnan(skipped.gap_error))
    for name in ("t", "x_minus", "x_plus", "dx_plus", "volume", "min_gap", "resolution"):
        assert np.array_equal(getattr(kept, name), getattr(skipped, name)), name
    assert kept.stats == skipped.stats
    assert skipped.summary()["t_07_error"] is None


def test_a_resolution_the_run_chooses_cannot_go_without_its_estimate() -> None:
    with pytest.raises(SceneError) as info:
        scene(degree=None, error_estimate=False)
    message = str(info.value)
    assert "numerics.error_estimate" in message and "fixed resolution" in message
