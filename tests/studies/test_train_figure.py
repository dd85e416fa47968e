"""``bendoframe figure train`` on its quick grid: the files, and the physics the figure shows."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd

from bendoframe.cli import main


def test_the_train_figure_shows_drops_helping_each_other(tmp_path, capsys):
    out = tmp_path / "figs"
    assert main(["figure", "train", "--quick", "-o", str(out), "-j", "1", "--no-progress"]) == 0
    assert "train:" in capsys.readouterr().out
    assert (out / "train.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (out / "train.png").stat().st_size > 10_000  # a drawn figure, not an empty canvas
    table, clamped = pd.read_csv(out / "train.csv"), pd.read_csv(out / "train-clamped.csv")
    meta = json.loads((out / "train.json").read_text())
    assert meta["settings"]["quick"] and meta["cases"] == len(table)
    assert set(table["status"]) == {"reached_x1"} and set(clamped["status"]) == {"equilibrium"}

    # Every drop is helped by the other (a cantilever's slope grows toward its free end under
    # every load, docs/trains-model.md): both gains positive, in both models.
    assert (table["gain_front"] > 0).all() and (table["gain_rear"] > 0).all()

    # The front drop's gain vanishes as the rear drop moves back toward the clamp, where its load
    # hardly bends the strip: it falls with the distance, to under a fifth of its value at the
    # closest (measured 0.037-0.049 at s = 0.6 from 0.40-0.62 at s = 0.15: ratios 0.06-0.12).
    separation = table[table["panel"] == "separation"]
    for _, curve in separation.groupby(["scheme", "V_front"]):
        gain = curve.sort_values("distance")["gain_front"].to_numpy()
        assert np.all(np.diff(gain) < 0) and gain[-1] < 0.2 * gain[0]

    # The full model tends to the point-force asymptote as the drops shrink: the front gains'
    # differences fall from V = 0.1 to 0.05 at every distance (measured 0.22 -> 0.05 where the
    # V = 0.1 drops merge, 0.086 -> 0.014 at s = 0.35, 0.009 -> 0.006 at s = 0.6). (The rear
    # gain's difference is first order only from V ~ 0.05 on: 0.026, 0.033, 0.017, 0.009 at
    # V = 0.1 .. 0.0125, s = 0.35; it is not compared here.)
    full = separation[separation["scheme"] != "point-force"].set_index(["V_front", "distance"])["gain_front"]
    small = separation[separation["scheme"] == "point-force"].set_index(["V_front", "distance"])["gain_front"]
    difference = (full - small).abs()
    assert np.all(difference.loc[0.05].to_numpy() < difference.loc[0.1].to_numpy())

    # Between clamps mirrored drops take longer to meet the farther apart they start, and the
    # asymptote is closer for the smaller drops (relative differences 0.5 % and 1 % at V = 0.1,
    # 0.06 % and 0.2 % at V = 0.05, measured).
    meet = clamped.set_index(["scheme", "V_hat", "distance"])["nu_V_t_merge"].sort_index()
    for (_, _), times in meet.groupby(level=[0, 1]):
        assert np.all(np.diff(times.to_numpy()) > 0)
    full_cc = clamped[clamped["scheme"] != "point-force"].set_index(["V_hat", "distance"])["t_merge"]
    small_cc = clamped[clamped["scheme"] == "point-force"].set_index(["V_hat", "distance"])["t_merge"]
    relative = (full_cc / small_cc - 1.0).abs()
    assert np.all(relative.loc[0.05].to_numpy() < relative.loc[0.1].to_numpy())
