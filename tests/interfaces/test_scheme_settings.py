"""What a scheme declares: its resolution parameter, defaults and ladder, and the statuses."""

from __future__ import annotations

import pytest
from pydantic import Field, ValidationError

from bendoframe.host.manager import default_plugins
from bendoframe.interfaces import Discretiser, Ladder, PluginParams, SchemeSettings, Status


class _Params(PluginParams):
    points: int = Field(10, ge=3, le=50)


class _Scheme(Discretiser):
    name = "toy"
    Params = _Params
    settings = SchemeSettings(resolution="points", ladder=Ladder(resolutions=(5, 10, 20), rtols=(1e-8,), quick=(5, 10)))

    def build(self, model):  # pragma: no cover - never built here
        raise AssertionError


def test_a_scheme_declares_its_resolution_by_name_and_its_params_give_the_range():
    toy = _Scheme()
    assert toy.resolution == 10
    assert _Scheme.resolution_range() == (3, 50)
    assert toy.at(20).resolution == 20 and toy.resolution == 10  # a copy; the original unchanged
    with pytest.raises(ValidationError, match="points"):
        toy.at(51)


def test_every_installed_scheme_declares_a_consistent_setting():
    for name in default_plugins()["discretiser"].names():
        cls = default_plugins()["discretiser"].get(name)
        declared = cls.settings
        if declared.resolution is None:
            assert cls.resolution_range() is None and declared.ladder is None
            continue
        low, high = cls.resolution_range()
        assert declared.resolution in cls.Params.model_fields
        assert all(low <= n <= high for n in declared.ladder.resolutions), name
        if cls().resolution is None:  # left to the run: chosen by error control to the declared accuracy
            assert declared.accuracy is not None, name
        else:
            assert low <= cls().resolution <= high


def test_a_ladder_and_a_resolution_come_together():
    with pytest.raises(ValueError, match="ladder"):
        SchemeSettings(resolution="cells")
    with pytest.raises(ValueError, match="quick"):
        Ladder(resolutions=(4, 8), rtols=(1e-6,), quick=(16,))


def test_a_scheme_without_a_resolution_has_nothing_to_set():
    point_force = default_plugins()["discretiser"].create("point-force")
    assert point_force.resolution is None
    with pytest.raises(ValueError, match="no resolution"):
        point_force.at(4)


def test_statuses_name_the_end_reached_and_old_files_read():
    assert Status.REACHED_X1.end == 1 and Status.REACHED_X0.end == 0 and Status.WALLS_TOUCH.end is None
    assert Status.read("reached_end") is Status.REACHED_X1  # written before the statuses named ends
    assert Status.read("reached_clamp") is Status.REACHED_X0
    assert Status.read("pinned") is Status.PINNED
    with pytest.raises(ValueError):
        Status.read("reached_somewhere")
