"""The fit's objective noise floor: chi^2 against parameter steps far below a standard error.

    OPENBLAS_NUM_THREADS=1 python tests/benchmarks/fit_noise_floor.py

On the held-out track tests/data/fit_restart_track.csv (nu and t0 free), at its best fit,
for each step of ``model_setting.LADDER``, of the posterior chain's
``sampling_setting.SAMPLING_LADDER`` and the reference: the rms of chi^2 about its
quadratic over 21 steps of 1e-3 and of 1e-2 standard errors (``fit_minimum.noise_floor``,
in units of the one-sigma threshold), the same less the reference's chi^2 (what is left is
the runs' noise), the model's error in x_+ against the reference, and
the CPU time of one run. Prints the markdown table docs/fitting.md shows.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # tests/: the shared study

from fit_minimum import noise_floor

import bendoframe as bf
from bendoframe.host.manager import default_plugins
from bendoframe.studies.fit import fit_mapping, fit_track, make_model, read_tracks
from bendoframe.studies.fit.model_setting import LADDER, REFERENCE, with_numerics
from bendoframe.studies.fit.sampling_setting import SAMPLING_LADDER
from bendoframe.studies.fit.workers import Workers

TRACK = Path(__file__).resolve().parents[1] / "data" / "fit_restart_track.csv"
START = {"drop": {"volume": 0.17821741654711493, "x_plus": 0.5782808141184816}, "physics": {"bendability": 5.4}}


def main() -> None:
    (track,) = read_tracks(TRACK)
    model = make_model(track, fit_mapping(START, bf.validate(START)), [("physics.bendability", -np.inf, np.inf),
                       ("t0", -np.inf, np.inf)], default_plugins())
    with Workers(1) as workers:
        fitted = fit_track(model, workers)
    x, se = fitted.best.x, fitted.uncertainty.standard_errors
    ref_model = with_numerics(model, REFERENCE)
    reference = ref_model.predict(x).x_plus
    print(f"best fit {x}, standard errors {se}, setting chosen: step {fitted.numerical.level}")
    print("| setting | CPU per run | error in x_+ / noise | chi^2 about its quadratic, nu: 1e-3 SE | 1e-2 SE | "
          "t0: 1e-3 SE | 1e-2 SE | less the reference's, nu: 1e-2 SE | t0: 1e-2 SE |")
    print("|---|---|---|---|---|---|---|---|---|")
    settings = [*((f"step {i}", s) for i, s in enumerate(LADDER)),
                *((f"chain {i}", s) for i, s in enumerate(SAMPLING_LADDER)), ("reference", REFERENCE)]
    for name, setting in settings:
        m = with_numerics(model, setting)
        m.forget()  # time a run, not a remembered one
        c0 = time.process_time()
        own = m.predict(x).x_plus
        cpu = time.process_time() - c0
        floors = [noise_floor(m, x, k, f * se[k]) for k in range(2) for f in (1e-3, 1e-2)]
        if setting is not REFERENCE:
            floors += [noise_floor(m, x, k, 1e-2 * se[k], against=ref_model) for k in range(2)]
        error = np.max(np.abs(own - reference)) / fitted.numerical.noise
        print(f"| {name} {_words(setting)} | {cpu:.3f} s | {error:.3f} | " + " | ".join(f"{v:.1e}" for v in floors)
              + " | |" * (setting is REFERENCE) + " |")


def _words(setting: dict) -> str:
    d = setting["discretiser"]
    rest = ", ".join(f"{k} {v:g}" for k, v in setting.items() if k != "discretiser" and isinstance(v, float))
    return f"({'degree ' + str(d['degree']) if 'degree' in d else 'adaptive'}{', ' + rest if rest else ''})"


if __name__ == "__main__":
    main()
