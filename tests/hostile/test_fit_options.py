"""``bendoframe fit``'s options outside their range are refused before any run: exit 2 and
one line naming the option and the range (emcee's ensemble needs at least twice the free
parameters in walkers, and 4 for its differential-evolution move's pairs)."""

from __future__ import annotations

from pathlib import Path

import pytest

SCENE = "[drop]\nvolume = 0.3\nx_plus = 0.7\n[physics]\nbendability = 5.0\n"
TRACK = "t,x_plus\n0.1,0.73\n0.2,0.74\n0.3,0.75\n"


@pytest.mark.parametrize(("args", "words"), [
    (["--posterior", "--walkers", "1"], "--walkers must lie in 4 <= --walkers <= 10000 for 1 free"),
    (["--posterior", "--walkers", "20000"], "--walkers must lie in 4 <= --walkers <= 10000"),
    (["--posterior", "--burn", "-5"], "--burn must be a whole number in 0 <= --burn"),
    (["--posterior", "--steps", "0"], "--steps must be a whole number in 1 <= --steps <= 1000000"),
    (["--posterior", "--steps", "10", "--burn", "10"], "--steps must be > --burn"),
    (["--posterior", "--burn", "5000"], "--burn must be < 5000, the most steps a chain runs until it is long enough"),
    (["--walkers", "8"], "--walkers sets the posterior's chain: add --posterior"),
    (["--steps", "100"], "--steps sets the posterior's chain: add --posterior"),
    (["--starts", "0"], "--starts must be a whole number in 1 <= --starts <= 1000"),
    (["--f-scale", "inf"], "--f-scale must be a number in 0 < --f-scale"),
    (["--f-scale", "nan"], "--f-scale must be a number in 0 < --f-scale"),
    (["--f-scale", "0"], "--f-scale must be a number in 0 < --f-scale"),
    (["--jobs", "0"], "--jobs must be a whole number in 1 <= --jobs <= 4096"),
])
def test_fit_options_out_of_range_exit_2_with_one_line(args, words, tmp_path: Path, monkeypatch, capsys):
    from bendoframe.cli import main

    monkeypatch.chdir(tmp_path)
    (tmp_path / "scene.toml").write_text(SCENE)
    (tmp_path / "track.csv").write_text(TRACK)
    assert main(["fit", "scene.toml", "track.csv", "--free", "physics.bendability", *args]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and words in err, err


def test_two_free_parameters_need_four_walkers_and_five_is_accepted_by_the_check():
    """emcee 3 splits an odd ensemble into unequal halves (red_blue.py: ``inds % nsplits``),
    so the check asks for the count its moves need, not an even one."""
    from bendoframe.cli.fit_checks import chain_refusal

    assert chain_refusal(100, 10, 5, 2, least=4, most_steps=5000) is None
    assert "4 <= --walkers" in chain_refusal(100, 10, 3, 2, least=4, most_steps=5000)
