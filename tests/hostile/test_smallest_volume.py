"""Scenes a run cannot answer are refused when they are validated: a drop shorter than its
scheme resolves, and wall profiles too many to hold. One line, naming the field and the limit."""

from __future__ import annotations

from pathlib import Path

import pytest
from cli_process import fork_cli

import bendoframe as bf
import bendoframe.cli  # imported before the children fork, so each starts warm
from bendoframe.host.manager import default_plugins
from bendoframe.interfaces.discretiser import POSITION_MARGIN
from bendoframe.scenes.scene_limits import MAX_PROFILE_BYTES

default_plugins()  # the plugin scan, once here rather than in every child

BASE = {"drop": {"volume": 0.3, "x_plus": 0.7}, "physics": {"bendability": 5.0}}
#: spectral-pressure's default tolerances: rtol 1e-5, atol 1e-8
SMALLEST = POSITION_MARGIN * (1e-5 + 1e-8)


def _with(**fields) -> dict:
    data = {key: dict(value) for key, value in BASE.items()}
    for dotted, value in fields.items():
        section, key = dotted.split("__")
        data.setdefault(section, {})[key] = value
    return data


@pytest.mark.parametrize("volume", [1e-12, 1e-7, 0.99 * SMALLEST])
def test_a_drop_shorter_than_the_scheme_resolves_is_refused_naming_the_smallest(volume):
    with pytest.raises(bf.SceneError, match=r"drop\.volume = .* is below 0\.0003, the smallest drop "
                                            r"spectral-pressure resolves at numerics\.rtol = 1e-05"):
        bf.validate(_with(drop__volume=volume))


def test_the_smallest_drop_itself_is_accepted():
    assert bf.validate(_with(drop__volume=SMALLEST, drop__x_plus=0.5)).volume == SMALLEST


def test_the_smallest_drop_follows_the_tolerances():
    """Tighter tolerances resolve a shorter drop; a huge atol refuses even the reference drop."""
    assert bf.validate(_with(drop__volume=1e-6, numerics__rtol=1e-9, numerics__atol=1e-12)).volume == 1e-6
    with pytest.raises(bf.SceneError, match=r"drop\.volume = 0\.3 is below 15"):
        bf.validate(_with(numerics__atol=0.5))


def test_every_drop_of_a_train_is_checked_and_named():
    train = {"drops": [{"volume": 0.2, "x_plus": 0.45}, {"volume": 1e-6, "x_plus": 0.75}],
             "physics": {"bendability": 5.0}}
    with pytest.raises(bf.SceneError, match=r"drops\.1\.volume = 1e-06 is below"):
        bf.validate(train)


@pytest.mark.parametrize("scheme", ["finite-volume", "point-force"])
def test_each_discretiser_states_its_own_smallest_drop(scheme):
    """finite-volume's default tolerances are rtol 1e-6, atol 1e-9; point-force's the same."""
    with pytest.raises(bf.SceneError, match=rf"the smallest drop {scheme} resolves at numerics\.rtol = 1e-06"):
        bf.validate(_with(drop__volume=1e-6, numerics__discretiser=scheme))


def test_the_finite_volume_round_off_floor_names_the_smallest_drop_for_its_cells():
    """Past the tolerances' limit, finite-volume's own floor (its round-off, cells^(5/6)) is
    said before a run, with the smallest volume those cells resolve (0.107 for 100 cells at
    x_+(0) = 0.7: the ratio of the measured law in plugins/finite_volume/roundoff.py reaches 1)."""
    data = _with(drop__volume=0.05, numerics__discretiser="finite-volume")
    with pytest.raises(bf.SceneError, match=r"smallest drop\.volume 100 cells resolve here is 0\.107"):
        bf.run(data)


def test_profiles_too_many_to_hold_are_refused_naming_both_fields_and_the_cap():
    with pytest.raises(bf.SceneError, match=r"run\.profiles x run\.profile_points = 100000 x 100000 .* above the 1 GiB"):
        bf.validate(_with(run__profiles=100_000, run__profile_points=100_000))


def test_profiles_at_the_cap_are_accepted():
    points = MAX_PROFILE_BYTES // 8 // 10_001
    assert bf.validate(_with(run__profiles=10_000, run__profile_points=points)).run.profile_points == points
    with pytest.raises(bf.SceneError, match="run.profiles"):
        bf.validate(_with(run__profiles=10_000, run__profile_points=points + 1))


def test_the_command_line_refuses_a_tiny_drop_with_exit_2_and_one_line(tmp_path: Path):
    (tmp_path / "s.toml").write_text('[drop]\nvolume = 1e-12\nx_plus = 0.7\n[physics]\nbendability = 5.0\n')
    out = fork_cli(["run", "s.toml"], tmp_path)
    assert out.status == 2 and len(out.lines) == 1, out.stderr
    assert "drop.volume = 1e-12 is below 0.0003" in out.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml"]
